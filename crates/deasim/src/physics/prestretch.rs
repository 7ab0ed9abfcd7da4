//! Equi-biaxial pre-stretch and the dead-load pre-stress that holds it.
//!
//! The film is stretched in plane to λ₀ₓ = λ₀ᵧ = λₚ ≥ 1, so its thickness stretch is
//! λ = λₚ^(−2). The nominal (per reference area) in-plane stress that holds this
//! state in static equilibrium, with no electric field, is
//!
//! s(λₚ) = ∂W/∂λ₁ − p/λ₁ = Σᵢ μᵢ (λₚ^(αᵢ−1) − λₚ^(−2αᵢ−1))   (Ogden),
//!
//! the pressure p eliminated with the traction-free faces z = ±H₀. In the dynamic model
//! this stress is the dead load q = s(λₚ) of Eq. (19). The inverse, λₚ for a given s,
//! is found by a Newton iteration safeguarded by bisection on a bracket [1, λ_hi].

use crate::base::error::{Error, Result};
use crate::physics::material::{Hyperelastic, Material};

/// Largest accepted pre-stretch ratio (and the largest searched by
/// [`prestretch_for_stress`]): an in-plane stretch of 100 thins a film 10 000-fold,
/// far beyond the rupture of any elastomer.
pub const MAX_PRESTRETCH: f64 = 100.0;

/// Checks that a pre-stretch ratio is finite and in [1, [`MAX_PRESTRETCH`]].
pub fn validate_prestretch(lp: f64) -> Result<f64> {
    if lp.is_finite() && (1.0..=MAX_PRESTRETCH).contains(&lp) {
        Ok(lp)
    } else {
        Err(Error::out_of_range(
            "prestretch",
            lp,
            "the pre-stretch ratio must be a number from 1 to 100 (an in-plane stretch of 100 already thins the film 10 000-fold)",
        ))
    }
}

/// Thickness stretch λ = λₚ^(−2) of the pre-stretched, unpowered film.
pub fn thickness_stretch(lp: f64) -> f64 {
    1.0 / (lp * lp)
}

/// Nominal in-plane pre-stress s(λₚ), Pa, that holds the equi-biaxial stretch λₚ.
///
/// ```
/// use deasim::{physics::material::Material, physics::prestretch::nominal_prestress};
/// let s = nominal_prestress(&Material::vhb4910(), 1.6).unwrap();
/// assert!((s / 1e3 - 558.32).abs() < 0.005);
/// ```
///
/// Fails for a pre-stretch outside [1, [`MAX_PRESTRETCH`]] and for a Gent material
/// that locks before λₚ ([`Material::check_prestretch`]).
pub fn nominal_prestress(material: &Material, lp: f64) -> Result<f64> {
    validate_prestretch(lp)?;
    material.check_prestretch(lp, None)?;
    Ok(material.law().equibiaxial_nominal_stress(lp))
}

