//! The film charged through a source resistance ([`deasim::physics::circuit`]) against
//! independent references: the ideal source as R → 0 (first order in R), the RC
//! charging curve of a small step, the RC low-pass of a sine's film voltage, the
//! voltage divider of a leaking film, and the energy balance of source work, field
//! energy, mechanics and losses.

// The platform's functions are this test's independent reference.
#![allow(clippy::disallowed_methods)]

use deasim::numerics::solver::{solve, OutputGrid, SolverSettings, Termination};
use deasim::physics::circuit::{capacitance, Circuit};
use deasim::physics::drive::{Drive, Waveform};
use deasim::run::case::Case;
use deasim::run::dynamics::DynamicModel;
use deasim::run::simulate::{simulate, Simulation};

/// The paper's baseline film (VHB4910, λp = 1.6, L0 = 40 mm, H0 = 1 mm) under a
/// drive, through R.
fn case(waveform: Waveform, volts: f64, hz: f64, duration: f64, r: f64) -> Case {
    let mut c = Case::paper_baseline();
    c.drive = Drive::new(waveform, volts, hz).unwrap();
    c.duration = duration;
    c.circuit.source_resistance = r;
    c.lyapunov = deasim::run::regime::LyapunovMode::Off;
    c
}

/// C(λ0) of the baseline film, F.
fn c_rest(c: &Case) -> f64 {
    let l0 = 1.0 / (c.prestretch * c.prestretch);
    capacitance(
        c.material.permittivity(),
        c.geometry.half_length(),
        c.geometry.half_thickness(),
        l0,
    )
}

fn film_voltage(sim: &Simulation) -> &[f64] {
    &sim.trajectory.electrical.as_ref().expect("a circuit run")[0]
}

