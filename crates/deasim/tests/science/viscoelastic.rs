//! The viscoelastic model (Maxwell branches) against independent references: the
//! closed-form neo-Hookean statics of the equilibrium spring alone (t → ∞), the
//! instantaneous stiffness of all springs (t = 0⁺), and the energy balance
//! T + U + 𝒟 = const with 𝒟 ≥ 0 non-decreasing.

// The platform's functions are this test's independent reference.
#![allow(clippy::disallowed_methods)]

use deasim::numerics::solver::{solve, Method, OutputGrid, SolverSettings, Termination};
use deasim::physics::drive::{Drive, Waveform};
use deasim::physics::material::{ConstitutiveLaw, InvariantModel, Material, MaxwellBranch};
use deasim::physics::model::Geometry;
use deasim::physics::viscoelastic::Viscoelastic;
use deasim::run::case::Case;
use deasim::run::simulate::simulate;

const EPS0: f64 = 8.854e-12;
const ER: f64 = 4.7;
const MU_EQ: f64 = 20e3;
const MU_B: f64 = 30e3;

fn nh(mu: f64) -> InvariantModel {
    InvariantModel::NeoHookean { shear_modulus: mu }
}

fn material(tau: Option<f64>) -> Material {
    let m = Material::new(
        "ve",
        1000.0,
        ER,
        EPS0,
        ConstitutiveLaw::Invariant(nh(MU_EQ)),
    )
    .unwrap();
    match tau {
        Some(t) => m
            .with_maxwell(vec![MaxwellBranch::new(nh(MU_B), t).unwrap()])
            .unwrap(),
        None => m,
    }
}

fn case(m: Material, lp: f64, volts: f64, duration: f64) -> Case {
    let mut c = Case::paper_baseline();
    c.material = m;
    c.prestretch = lp;
    c.geometry = Geometry::new(0.02, 0.5e-3).unwrap();
    c.drive = Drive::new(Waveform::Dc, volts, 10.0).unwrap();
    c.duration = duration;
    c.output_step = 1e-4;
    c.spectrum_start = 0.0;
    c.solver = SolverSettings {
        method: Method::Dop853,
        rtol: 1e-12,
        atol: 1e-14,
        ..SolverSettings::default()
    };
    c
}

/// Neo-Hookean W′(λ) = μ(λ − λ⁻²) on the thickness path; pre-stress μ(λp − λp⁻⁵).
fn static_root(lp: f64, volts: f64, h0: f64) -> f64 {
    let q = MU_EQ * (lp - lp.powi(-5));
    let e = volts / h0;
    let g = |l: f64| MU_EQ * (l - l.powi(-2)) + EPS0 * ER * e * e / l.powi(3) + q * l.powf(-1.5);
    // g < 0 near λ → 0⁺ is not guaranteed; bracket below the rest stretch λp⁻².
    let (mut a, mut b) = (0.05, lp.powi(-2));
    assert!(g(a) * g(b) < 0.0 || g(b) == 0.0, "bracket");
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if g(a) * g(m) <= 0.0 {
            b = m;
        } else {
            a = m;
        }
    }
    0.5 * (a + b)
}

#[test]
fn infinite_relaxation_time_is_the_film_of_all_springs() {
    // Without pre-stretch the dashpots start at ζ = 1, so a branch that never
    // relaxes is a neo-Hookean spring in parallel: μ_eq + μ_b.
    let ve = simulate(&case(material(Some(1e12)), 1.0, 3e3, 0.1)).unwrap();
    let el = Material::new(
        "sum",
        1000.0,
        ER,
        EPS0,
        ConstitutiveLaw::Invariant(nh(MU_EQ + MU_B)),
    )
    .unwrap();
    let el = simulate(&case(el, 1.0, 3e3, 0.1)).unwrap();
    assert!(ve.status.is_ok() && el.status.is_ok());
    let worst = ve
        .trajectory
        .lambda
        .iter()
        .zip(&el.trajectory.lambda)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let swing = el.indicators.as_ref().unwrap().lambda_max - el.indicators.unwrap().lambda_min;
    assert!(swing > 1e-3, "the step moves the film ({swing})");
    assert!(worst < 1e-9, "{worst:e}");
    assert!(ve.dissipated_energy_j.unwrap().abs() < 1e-15);
}

