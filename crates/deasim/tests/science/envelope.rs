//! The failure envelope against independent references: the energy method's dynamic
//! pull-in against simulation (bisection on the DC step voltage), its turning points
//! against the simulated extremes, the limits along a run against their definitions,
//! and the envelope's boundaries against the functions they are made of.

// The platform's functions are this test's independent reference.
#![allow(clippy::disallowed_methods)]

use deasim::numerics::solver::FailureKind;
use deasim::physics::drive::{Drive, Waveform};
use deasim::physics::envelope::{self, Limit};
use deasim::physics::material::{FailureLimits, Material};
use deasim::physics::model::Preload;
use deasim::run::case::Case;
use deasim::run::regime::LyapunovMode;
use deasim::run::simulate::{simulate, RunStatus};

fn material(text: &str) -> Material {
    Material::from_toml_str(text, "m").unwrap()
}

fn neo_hookean() -> Material {
    material("model = \"neo-hookean\"\nshear_modulus = 2.0e4\ndensity = 1000.0\nrelative_permittivity = 4.7\n")
}

fn gent() -> Material {
    material("model = \"gent\"\nshear_modulus = 2.0e4\njlim = 60.0\ndensity = 1000.0\nrelative_permittivity = 4.7\n")
}

/// A DC step of `volts` on `m` at pre-stretch `lp`, undamped, over `periods` rings.
fn step(m: &Material, lp: f64, preload: Preload, volts: f64, periods: f64) -> Case {
    let mut c = Case::paper_baseline();
    c.material = m.clone();
    c.prestretch = lp;
    c.preload = preload;
    c.drive = Drive::new(Waveform::Dc, volts, 10.0).unwrap();
    let f = c.model().unwrap().natural_frequency_hz();
    c.duration = periods / f;
    c.output_step = c.duration / 2000.0;
    c.lyapunov = LyapunovMode::Off;
    c.solver.rtol = 1e-10;
    c.solver.atol = 1e-12;
    c
}

/// Whether a step of `volts` pulls the film in (collapses, or snaps below the barrier
/// λ_m of the energy method) within `periods` rings.
fn pulls_in(m: &Material, lp: f64, preload: Preload, volts: f64, barrier: f64) -> bool {
    let sim = simulate(&step(m, lp, preload, volts, 30.0)).unwrap();
    match sim.status {
        RunStatus::Failed {
            kind: FailureKind::Collapsed,
            ..
        } => true,
        RunStatus::Ok => sim.indicators.unwrap().lambda_min < 0.9 * barrier,
        s => panic!("unexpected {s:?}"),
    }
}