/// R → 0 tends to the ideal source, the difference first order in R: the film
/// voltage lags the source by about τ = RC.
#[test]
fn a_vanishing_resistance_is_the_ideal_source() {
    let ideal = simulate(&case(Waveform::Sine, 1e4, 10.0, 0.1, 0.0)).unwrap();
    assert!(ideal.trajectory.electrical.is_none() && ideal.circuit.is_none());
    let gap = |r: f64| {
        let sim = simulate(&case(Waveform::Sine, 1e4, 10.0, 0.1, r)).unwrap();
        assert!(sim.status.is_ok());
        sim.trajectory
            .lambda
            .iter()
            .zip(&ideal.trajectory.lambda)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    let (coarse, fine) = (gap(1e3), gap(1e2));
    eprintln!("max |Δλ| at R = 1 kOhm {coarse:e}, 100 Ohm {fine:e}");
    // τ = 0.87 µs and 87 ns against a 10 Hz drive and a ~110 Hz ring.
    assert!(fine < 1e-7, "R = 100 Ohm: max |Δλ| = {fine:e}");
    let order = (coarse / fine).log10();
    assert!(
        (order - 1.0).abs() < 0.1,
        "observed order in R {order} ({coarse:e}, {fine:e})"
    );
}

/// A small DC step (100 V: λ moves by ~1e-6) charges the film as
/// Φ = V(1 − e^(−t/τ)), τ = RC(λ0).
#[test]
fn a_small_step_charges_the_film_as_an_rc_circuit() {
    let mut c = case(Waveform::Dc, 100.0, 10.0, 0.01, 1e6);
    c.output_step = 1e-5;
    let tau = 1e6 * c_rest(&c);
    let sim = simulate(&c).unwrap();
    let report = sim.circuit.unwrap();
    assert!((report.time_constant_s / tau - 1.0).abs() < 1e-12);
    assert!((tau - 8.67e-4).abs() < 1e-5, "τ = {tau}");
    let phi = film_voltage(&sim);
    let mut worst: f64 = 0.0;
    for (t, v) in sim.trajectory.time.iter().zip(phi) {
        let want = 100.0 * (1.0 - (-t / tau).exp());
        worst = worst.max((v - want).abs() / 100.0);
    }
    eprintln!("step: τ = {tau:e} s, worst deviation {worst:e} of V");
    assert!(worst < 1e-4, "worst deviation {worst:e} of the step");
    // The current starts at 2V/R (2V across the whole film) and decays with τ.
    let current = &sim.trajectory.electrical.as_ref().unwrap()[1];
    assert!((current[0] - 2.0 * 100.0 / 1e6).abs() < 1e-12);
}

/// A sine's film voltage is the source's low-passed: amplitude 1/√(1 + (ωτ)²).
#[test]
fn a_sine_film_voltage_follows_the_rc_low_pass() {
    let r = 1e6;
    for wt in [0.5, 1.0, 3.0] {
        let probe = case(Waveform::Sine, 100.0, 1.0, 1.0, r);
        let tau = r * c_rest(&probe);
        let f = wt / (2.0 * std::f64::consts::PI * tau);
        let periods = 40.0;
        let mut c = case(Waveform::Sine, 100.0, f, periods / f, r);
        c.output_step = 1.0 / (400.0 * f);
        let sim = simulate(&c).unwrap();
        assert!(sim.status.is_ok());
        let phi = film_voltage(&sim);
        // The last ten periods (the start-up transient has decayed by e^(−30)).
        let from = sim
            .trajectory
            .time
            .partition_point(|&t| t < (periods - 10.0) / f);
        let amplitude = phi[from..].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let want = 100.0 / (1.0 + wt * wt).sqrt();
        eprintln!("ωτ = {wt}: amplitude {amplitude:.6} V, low-pass {want:.6} V");
        assert!(
            // The peak of 400 samples per period reads low by ≤ (π/400)²/2 = 3e-5.
            (amplitude / want - 1.0).abs() < 3e-4,
            "ωτ = {wt}: amplitude {amplitude}, low-pass {want}"
        );
    }
}

/// A leaking film under DC settles at the divider's voltage V/(1 + R·G(λ)),
/// G = (σ/ε)·C.
#[test]
fn a_leaking_film_settles_at_the_voltage_divider() {
    let (r, sigma) = (1e9, 1e-11);
    let mut c = case(Waveform::Dc, 100.0, 10.0, 12.0, r);
    c.circuit.leakage_conductivity = sigma;
    c.output_step = 1e-3;
    let g = sigma / c.material.permittivity() * c_rest(&c);
    let sim = simulate(&c).unwrap();
    assert!(sim.status.is_ok());
    let phi = *film_voltage(&sim).last().unwrap();
    let want = 100.0 / (1.0 + r * g);
    eprintln!(
        "leaking film: {phi:.6} V, divider {want:.6} V (RG = {:.4})",
        r * g
    );
    assert!(
        (phi / want - 1.0).abs() < 1e-4,
        "film {phi} V, divider {want} V"
    );
    assert!(r * g > 0.1, "the divider must matter: RG = {}", r * g);
}

/// T + U_mech + ½CΦ² + losses − source work is constant along a run, whatever
/// the drive: a step and a sine, with field-dependent leakage and damping, through
/// the solver's states.
#[test]
fn the_energy_balance_closes() {
    // Unloaded, and with a load on the edges (its kinetic and spring energy and the
    // force's work are in the mechanics' energy).
    let loads = [
        deasim::physics::model::Load::default(),
        deasim::physics::model::Load {
            mass: 3e-3,
            stiffness: 2e3,
            force: 0.1,
        },
    ];
    for (waveform, load) in [Waveform::Dc, Waveform::Sine, Waveform::Square]
        .into_iter()
        .flat_map(|w| loads.map(|l| (w, l)))
    {
        let mut c = case(waveform, 8e3, 20.0, 0.15, 2e5);
        c.load = load;
        c.circuit.leakage_conductivity = 1e-12;
        c.circuit.leakage_field = Some(2e7);
        c.damping_ratio = 0.05;
        c.validate().unwrap();
        let m = <Circuit as DynamicModel<6>>::from_case(&c).unwrap();
        let s = SolverSettings {
            rtol: 1e-12,
            atol: 1e-14,
            ..SolverSettings::default()
        };
        let grid = OutputGrid::covering(c.duration, 1e-4).unwrap();
        let sol = solve(&m, m.initial_state(), c.duration, grid, &s).unwrap();
        assert_eq!(sol.termination, Termination::Completed);
        let balance = |y: &[f64; 6]| m.total_energy(y, 0.0) + m.dissipated_energy(y).unwrap();
        let b0 = balance(&sol.states[0]);
        let last = sol.states.last().unwrap();
        let work = last[3];
        assert!(work > 1e-4, "{waveform:?}: source work {work} J");
        // Each loss is a real share of the work, so the test sees all of them.
        assert!(last[4] > 1e-3 * work && last[5] > 1e-3 * work, "{last:?}");
        let drift = sol
            .states
            .iter()
            .map(|y| (balance(y) - b0).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "{waveform:?}: work {work:e} J, R loss {:e}, leak+damping {:e}, drift {drift:e}",
            last[4], last[5]
        );
        assert!(
            drift < 1e-11 * work,
            "{waveform:?}: drift {drift:e} J of {work:e} J"
        );
    }
}

/// Behind a resistance the field that breaks the film down is the film's, which
/// lags and stays below the source's: the run reports it, not the drive's.
#[test]
fn the_limits_see_the_film_voltage() {
    let ideal = simulate(&case(Waveform::Sine, 1e4, 10.0, 0.2, 0.0)).unwrap();
    let behind = simulate(&case(Waveform::Sine, 1e4, 10.0, 0.2, 5e7)).unwrap();
    let (e_ideal, e_behind) = (
        ideal.limits.peak_true_field_v_per_m,
        behind.limits.peak_true_field_v_per_m,
    );
    let phi = film_voltage(&behind);
    let peak_phi = phi.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(
        peak_phi < 0.9e4,
        "τ = 43 ms against 10 Hz: the film sees {peak_phi} V"
    );
    eprintln!("peak field ideal {e_ideal:e}, behind 50 MOhm {e_behind:e}, film {peak_phi} V");
    assert!(e_behind < 0.95 * e_ideal, "{e_behind:e} vs {e_ideal:e}");
    // The report's field is the film voltage over the thickness, at its peak.
    let at_samples = phi
        .iter()
        .zip(&behind.trajectory.lambda)
        .map(|(v, l)| v.abs() / (1e-3 * l))
        .fold(0.0, f64::max);
    assert!(e_behind >= at_samples * (1.0 - 1e-12) && e_behind < at_samples * 1.01);
}

/// The circuit is refused where it is not modelled, with the key named.
#[test]
fn unsupported_combinations_are_refused() {
    let mut c = case(Waveform::Sine, 1e4, 10.0, 0.1, 1e6);
    c.prestretch_y = Some(1.4);
    let e = c.validate().unwrap_err().to_string();
    assert!(
        e.contains("source_resistance") && e.contains("equi-biaxial"),
        "{e}"
    );
    let mut c = case(Waveform::Sine, 1e4, 10.0, 0.1, 0.0);
    c.circuit.leakage_conductivity = 1e-12;
    let e = c.validate().unwrap_err().to_string();
    assert!(
        e.contains("leakage_conductivity") && e.contains("source_resistance"),
        "{e}"
    );
}

/// A frequency sweep's RC roll-off: the Maxwell stress goes as Φ², so behind R the
/// steady amplitude of a small drive falls by 1/(1 + (ωτ)²) at each drive
/// frequency (ω = 2πf), across the resonance (ζ = 0.05, V0 = 1 kV).
#[test]
fn a_frequency_sweep_rolls_off_as_the_rc_low_pass_squared() {
    use deasim::analysis::response::{frequency_response, linear_frequencies};
    let mut ideal = case(Waveform::Sine, 1e3, 10.0, 1.0, 0.0);
    ideal.damping_ratio = 0.05;
    let mut behind = ideal.clone();
    behind.circuit.source_resistance = 1e6;
    let tau = 1e6 * c_rest(&behind);
    let freqs = linear_frequencies(100.0, 200.0, 11).unwrap();
    let (a, b) = (
        frequency_response(&ideal, &freqs, 60.0).unwrap(),
        frequency_response(&behind, &freqs, 60.0).unwrap(),
    );
    let mut worst: f64 = 0.0;
    for (p, q) in a.up.iter().zip(&b.up) {
        assert!(p.ok && q.ok);
        let wt = 2.0 * std::f64::consts::PI * p.drive_frequency_hz * tau;
        worst = worst.max((q.amplitude / p.amplitude * (1.0 + wt * wt) - 1.0).abs());
    }
    eprintln!("sweep roll-off: worst relative deviation {worst:e}");
    assert!(worst < 3e-3, "{worst:e}");
}

/// The regime analysis of a circuit run carries only the separation of λ, λ̇ and
/// the charge: the work and loss accumulators grow without bound along the run and,
/// carried along, shrank the tangent's finite-difference step to rounding noise
/// until the adaptive steps collapsed (5 s of the baseline through 1 MΩ ran for
/// hours). Its work is now of the order of the run's own, and its exponent that of
/// a damped periodic response (negative).
#[test]
fn the_regime_analysis_of_a_circuit_run_costs_about_a_run() {
    let mut c = case(Waveform::Sine, 10e3, 10.0, 5.0, 1e6);
    c.lyapunov = deasim::run::regime::LyapunovMode::Estimate;
    let sim = simulate(&c).unwrap();
    let r = sim.regime.as_ref().expect("a regime analysis");
    let own = sim.stats.rhs_evaluations;
    assert!(
        r.stats.rhs_evaluations < 20 * own,
        "tangent run {} RHS evaluations against the run's {own}",
        r.stats.rhs_evaluations
    );
    let l = r.lyapunov.expect("an exponent");
    assert!(l.exponent < 0.0, "{l:?}");
}
