//! The indicators come from the solver, not from the output grid: λmax, λmin, As and
//! Mp are located on each method's own interpolant (turning points λ̇ = 0 inside
//! every step, λ at the window bounds), so they agree to 1e-9 whatever the output
//! step, and agree with a far finer independent run. Failed runs are named for what
//! they are and report no indicators.

use deasim::numerics::solver::{FailureKind, Method, SolverSettings};
use deasim::physics::drive::{Drive, Waveform};
use deasim::physics::material::Material;
use deasim::physics::model::{Geometry, Preload};
use deasim::run::case::Case;
use deasim::run::indicators::Indicators;
use deasim::run::simulate::{simulate, RunStatus};

fn indicators(c: &Case) -> Indicators {
    let sim = simulate(c).unwrap();
    assert!(sim.status.is_ok(), "{:?}", sim.status);
    sim.indicators.unwrap()
}

fn assert_same(a: &Indicators, b: &Indicators, what: &str) {
    let rel = |x: f64, y: f64| (x - y).abs() / x.abs().max(y.abs()).max(1e-300);
    assert!(
        rel(a.lambda_max, b.lambda_max) <= 1e-9,
        "{what}: λmax {} vs {}",
        a.lambda_max,
        b.lambda_max
    );
    assert!(
        rel(a.lambda_min, b.lambda_min) <= 1e-9,
        "{what}: λmin {} vs {}",
        a.lambda_min,
        b.lambda_min
    );
    assert!(
        rel(a.steady_amplitude, b.steady_amplitude) <= 1e-9,
        "{what}: As {} vs {}",
        a.steady_amplitude,
        b.steady_amplitude
    );
    // Mp is a percentage, often 0: compare in percentage points, relative to max(1, |Mp|).
    let (ma, mb) = (a.overshoot_percent.unwrap(), b.overshoot_percent.unwrap());
    assert!(
        (ma - mb).abs() <= 1e-9 * ma.abs().max(1.0),
        "{what}: Mp {ma} vs {mb}"
    );
}

/// The cases of the issue: the paper study's L0 = 5 mm released film (ring ≈ 2 kHz,
/// about 5 samples per period at the default 1e-4 s grid), the baseline, a square
/// drive with breakpoints, a general biaxial film and a viscoelastic-free PDMS.
fn cases() -> Vec<(&'static str, Case)> {
    let mut out = Vec::new();
    let mut c = Case::paper_baseline();
    c.geometry = Geometry::new(0.005, 0.001).unwrap();
    c.preload = Preload::Released;
    out.push(("L0 = 5 mm, released", c));
    out.push(("baseline, dead load", Case::paper_baseline()));
    let mut c = Case::paper_baseline();
    c.prestretch = 1.2;
    c.preload = Preload::Released;
    c.drive = Drive::new(Waveform::Square, 10e3, 10.0).unwrap();
    out.push(("λp = 1.2 released, square", c));
    let mut c = Case::paper_baseline();
    c.prestretch = 2.0;
    c.prestretch_y = Some(1.0);
    out.push(("biaxial λ0 = (2, 1)", c));
    let mut c = Case::paper_baseline();
    c.material = Material::pdms_sc2();
    c.geometry = Geometry::new(0.04, 0.0002).unwrap();
    c.damping_ratio = 0.05;
    out.push(("PDMS-SC2, H0 = 0.2 mm, damped", c));
    for (_, c) in &mut out {
        c.duration = 0.5;
    }
    out
}

#[test]
fn indicators_do_not_depend_on_the_output_step() {
    for (what, c) in cases() {
        let mut coarse = c.clone();
        coarse.output_step = 1e-4;
        let mut fine = c.clone();
        fine.output_step = 1e-6;
        let (a, b) = (indicators(&coarse), indicators(&fine));
        assert_same(&a, &b, what);
        // Ts is a time of the output grid (the first sample after the last one outside
        // the band): resolved to one output step, not to 1e-9.
        assert_eq!(
            a.settling_time.is_some(),
            b.settling_time.is_some(),
            "{what}"
        );
        if let (Some(x), Some(y)) = (a.settling_time, b.settling_time) {
            assert!((x - y).abs() <= 1e-4 + 1e-6, "{what}: Ts {x} vs {y}");
        }
    }
}

#[test]
fn extremes_bound_the_samples_of_the_trajectory() {
    // λmax/λmin are of the trajectory's λ (λ₃ for a general biaxial film, not λ₁), and
    // lie outside its samples by no more than the samples miss.
    for (what, mut c) in cases() {
        c.duration = 0.2;
        let sim = simulate(&c).unwrap();
        let ind = sim.indicators.clone().unwrap();
        let l = &sim.trajectory.lambda;
        let hi = l.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let lo = l.iter().copied().fold(f64::INFINITY, f64::min);
        let span = hi - lo;
        assert!(
            ind.lambda_max >= hi - 1e-12 && ind.lambda_max <= hi + 0.05 * span + 1e-9,
            "{what}: λmax {} vs samples {hi}",
            ind.lambda_max
        );
        assert!(
            ind.lambda_min <= lo + 1e-12 && ind.lambda_min >= lo - 0.05 * span - 1e-9,
            "{what}: λmin {} vs samples {lo}",
            ind.lambda_min
        );
    }
}