/// The pre-stretch λₚ ≥ 1 held by a nominal in-plane stress `stress` (Pa).
///
/// Fails when `stress` is negative or not finite, when no λₚ ≤ [`MAX_PRESTRETCH`]
/// reaches it, or when the iteration does not converge (a material whose stress is
/// not monotonic can have several answers: the smallest bracketed root is returned).
pub fn prestretch_for_stress(material: &Material, stress: f64) -> Result<f64> {
    if !(stress.is_finite() && stress >= 0.0) {
        return Err(Error::out_of_range(
            "stress",
            stress,
            "the pre-stress must be a finite number >= 0 (tension)",
        ));
    }
    let law = material.law();
    let g = |lp: f64| law.equibiaxial_nominal_stress(lp) - stress;
    if stress == 0.0 {
        return Ok(1.0);
    }
    // The answer, checked like any pre-stretch (a Gent root just below locking).
    let checked = |lp: f64| -> Result<f64> {
        validate_prestretch(lp)?;
        material.check_prestretch(lp, None)?;
        Ok(lp)
    };
    // Bracket: g(1) = −stress < 0; grow the upper end until g > 0.
    let mut lo = 1.0;
    let mut hi = 1.1;
    while g(hi) <= 0.0 {
        lo = hi;
        hi = (2.0 * hi).min(MAX_PRESTRETCH);
        if lo >= MAX_PRESTRETCH {
            return Err(Error::out_of_range(
                "stress",
                stress,
                &format!(
                    "material '{}' holds at most {:.6e} Pa at the largest pre-stretch {MAX_PRESTRETCH}",
                    material.name(),
                    law.equibiaxial_nominal_stress(MAX_PRESTRETCH)
                ),
            ));
        }
    }
    let mut x = 0.5 * (lo + hi);
    for _ in 0..200 {
        let gx = g(x);
        if gx == 0.0 {
            return checked(x);
        }
        if gx < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let slope = law.equibiaxial_nominal_stress_slope(x);
        let newton = x - gx / slope;
        // Newton step if it stays inside the bracket, bisection otherwise.
        let next = if slope.is_finite() && slope > 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - x).abs() <= 4.0 * f64::EPSILON * x || hi - lo <= 4.0 * f64::EPSILON * hi {
            return checked(next);
        }
        x = next;
    }
    Err(Error::NoConvergence {
        what: "pre-stretch for the given stress".into(),
        detail: format!("200 iterations without convergence for {stress} Pa"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The paper's stated pre-stresses (Sections 3.1, 3.2.3, 3.2.5), to the 0.01 kPa
    /// they are printed with.
    #[test]
    fn reproduces_paper_prestresses() {
        let vhb = Material::vhb4910();
        for (lp, kpa) in [
            (1.2, 105.80),
            (1.4, 262.11),
            (1.6, 558.32),
            (1.8, 1100.65),
            (2.0, 2045.49),
        ] {
            let s = nominal_prestress(&vhb, lp).unwrap() / 1e3;
            assert!(
                (s - kpa).abs() <= 0.005,
                "VHB4910 at {lp}: {s} kPa vs {kpa}"
            );
        }
        let s2 = nominal_prestress(&Material::pdms_sc2(), 1.6).unwrap() / 1e3;
        assert!((s2 - 192.82).abs() <= 0.005, "{s2}");
    }

    /// Table A2's PDMS-SC1 parameters do not give the paper's 564.87 kPa.
    #[test]
    fn pdms_sc1_table_disagrees_with_text() {
        let s1 = nominal_prestress(&Material::pdms_sc1(), 1.6).unwrap() / 1e3;
        assert!((s1 - 529.57).abs() <= 0.005, "{s1}");
        assert!((s1 - 564.87).abs() > 30.0);
    }

    #[test]
    fn inverse_round_trips() {
        for m in Material::presets() {
            for &lp in &[1.0, 1.001, 1.2, 1.6, 2.0, 3.5, 6.0] {
                let s = nominal_prestress(&m, lp).unwrap();
                let back = prestretch_for_stress(&m, s).unwrap();
                assert_relative_eq!(back, lp, max_relative = 1e-12);
            }
        }
    }

    #[test]
    fn inverse_of_paper_stress() {
        let lp = prestretch_for_stress(&Material::vhb4910(), 558.32e3).unwrap();
        assert!((lp - 1.6).abs() < 1e-4, "{lp}");
    }

    #[test]
    fn rejects_bad_input() {
        let m = Material::vhb4910();
        assert!(nominal_prestress(&m, 0.9).is_err());
        assert!(nominal_prestress(&m, f64::NAN).is_err());
        assert!(prestretch_for_stress(&m, -1.0).is_err());
        assert!(prestretch_for_stress(&m, f64::INFINITY).is_err());
        assert!(prestretch_for_stress(&m, 1e300).is_err());
    }

    #[test]
    fn extreme_prestretch_and_stress_are_refused() {
        let m = Material::vhb4910();
        for lp in [1e300, 101.0, f64::INFINITY] {
            let err = nominal_prestress(&m, lp).unwrap_err();
            assert!(err.to_string().starts_with("prestretch = "), "{err}");
        }
        nominal_prestress(&m, 100.0).unwrap();
        let err = prestretch_for_stress(&m, 1e300).unwrap_err();
        assert!(matches!(err, Error::OutOfRange { .. }), "{err}");
        assert!(err.to_string().starts_with("stress = "), "{err}");
    }

    #[test]
    fn gent_locking_before_the_prestretch_is_refused() {
        use crate::physics::material::{ConstitutiveLaw, InvariantModel};
        let g = Material::new(
            "g",
            1000.0,
            4.7,
            8.85e-12,
            ConstitutiveLaw::Invariant(InvariantModel::Gent {
                shear_modulus: 2e4,
                jlim: 0.5,
            }),
        )
        .unwrap();
        let err = nominal_prestress(&g, 1.6).unwrap_err();
        assert!(err.to_string().starts_with("jlim = 0.5"), "{err}");
        // Any stress is held below the locking stretch: the answer is finite.
        let lp = prestretch_for_stress(&g, 1e9).unwrap();
        assert!(nominal_prestress(&g, lp).unwrap().is_finite());
    }
}
