//! The sensitivity estimators against functions whose indices are known in closed
//! form: Ishigami (a = 7, b = 0.1) and Sobol's g-function for Sobol' indices (first,
//! total, second order), linear and product functions for Morris effects.

// The platform's functions are this test's independent reference.
#![allow(clippy::disallowed_methods)]

use deasim::design::sensitivity::{
    morris_effects, morris_trajectories, saltelli_points, sobol_indices, Bootstrap,
};
use std::f64::consts::PI;

fn ishigami(x: &[f64]) -> f64 {
    let (a, b) = (7.0, 0.1);
    // Unit coordinates to [−π, π].
    let x: Vec<f64> = x.iter().map(|u| -PI + 2.0 * PI * u).collect();
    x[0].sin() + a * x[1].sin().powi(2) + b * x[2].powi(4) * x[0].sin()
}

/// Ishigami's variances (Ishigami & Homma 1990; Sobol' & Levitan 1999):
/// V = a²/8 + bπ⁴/5 + b²π⁸/18 + 1/2, V₁ = (1 + bπ⁴/5)²/2, V₂ = a²/8, V₃ = 0,
/// V₁₃ = b²π⁸ (1/18 − 1/50). Returns (S, ST, S13).
fn ishigami_indices() -> ([f64; 3], [f64; 3], f64) {
    let (a, b) = (7.0f64, 0.1f64);
    let p4 = PI.powi(4);
    let p8 = PI.powi(8);
    let v = a * a / 8.0 + b * p4 / 5.0 + b * b * p8 / 18.0 + 0.5;
    let v1 = (1.0 + b * p4 / 5.0).powi(2) / 2.0;
    let v2 = a * a / 8.0;
    let v13 = b * b * p8 * (1.0 / 18.0 - 1.0 / 50.0);
    (
        [v1 / v, v2 / v, 0.0],
        [(v1 + v13) / v, v2 / v, v13 / v],
        v13 / v,
    )
}

#[test]
fn closed_form_matches_the_published_ishigami_indices() {
    // The published values (Saltelli et al. 2008, Table 4.1 family).
    let (s, st, _) = ishigami_indices();
    for (x, want) in s.iter().zip([0.3139, 0.4424, 0.0]) {
        assert!((x - want).abs() < 1e-4, "{x} vs {want}");
    }
    for (x, want) in st.iter().zip([0.5576, 0.4424, 0.2437]) {
        assert!((x - want).abs() < 1e-4, "{x} vs {want}");
    }
}

#[test]
fn ishigami_first_total_and_second_order() {
    let n = 1 << 13;
    let (points, _) = saltelli_points(3, n, true, 11).unwrap();
    let y: Vec<f64> = points.iter().map(|x| ishigami(x)).collect();
    let got = sobol_indices(&y, 3, true, Bootstrap::default()).unwrap();
    let (s, st, s13) = ishigami_indices();
    assert_eq!(got.blocks_used, n);
    for i in 0..3 {
        let (f, t) = (got.first[i], got.total[i]);
        eprintln!(
            "x{}: S1 {:.4} ± {:.4} (true {:.4}), ST {:.4} ± {:.4} (true {:.4})",
            i + 1,
            f.value,
            f.conf,
            s[i],
            t.value,
            t.conf,
            st[i]
        );
        assert!((f.value - s[i]).abs() < 0.02, "S{} = {}", i + 1, f.value);
        assert!((t.value - st[i]).abs() < 0.02, "ST{} = {}", i + 1, t.value);
        // The 95 % half-width is honest: the truth lies within two of them.
        assert!((f.value - s[i]).abs() < 2.0 * f.conf.max(1e-3));
        assert!((t.value - st[i]).abs() < 2.0 * t.conf.max(1e-3));
        assert!(f.conf > 0.0 && f.conf < 0.05 && t.conf > 0.0 && t.conf < 0.05);
    }
    for &(i, k, e) in &got.second {
        let want = if (i, k) == (0, 2) { s13 } else { 0.0 };
        eprintln!(
            "S{}{}: {:.4} ± {:.4} (true {want:.4})",
            i + 1,
            k + 1,
            e.value,
            e.conf
        );
        assert!(
            (e.value - want).abs() < 0.05,
            "S{}{} = {}",
            i + 1,
            k + 1,
            e.value
        );
    }
}