#[test]
fn samples_alone_would_not_do() {
    // The test above is sensitive: the cubic through the 1e-4 s samples (the method
    // before the solver located extremes) misses λmax of the L0 = 5 mm film by > 1e-4.
    let (_, mut c) = cases().remove(0);
    c.output_step = 1e-4;
    let sim = simulate(&c).unwrap();
    let tr = &sim.trajectory;
    let from_samples = deasim::run::indicators::compute(
        &tr.time,
        &tr.lambda,
        &tr.dlambda_dt,
        c.drive.period(),
        &c.indicator_settings,
    )
    .unwrap();
    let exact = sim.indicators.unwrap();
    let rel = (from_samples.lambda_max - exact.lambda_max).abs() / exact.lambda_max;
    assert!(
        rel > 1e-4,
        "{} vs {}",
        from_samples.lambda_max,
        exact.lambda_max
    );
}

#[test]
fn every_method_is_independent_of_its_output_grid() {
    let mut c = Case::paper_baseline();
    c.preload = Preload::Released;
    c.prestretch = 1.2;
    c.duration = 0.2;
    for method in Method::ALL {
        c.solver = SolverSettings {
            method,
            dt: 1e-6,
            ..SolverSettings::default()
        };
        let mut coarse = c.clone();
        coarse.output_step = 1e-4;
        let mut fine = c.clone();
        fine.output_step = 1e-6;
        assert_same(&indicators(&coarse), &indicators(&fine), method.name());
    }
}

#[test]
fn extremes_agree_with_another_method_and_bound_the_samples() {
    // Reference: DOPRI5 (another tableau, another interpolant) at rtol 1e-13: its
    // located extremes within 1e-8 of DOP853's. And the extremes bound the samples of
    // a 1e-7 s grid from above/below, by at most ½·|λ̈|·(δt/2)² ≈ 2e-7 here.
    for (what, mut c) in cases().into_iter().take(3) {
        c.duration = 0.05;
        let ours = indicators(&c);
        let mut r = c.clone();
        r.solver = SolverSettings {
            method: Method::Dopri5,
            rtol: 1e-13,
            atol: 1e-15,
            ..SolverSettings::default()
        };
        r.output_step = 1e-7;
        let sim = simulate(&r).unwrap();
        let reference = sim.indicators.clone().unwrap();
        assert!(
            (ours.lambda_max - reference.lambda_max).abs() <= 1e-8,
            "{what}: λmax {} vs {}",
            ours.lambda_max,
            reference.lambda_max
        );
        assert!(
            (ours.lambda_min - reference.lambda_min).abs() <= 1e-8,
            "{what}: λmin {} vs {}",
            ours.lambda_min,
            reference.lambda_min
        );
        let l = &sim.trajectory.lambda;
        let hi = l.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let lo = l.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(
            ours.lambda_max >= hi - 1e-9 && ours.lambda_max - hi <= 2e-7,
            "{what}: λmax {} vs samples {hi}",
            ours.lambda_max
        );
        assert!(
            ours.lambda_min <= lo + 1e-9 && lo - ours.lambda_min <= 2e-7,
            "{what}: λmin {} vs samples {lo}",
            ours.lambda_min
        );
    }
}

#[test]
fn an_unresolved_fixed_step_is_named_numerical_instability() {
    // VHB4910 has no pull-in; RK4 at dt = 2 ms (dt·fₙ = 0.63) blows up.
    let mut c = Case::paper_baseline();
    c.solver = SolverSettings {
        method: Method::Rk4,
        dt: 2e-3,
        ..SolverSettings::default()
    };
    c.output_step = 2e-3;
    let sim = simulate(&c).unwrap();
    let RunStatus::Failed { kind, .. } = sim.status else {
        panic!("expected a failure, got {:?}", sim.status)
    };
    assert_eq!(kind, FailureKind::Unstable);
    assert_eq!(sim.status.name(), "unstable");
    let detail = sim.status_detail(c.drive.amplitude()).unwrap();
    assert!(
        detail.contains("not a pull-in") && detail.contains("dt ≤ 1/(20 fₙ)"),
        "{detail}"
    );
    assert!(!detail.contains("collapsed"), "{detail}");
    // No numbers that look like results.
    assert!(sim.indicators.is_none() && sim.dominant.is_none());
}

