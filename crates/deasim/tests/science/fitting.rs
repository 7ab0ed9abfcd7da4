//! `deasim::analysis::fitting` on Treloar's 1944 rubber data (tests/data/treloar/: uniaxial,
//! equibiaxial, pure shear; sources and conversions in its README) against the
//! published Ogden (1972) fit and an independent SciPy reference
//! (tests/data/treloar/reference_fits.md, `reference_fits.py`): each law's fit must be
//! at least as good, on the same data and error measure (the relative RMS with the
//! three modes weighted equally).

use deasim::analysis::fitting::{fit, Curve, FitSettings, Mode, ModelSpec};
use std::path::Path;

fn treloar() -> Vec<Curve> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/treloar");
    [
        (Mode::Uniaxial, "uniaxial.csv"),
        (Mode::Equibiaxial, "equibiaxial.csv"),
        (Mode::PureShear, "pure_shear.csv"),
    ]
    .iter()
    .map(|(m, f)| Curve::from_csv_file(*m, &dir.join(f)).unwrap())
    .collect()
}

/// √(mean over the modes of each mode's mean squared relative error).
fn overall(law: &deasim::physics::material::ConstitutiveLaw, curves: &[Curve]) -> f64 {
    let ms: Vec<f64> = curves
        .iter()
        .map(|c| {
            let r: Vec<f64> = c
                .stretch
                .iter()
                .zip(&c.stress)
                .map(|(l, s)| c.mode.nominal_stress(law, *l) / s - 1.0)
                .collect();
            r.iter().map(|x| x * x).sum::<f64>() / r.len() as f64
        })
        .collect();
    (ms.iter().sum::<f64>() / ms.len() as f64).sqrt()
}

#[test]
fn the_published_ogden_fit_scores_as_the_independent_reference_says() {
    // Ogden 1972 (μ in MPa; W = Σ μᵢ/αᵢ (λ₁^αᵢ + λ₂^αᵢ + λ₃^αᵢ − 3)): 0.0792 overall.
    let law = ModelSpec::Ogden(3)
        .law(&[0.63e6, 1.3, 0.0012e6, 5.0, -0.01e6, -2.0])
        .unwrap();
    let e = overall(&law, &treloar());
    assert!((e - 0.0792).abs() < 1e-4, "{e}");
}

#[test]
fn every_law_fits_treloar_at_least_as_well_as_the_reference() {
    let curves = treloar();
    // (law, overall relative RMS of the SciPy reference fit of reference_fits.md)
    let bars = [
        (ModelSpec::NeoHookean, 0.2044),
        (ModelSpec::MooneyRivlin, 0.1929),
        (ModelSpec::Yeoh, 0.1175),
        (ModelSpec::Gent, 0.1632),
        (ModelSpec::Ogden(1), 0.2024),
        (ModelSpec::Ogden(2), 0.1115),
        (ModelSpec::Ogden(3), 0.0718),
    ];
    for (model, bar) in bars {
        let f = fit(&curves, &FitSettings::new(model)).unwrap();
        let e = overall(&f.law, &curves);
        println!(
            "{model}: overall relative RMS {e:.4} (reference {bar}), μ0 = {:.1} kPa",
            f.shear_modulus / 1e3
        );
        assert!(e <= bar + 1e-4, "{model}: {e} > {bar}");
        if model == ModelSpec::Ogden(3) {
            // Better than Ogden's own 1972 fit (0.0792).
            assert!(e < 0.0792);
        }
    }
}