/// The step voltage at which the film first pulls in, by bisection on simulations.
fn simulated_pull_in(m: &Material, lp: f64, preload: Preload, guess: f64, barrier: f64) -> f64 {
    let (mut lo, mut hi) = (0.9 * guess, 1.1 * guess);
    assert!(!pulls_in(m, lp, preload, lo, barrier), "{lo} V pulls in");
    assert!(
        pulls_in(m, lp, preload, hi, barrier),
        "{hi} V does not pull in"
    );
    for _ in 0..14 {
        let mid = 0.5 * (lo + hi);
        if pulls_in(m, lp, preload, mid, barrier) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn dynamic_pull_in_agrees_with_simulated_steps() {
    // Neo-Hookean without pre-stretch (the analytic case), a pre-stretched dead-loaded
    // film, a released film that starts past its static peak, and a Gent film.
    for (m, lp, preload) in [
        (neo_hookean(), 1.0, Preload::DeadLoad),
        (neo_hookean(), 1.5, Preload::DeadLoad),
        (neo_hookean(), 1.5, Preload::Released),
        (gent(), 1.2, Preload::DeadLoad),
    ] {
        let model = step(&m, lp, preload, 1.0, 1.0).model().unwrap();
        let d = model.dynamic_pull_in().unwrap();
        let vd = model.dynamic_pull_in_voltage().unwrap();
        let sim = simulated_pull_in(&m, lp, preload, vd, d.lambda);
        eprintln!(
            "{} λp {lp} {preload}: energy method {vd:.2} V, simulated {sim:.2} V ({:+.1e}), static {:.2} V",
            m.law().model_name(),
            sim / vd - 1.0,
            model.critical_voltage().unwrap()
        );
        assert!(
            (sim / vd - 1.0).abs() < 2e-5,
            "λp {lp} {preload}: simulated {sim} V, energy method {vd} V"
        );
        let vc = model.critical_voltage().unwrap();
        assert!(vd <= vc * (1.0 + 1e-9), "{vd} vs static {vc}");
    }
}

#[test]
fn the_step_swings_to_the_energy_methods_turning_point() {
    let m = neo_hookean();
    for frac in [0.3, 0.8, 0.97] {
        let c = step(&m, 1.3, Preload::DeadLoad, 1.0, 1.0);
        let model = c.model().unwrap();
        let d = model.dynamic_pull_in().unwrap();
        let volts = frac * d.field * c.geometry.half_thickness();
        let c = step(&m, 1.3, Preload::DeadLoad, volts, 3.0);
        let sim = simulate(&c).unwrap();
        let q = model.dead_load();
        let x = envelope::step_excursion(
            m.law(),
            m.permittivity(),
            q,
            model.initial_state()[0],
            volts / c.geometry.half_thickness(),
            Some(d),
        )
        .unwrap();
        let lmin = sim.indicators.unwrap().lambda_min;
        assert!(
            (lmin / x.thinnest - 1.0).abs() < 1e-7,
            "{frac}: simulated λmin {lmin}, energy method {}",
            x.thinnest
        );
    }
}

#[test]
fn the_limits_of_a_run_follow_their_definitions() {
    // A dead-loaded neo-Hookean film stepped to 0.8 V_d: the thinnest state sets the
    // peak true field and the largest in-plane stretch.
    let m = neo_hookean().with_limits(FailureLimits::new(Some(2.0e7), 0.5, Some(1.9)).unwrap());
    let c0 = step(&m, 1.3, Preload::DeadLoad, 1.0, 1.0);
    let vd = c0.model().unwrap().dynamic_pull_in_voltage().unwrap();
    let c = step(&m, 1.3, Preload::DeadLoad, 0.8 * vd, 3.0);
    let sim = simulate(&c).unwrap();
    let l = &sim.limits;
    let lmin = sim.indicators.as_ref().unwrap().lambda_min;
    let h0 = c.geometry.half_thickness();
    let peak = 0.8 * vd / (h0 * lmin);
    assert!((l.peak_true_field_v_per_m / peak - 1.0).abs() < 1e-9);
    let eb = 2.0e7 * lmin.powf(-0.5);
    assert!((l.breakdown_margin.unwrap() - (1.0 - peak / eb)).abs() < 1e-9);
    assert!((l.rupture_margin.unwrap() - (1.0 - lmin.powf(-0.5) / 1.9)).abs() < 1e-9);
    assert!((l.dynamic_pull_in_margin.unwrap() - 0.2).abs() < 1e-12);
    // The step is sudden: the Maxwell stress exceeds the pre-stress at once iff
    // ε(V/(H0 λ0))² > qλ0^(−1/2).
    let model = c.model().unwrap();
    let l0 = model.initial_state()[0];
    let lost_at_once =
        m.permittivity() * (0.8 * vd / (h0 * l0)).powi(2) > model.dead_load() / l0.sqrt();
    let lost = l.crossings.iter().any(|x| x.limit == Limit::TensionLoss);
    assert_eq!(
        lost,
        lost_at_once || l.min_in_plane_stress_pa.unwrap() < 0.0
    );
    // Crossings are in time order, each a time of the run.
    for w in l.crossings.windows(2) {
        assert!(w[0].time <= w[1].time);
    }
    // Above V_d the film collapses: the pull-in is the limit crossed, at the failure.
    let c = step(&m, 1.3, Preload::DeadLoad, 1.05 * vd, 30.0);
    let sim = simulate(&c).unwrap();
    let RunStatus::Failed { time, .. } = sim.status else {
        panic!("{:?}", sim.status)
    };
    assert!(sim
        .limits
        .crossings
        .iter()
        .any(|x| x.limit == Limit::PullIn && x.time == time));
}

#[test]
fn a_released_film_of_the_paper_loses_tension_when_it_swings_past_rest() {
    // The paper's baseline, released: the film retracts from λ = 0.39 past λ = 1
    // (in-plane compression) within its first swing.
    let mut c = Case::paper_baseline();
    c.preload = Preload::Released;
    c.duration = 0.2;
    c.lyapunov = LyapunovMode::Off;
    let sim = simulate(&c).unwrap();
    let ind = sim.indicators.as_ref().unwrap();
    assert!(ind.lambda_max > 1.0);
    let first = sim.limits.first().unwrap();
    assert_eq!(first.limit, Limit::TensionLoss);
    // It is lost no later than the first sample past λ = 1 (where −λW′ < 0).
    let t = &sim.trajectory;
    let past_rest = t.time[t.lambda.iter().position(|&l| l > 1.0).unwrap()];
    assert!(first.time <= past_rest, "{} vs {past_rest}", first.time);
    assert!(sim.warnings.iter().any(|w| w.contains("(tension_loss)")));
    // Held by its dead load, the same film keeps its tension under the 10 kV sine.
    c.preload = Preload::DeadLoad;
    let sim = simulate(&c).unwrap();
    assert!(sim.limits.min_in_plane_stress_pa.unwrap() > 0.0);
    assert!(sim.limits.crossings.is_empty());
}

#[test]
fn envelope_boundaries_are_where_their_limits_are_reached() {
    let m = neo_hookean().with_limits(FailureLimits::new(Some(8.0e7), 0.0, Some(2.6)).unwrap());
    let h0 = 1e-3;
    let lps: Vec<f64> = (0..13).map(|i| 1.0 + 0.25 * i as f64).collect();
    let rows = envelope::envelope(&m, h0, false, &lps, 30e3).unwrap();
    let (mu, eps) = (2.0e4, m.permittivity());
    // λp = 1: the classical static 0.687·√(μ/ε) and the energy method's 0.6470.
    let scale = (mu / eps).sqrt() * h0;
    assert!((rows[0].static_pull_in_v.unwrap() / scale - 0.68728).abs() < 1e-4);
    assert!((rows[0].dynamic_pull_in_v.unwrap() / scale - 0.64698).abs() < 1e-4);
    // An unstretched film has no tension to lose: any voltage wrinkles it.
    assert_eq!(rows[0].step_tension_loss_v, Some(0.0));
    for r in &rows {
        let model_q = deasim::physics::prestretch::nominal_prestress(&m, r.prestretch).unwrap();
        let l0 = 1.0 / (r.prestretch * r.prestretch);
        let d = envelope::dynamic_pull_in(m.law(), eps, model_q, l0);
        // Each step boundary below V_d, each ramp boundary below V_c.
        for v in [r.step_breakdown_v, r.step_rupture_v, r.step_tension_loss_v]
            .into_iter()
            .flatten()
        {
            assert!(r.dynamic_pull_in_v.is_none_or(|vd| v <= vd), "{r:?}");
        }
        if let Some(v) = r.step_breakdown_v.filter(|v| *v > 0.0) {
            // At the boundary the thin turning point carries exactly E_B.
            let x = envelope::step_excursion(m.law(), eps, model_q, l0, v / h0, d).unwrap();
            let ratio = v / (h0 * x.thinnest) / 8.0e7;
            assert!((ratio - 1.0).abs() < 1e-6, "λp {}: {ratio}", r.prestretch);
        }
        if let Some(v) = r.step_rupture_v.filter(|v| *v > 0.0) {
            let x = envelope::step_excursion(m.law(), eps, model_q, l0, v / h0, d).unwrap();
            assert!((x.thinnest.powf(-0.5) / 2.6 - 1.0).abs() < 1e-6, "{r:?}");
        }
        // A step is harsher than a slow ramp.
        if let (Some(s), Some(t)) = (r.static_allowable_v(), r.step_allowable_v()) {
            assert!(t <= s * (1.0 + 1e-9), "{r:?}");
        }
    }
    // Pre-stretched to the rupture stretch, the film is torn before any voltage.
    let torn = envelope::envelope(&m, h0, false, &[2.6], 30e3).unwrap();
    assert_eq!(torn[0].static_rupture_v, Some(0.0));
    assert_eq!(torn[0].step_rupture_v, Some(0.0));
}

/// The critical amplitude of a `dc` drive, found by simulation (a scan, then
/// bisection on the run's collapse), is the energy method's dynamic pull-in.
#[test]
fn the_critical_amplitude_of_a_step_is_the_dynamic_pull_in() {
    let m = neo_hookean();
    let c = step(&m, 1.0, Preload::DeadLoad, 1e4, 30.0);
    let vd = c.model().unwrap().dynamic_pull_in_voltage().unwrap();
    let found = deasim::analysis::critical::critical_amplitude(&c, 2e4, 8, 1e-6).unwrap();
    let v = found.voltage_v.unwrap();
    eprintln!(
        "critical step {v} V, energy method {vd} V, {} runs",
        found.runs
    );
    assert!((v / vd - 1.0).abs() < 2e-5, "{v} vs {vd}");
    assert!(found.survives_v < vd * (1.0 + 1e-5) && found.pulls_in_v.unwrap() > vd * (1.0 - 1e-5));
    assert_eq!(found.scan.len(), 8);
    assert!(!found.scan[4].1 && found.scan[5].1, "{:?}", found.scan);
    // Nothing below the bound: None, the bound survives.
    let none = deasim::analysis::critical::critical_amplitude(&c, 1e4, 2, 1e-3).unwrap();
    assert_eq!((none.voltage_v, none.survives_v, none.runs), (None, 1e4, 2));
}