#[test]
fn an_inaccurate_fixed_step_is_marked() {
    // dt·fₙ = 0.12: RK4 stays bounded but damps the ring numerically; the run is
    // completed and carries a warning with the step that would resolve the ring.
    let mut c = Case::paper_baseline();
    c.material = Material::pdms_sc2();
    c.prestretch = 1.2;
    c.preload = Preload::Released;
    c.solver = SolverSettings {
        method: Method::Rk4,
        dt: 1e-3,
        ..SolverSettings::default()
    };
    c.output_step = 1e-3;
    c.duration = 1.0;
    let sim = simulate(&c).unwrap();
    assert!(sim.status.is_ok());
    assert!(
        sim.warnings
            .iter()
            .any(|w| w.contains("does not resolve the film's ring") && w.contains("dt ≤")),
        "{:?}",
        sim.warnings
    );
    // The paper's RK4 step resolves it: no warning of the step (the released film
    // still swings into in-plane compression: a loss of tension, warned of apart).
    c.solver.dt = 1e-5;
    c.output_step = 1e-4;
    let warnings = simulate(&c).unwrap().warnings;
    assert!(
        warnings.iter().all(|w| w.contains("(tension_loss)")),
        "{warnings:?}"
    );
}

#[test]
fn the_stiffest_state_sets_the_step_rk4_needs() {
    // Released VHB4910 at λp = 1.6 rings at 274 Hz but swings through λ ≈ 0.39, where
    // it is stiff enough to ring at ≈ 1 kHz: RK4 at dt = 5e-5 s (1/(20 fₙ) about the
    // rest state would allow 2.8e-4 s) is 3 % off in As, and marked.
    let mut c = Case::paper_baseline();
    c.preload = Preload::Released;
    let reference = indicators(&c).steady_amplitude;
    c.solver = SolverSettings {
        method: Method::Rk4,
        dt: 5e-5,
        ..SolverSettings::default()
    };
    c.output_step = 2e-4;
    let sim = simulate(&c).unwrap();
    let off = (sim.indicators.unwrap().steady_amplitude - reference).abs() / reference;
    assert!(off > 0.01, "the test needs an inaccurate step: {off}");
    assert!(
        sim.warnings
            .iter()
            .any(|w| w.contains("where the film is stiffest")),
        "{:?}",
        sim.warnings
    );
}

#[test]
fn a_run_shorter_than_a_drive_period_is_marked() {
    let mut c = Case::paper_baseline();
    c.duration = 0.05; // the 10 Hz drive's period is 0.1 s
    let sim = simulate(&c).unwrap();
    assert!(
        sim.warnings
            .iter()
            .any(|w| w.contains("shorter than one drive period")),
        "{:?}",
        sim.warnings
    );
}

#[test]
fn an_output_grid_that_aliases_the_ring_is_marked() {
    let mut c = Case::paper_baseline();
    c.output_step = 2e-3; // 500 Hz sampling, ring at 314 Hz
    c.duration = 1.0;
    let sim = simulate(&c).unwrap();
    assert!(
        sim.warnings.iter().any(|w| w.contains("alias")),
        "{:?}",
        sim.warnings
    );
    assert!(simulate(&Case::paper_baseline())
        .unwrap()
        .warnings
        .is_empty());
}

#[test]
fn hostile_settings_are_refused_before_any_work() {
    let refuse = |f: &dyn Fn(&mut Case), key: &str| {
        let mut c = Case::paper_baseline();
        f(&mut c);
        let err = simulate(&c).unwrap_err().to_string();
        assert!(err.starts_with(key), "{key}: {err}");
        assert!(err.len() < 400, "{err}");
    };
    refuse(&|c| c.solver.atol = 1e300, "atol");
    refuse(&|c| c.solver.rtol = 0.5, "rtol");
    // 1 MHz on the default 0.1 ms grid: refused, with the grid that would resolve it.
    refuse(
        &|c| c.drive = Drive::new(Waveform::Sine, 10e3, 1e6).unwrap(),
        "output_step",
    );
    // 50,000 s on the default grid: 5e8 output points.
    refuse(&|c| c.duration = 5e4, "output_step");
    // A pre-stretch that leaves no thickness is bad input, not a pull-in at t = 0.
    refuse(&|c| c.prestretch = 1e300, "prestretch");
    // Fewer than three output samples: nothing to measure.
    refuse(&|c| c.duration = 1e-4, "duration");
    let mut c = Case::paper_baseline();
    c.drive = Drive::new(Waveform::Sine, 10e3, 1e6).unwrap();
    let err = simulate(&c).unwrap_err().to_string();
    assert!(err.contains("output_step ≤ 5e-8"), "{err}");
    assert!(
        !err.contains("000000000"),
        "numbers in exponent form: {err}"
    );
}