#[test]
fn all_springs_act_at_first_in_a_pre_stretched_film() {
    // λp = 1.5, relaxed branch (ζ = λ(0)), τ → ∞, a small step: the film rings at
    // the frequency of the instantaneous stiffness K_eq + K_b with, on the thickness
    // path, K_eq = μ_eq(1 + 2λ⁻³) − (3/2)qλ^(−5/2) and K_b = W_b″(1)/ζ² = 3μ_b/λ².
    let lp: f64 = 1.5;
    let c = case(material(Some(1e12)), lp, 300.0, 0.2);
    let sim = simulate(&c).unwrap();
    let l0 = lp.powi(-2);
    let q = MU_EQ * (lp - lp.powi(-5));
    let k_eq = MU_EQ * (1.0 + 2.0 * l0.powi(-3)) - 1.5 * q * l0.powf(-2.5);
    let k_b = 3.0 * MU_B / (l0 * l0);
    let f_eq = c.model().unwrap().natural_frequency_hz();
    let expected = f_eq * ((k_eq + k_b) / k_eq).sqrt();
    // Frequency from the mean spacing of upward crossings of the mean.
    let tr = &sim.trajectory;
    let mean = tr.lambda.iter().sum::<f64>() / tr.lambda.len() as f64;
    let ups: Vec<f64> = (1..tr.time.len())
        .filter(|&i| tr.lambda[i - 1] < mean && tr.lambda[i] >= mean)
        .map(|i| {
            let (a, b) = (tr.lambda[i - 1] - mean, tr.lambda[i] - mean);
            tr.time[i - 1] + (tr.time[i] - tr.time[i - 1]) * (-a / (b - a))
        })
        .collect();
    let measured = (ups.len() - 1) as f64 / (ups[ups.len() - 1] - ups[0]);
    assert!(
        (measured / expected - 1.0).abs() < 2e-3,
        "measured {measured} Hz, expected {expected} Hz (equilibrium spring alone {f_eq} Hz)"
    );
    assert!(measured > 1.2 * f_eq);
}

#[test]
fn step_response_settles_on_the_equilibrium_spring_statics() {
    for lp in [1.0, 1.5] {
        let volts = 1.5e3;
        // τ near the ring period damps it through the branch alone.
        let probe = case(material(None), lp, volts, 0.1);
        let f = probe.model().unwrap().natural_frequency_hz();
        let tau = 1.0 / (2.0 * std::f64::consts::PI * f);
        let mut c = case(material(Some(tau)), lp, volts, 3.0);
        c.solver.rtol = 1e-10;
        c.solver.atol = 1e-12;
        let sim = simulate(&c).unwrap();
        assert!(sim.status.is_ok());
        let last = *sim.trajectory.lambda.last().unwrap();
        let want = static_root(lp, volts, 0.5e-3);
        assert!(
            (last - want).abs() < 1e-6,
            "λp {lp}: final λ {last}, equilibrium spring alone {want}"
        );
        // Not the all-springs statics: the branch has relaxed.
        assert!((last - lp.powi(-2)).abs() > 1e-3);
        let ind = sim.indicators.unwrap();
        assert!(ind.settling_time.is_some(), "λp {lp}: settles");
    }
}

#[test]
fn energy_plus_dissipation_is_conserved_and_dissipation_never_decreases() {
    let c = case(material(Some(2e-3)), 1.3, 2e3, 0.3);
    let mut c = c;
    c.damping_ratio = 0.02;
    let model = c.model().unwrap();
    let sys = Viscoelastic::<4>::new(&model).expect("one branch: 4 states");
    let grid = OutputGrid::covering(c.duration, 1e-4).unwrap();
    let sol = solve(&sys, sys.initial_state(), c.duration, grid, &c.solver).unwrap();
    assert!(matches!(sol.termination, Termination::Completed));
    let e0 = sys.total_energy(&sol.states[0], 1.0);
    let scale = sol
        .states
        .iter()
        .map(|y| model.kinetic_energy(y[0], y[1]))
        .fold(0.0, f64::max);
    let total_dissipated = sol.states.last().unwrap()[3];
    assert!(total_dissipated > 0.1 * scale, "dissipation matters here");
    let mut previous = 0.0;
    for y in &sol.states {
        assert!(y[3] >= previous - 1e-18, "𝒟 decreased");
        previous = y[3];
        assert!(sys.dissipation_power(y) >= 0.0);
        let balance = sys.total_energy(y, 1.0) + y[3] - e0;
        assert!(
            balance.abs() < 1e-8 * scale,
            "balance {balance:e} of {scale:e}"
        );
    }
}

#[test]
fn branch_count_must_match_the_state_size() {
    let c = case(material(Some(1.0)), 1.2, 0.0, 0.1);
    let model = c.model().unwrap();
    assert!(Viscoelastic::<4>::new(&model).is_some());
    assert!(Viscoelastic::<5>::new(&model).is_none());
    assert!(Viscoelastic::<3>::new(&model).is_none());
}