#[test]
fn g_function_first_and_total() {
    // g(x) = Π (|4xᵢ − 2| + aᵢ)/(1 + aᵢ): Vᵢ = 1/(3(1 + aᵢ)²), V = Π(1 + Vᵢ) − 1,
    // Sᵢ = Vᵢ/V, S_Tᵢ = Vᵢ Π_{j≠i}(1 + Vⱼ)/V.
    let a = [0.0, 1.0, 4.5, 9.0, 99.0, 99.0];
    let d = a.len();
    let vi: Vec<f64> = a
        .iter()
        .map(|ai| 1.0 / (3.0 * (1.0 + ai) * (1.0 + ai)))
        .collect();
    let v = vi.iter().map(|x| 1.0 + x).product::<f64>() - 1.0;
    let n = 1 << 13;
    let (points, _) = saltelli_points(d, n, false, 5).unwrap();
    let y: Vec<f64> = points
        .iter()
        .map(|x| {
            x.iter()
                .zip(&a)
                .map(|(u, ai)| ((4.0 * u - 2.0).abs() + ai) / (1.0 + ai))
                .product()
        })
        .collect();
    let got = sobol_indices(&y, d, false, Bootstrap::default()).unwrap();
    for i in 0..d {
        let s = vi[i] / v;
        let others: f64 = (0..d).filter(|&j| j != i).map(|j| 1.0 + vi[j]).product();
        let st = vi[i] * others / v;
        eprintln!(
            "x{}: S1 {:.4} (true {s:.4}), ST {:.4} (true {st:.4})",
            i + 1,
            got.first[i].value,
            got.total[i].value
        );
        assert!((got.first[i].value - s).abs() < 0.02);
        assert!((got.total[i].value - st).abs() < 0.02);
    }
}

#[test]
fn indices_do_not_depend_on_shift_or_scale_of_the_output() {
    let (points, _) = saltelli_points(3, 256, false, 2).unwrap();
    let y: Vec<f64> = points.iter().map(|x| ishigami(x)).collect();
    let shifted: Vec<f64> = y.iter().map(|v| 1e6 + 1e3 * v).collect();
    let huge: Vec<f64> = y.iter().map(|v| 1e300 * v).collect();
    let b = Bootstrap::default();
    let (r, s, h) = (
        sobol_indices(&y, 3, false, b).unwrap(),
        sobol_indices(&shifted, 3, false, b).unwrap(),
        sobol_indices(&huge, 3, false, b).unwrap(),
    );
    for i in 0..3 {
        assert!((r.first[i].value - s.first[i].value).abs() < 1e-9);
        assert!((r.total[i].value - h.total[i].value).abs() < 1e-9);
        assert!(h.first[i].value.is_finite() && h.first[i].conf.is_finite());
    }
}

#[test]
fn sobol_is_deterministic_for_a_seed() {
    let run = |seed| {
        let (points, _) = saltelli_points(3, 128, false, seed).unwrap();
        let y: Vec<f64> = points.iter().map(|x| ishigami(x)).collect();
        sobol_indices(
            &y,
            3,
            false,
            Bootstrap {
                resamples: 100,
                seed,
            },
        )
        .unwrap()
    };
    assert_eq!(run(3), run(3));
    assert_ne!(run(3), run(4));
}

#[test]
fn morris_of_a_linear_function_is_its_slopes() {
    // f = Σ cᵢ xᵢ on unit coordinates: every elementary effect is cᵢ, σ = 0.
    let c = [3.0, -1.0, 0.0, 0.5];
    let t = morris_trajectories(4, 20, 4, 9).unwrap();
    let y: Vec<f64> = t
        .iter()
        .flat_map(|tr| tr.points.iter())
        .map(|x| x.iter().zip(&c).map(|(u, ci)| u * ci).sum())
        .collect();
    let e = morris_effects(&t, &y, 4, Bootstrap::default()).unwrap();
    for i in 0..4 {
        assert!((e[i].mu - c[i]).abs() < 1e-12, "{:?}", e[i]);
        assert!((e[i].mu_star - c[i].abs()).abs() < 1e-12);
        assert!(e[i].sigma.abs() < 1e-12);
        assert_eq!(e[i].effects_used, 20);
    }
}

#[test]
fn morris_sees_interaction_and_missing_runs() {
    // f = x₁ x₂ + x₃: EE₁ = x₂ (spread: σ > 0), EE₃ = 1 (σ = 0); x₄ inert.
    let t = morris_trajectories(4, 40, 4, 2).unwrap();
    let mut y: Vec<f64> = t
        .iter()
        .flat_map(|tr| tr.points.iter())
        .map(|x| x[0] * x[1] + x[2])
        .collect();
    let e = morris_effects(&t, &y, 4, Bootstrap::default()).unwrap();
    assert!(e[0].sigma > 0.1 && e[0].mu_star > 0.2 && e[0].mu_star < 0.8);
    assert!((e[2].mu_star - 1.0).abs() < 1e-12 && e[2].sigma < 1e-12);
    assert!(e[3].mu_star < 1e-12);
    assert!(e[0].mu_star_conf > 0.0);
    // A failed run removes the (at most two) effects that end on it.
    y[0] = f64::NAN;
    let m = morris_effects(&t, &y, 4, Bootstrap::default()).unwrap();
    let used: usize = m.iter().map(|x| x.effects_used).sum();
    assert_eq!(used, 40 * 4 - 1, "the start point ends one effect");
}
