//! Physics of the model checked against independent references: conservation of
//! energy, the linearised natural frequency, the paper's dead-load vs released
//! behaviour, a cross-check against the `ode_solvers` crate, and determinism.

// The platform's functions are this test's independent reference.
#![allow(clippy::disallowed_methods)]

use approx::assert_relative_eq;
use deasim::numerics::solver::{Method, OdeSystem, SolverSettings};
use deasim::physics::drive::{Drive, Waveform};
use deasim::physics::material::Material;
use deasim::physics::model::{DeaModel, Geometry, Preload};
use deasim::run::case::Case;
use deasim::run::simulate::{simulate, Simulation};
use ode_solvers::{Dop853, Dopri5, Rk4, System, Vector2};

fn tight() -> SolverSettings {
    SolverSettings {
        method: Method::Dop853,
        rtol: 1e-13,
        atol: 1e-15,
        ..SolverSettings::default()
    }
}

fn run(f: impl FnOnce(&mut Case)) -> Simulation {
    let mut c = Case::paper_baseline();
    f(&mut c);
    simulate(&c).unwrap()
}

/// Under a constant field the Lagrangian has no explicit time dependence, so
/// T + U is a first integral of the equation of motion.
#[test]
fn total_energy_is_conserved_under_constant_field() {
    for preload in [Preload::DeadLoad, Preload::Released] {
        for volts in [0.0, 5e3, 1e4] {
            let mut c = Case::paper_baseline();
            c.drive = Drive::new(Waveform::Dc, volts, 10.0).unwrap();
            c.preload = preload;
            c.duration = 0.2;
            c.solver = tight();
            let model = c.model().unwrap();
            let sim = simulate(&c).unwrap();
            assert!(sim.status.is_ok());
            let tr = &sim.trajectory;
            let energy: Vec<f64> = (0..tr.time.len())
                .map(|i| model.total_energy(tr.lambda[i], tr.dlambda_dt[i], 1.0))
                .collect();
            // Scale: the largest kinetic or potential energy seen.
            let scale = (0..tr.time.len())
                .map(|i| model.kinetic_energy(tr.lambda[i], tr.dlambda_dt[i]))
                .fold(0.0, f64::max)
                .max(model.potential_energy(tr.lambda[0], 1.0).abs());
            if scale == 0.0 {
                continue; // no voltage, dead load: rest
            }
            let drift = energy
                .iter()
                .map(|e| (e - energy[0]).abs())
                .fold(0.0, f64::max);
            assert!(
                drift <= 1e-9 * scale,
                "{preload} {volts} V: drift {drift:e} of {scale:e}"
            );
        }
    }
}

/// A small DC step rings at the linearised natural frequency.
#[test]
fn small_oscillations_ring_at_the_linearised_frequency() {
    for material in Material::presets() {
        let sim = run(|c| {
            c.material = material.clone();
            c.drive = Drive::new(Waveform::Dc, 200.0, 1.0).unwrap();
            c.duration = 5.0;
        });
        let peak = sim.dominant.unwrap();
        let resolution = sim.spectrum.as_ref().unwrap().resolution();
        assert!(
            (peak.frequency_hz - sim.natural_frequency_hz).abs() <= resolution,
            "{}: ring at {} Hz, linearised {} Hz",
            material.name(),
            peak.frequency_hz,
            sim.natural_frequency_hz
        );
    }
}

/// Sine drive under dead load: the Maxwell stress goes as sin², so the film responds
/// at 2f; the initial state is an equilibrium and λ stays close to λp⁻².
#[test]
fn dead_load_film_responds_at_twice_the_drive_frequency() {
    let sim = run(|_| {});
    let peak = sim.dominant.unwrap();
    assert_relative_eq!(
        peak.frequency_hz,
        20.0,
        epsilon = sim.spectrum.as_ref().unwrap().resolution()
    );
    let ind = sim.indicators.unwrap();
    assert!(
        ind.lambda_max <= 0.390625 + 1e-4 && ind.lambda_min > 0.38,
        "{ind:?}"
    );
}

/// The paper's "alternating compression and expansion" at λp = 1.2 (λ from 0.66
/// up to 1.29) is what the *released* film does; under dead load λ stays near
/// λp⁻² = 0.694.
#[test]
fn paper_swing_above_one_is_the_released_film() {
    let dead = run(|c| c.prestretch = 1.2).indicators.unwrap();
    let released = run(|c| {
        c.prestretch = 1.2;
        c.preload = Preload::Released;
    })
    .indicators
    .unwrap();
    assert!(dead.lambda_max < 0.7 && dead.lambda_min > 0.67, "{dead:?}");
    assert!(
        released.lambda_max > 1.3 && released.lambda_min > 0.68,
        "{released:?}"
    );
    // The released film oscillates about the stress-free state λ = 1.
    assert!(released.lambda_min < 1.0 && released.lambda_max > 1.0);
}

/// Released at λp = 1.6 the film swings from λp⁻² to beyond 2 and back (energy
/// conservation fixes the turning points: U(λmin) = U(λmax) with no field).
#[test]
fn released_turning_points_have_equal_potential_energy() {
    let mut c = Case::paper_baseline();
    c.preload = Preload::Released;
    c.drive = Drive::new(Waveform::Sine, 0.0, 10.0).unwrap();
    c.duration = 0.02;
    c.output_step = 1e-5; // extremes are refined between samples to ~1e-6 at 1e-4 s
    c.solver = tight();
    let sim = simulate(&c).unwrap();
    let model = c.model().unwrap();
    let ind = sim.indicators.unwrap();
    assert_relative_eq!(ind.lambda_min, 0.390625, max_relative = 1e-9);
    let (u0, u1) = (
        model.potential_energy(ind.lambda_min, 0.0),
        model.potential_energy(ind.lambda_max, 0.0),
    );
    assert_relative_eq!(u0, u1, max_relative = 1e-6);
    assert!(
        ind.lambda_max > 2.0 && ind.lambda_max < 2.1,
        "{}",
        ind.lambda_max
    );
}

struct Reference(DeaModel);

impl System<f64, Vector2<f64>> for Reference {
    fn system(&self, t: f64, y: &Vector2<f64>, dy: &mut Vector2<f64>) {
        let piece = self.0.piece(t);
        let f = self.0.rhs(t, &[y[0], y[1]], piece);
        dy[0] = f[0];
        dy[1] = f[1];
    }
}

/// Our solvers against an independent implementation (the `ode_solvers` crate) on
/// the same right-hand side. DC drive: the problem is autonomous (ode_solvers'
/// DOP853 evaluates its 12th stage at c = 0 instead of 1, which only matters for
/// time-dependent right-hand sides). Its DOPRI5 is also compared on the sine drive.
/// (Found while writing this test: its DOPRI5 reports a wrong state at x_end; we
/// compare one output step earlier.)
#[test]
fn agrees_with_ode_solvers_crate() {
    let end = 0.1;
    for (waveform, preload) in [
        (Waveform::Dc, Preload::DeadLoad),
        (Waveform::Dc, Preload::Released),
        (Waveform::Sine, Preload::Released),
    ] {
        let mut c = Case::paper_baseline();
        c.drive = Drive::new(waveform, 1e4, 10.0).unwrap();
        c.preload = preload;
        c.duration = end;
        c.output_step = 1e-3;
        let model = c.model().unwrap();
        let y0 = model.initial_state();
        // Compared at every output time but the last: ode_solvers' DOPRI5 reports a
        // wrong state at x_end itself (its last dense-output point), see the note above.
        let k = 99; // t = 0.099 s
        let ours = |method: Method| {
            let mut cc = c.clone();
            cc.solver = SolverSettings {
                method,
                rtol: 1e-12,
                atol: 1e-14,
                dt: 1e-6,
                ..SolverSettings::default()
            };
            let s = simulate(&cc).unwrap();
            assert_relative_eq!(s.trajectory.time[k], 0.099, max_relative = 1e-12);
            s.trajectory.lambda[k]
        };
        let mut d5 = Dopri5::new(
            Reference(model.clone()),
            0.0,
            end,
            1e-3,
            Vector2::new(y0[0], y0[1]),
            1e-12,
            1e-14,
        );
        d5.integrate().unwrap();
        assert_relative_eq!(d5.x_out()[k], 0.099, max_relative = 1e-12);
        let theirs_dopri5 = d5.y_out()[k][0];
        let mut r4 = Rk4::new(
            Reference(model.clone()),
            0.0,
            Vector2::new(y0[0], y0[1]),
            end,
            1e-6,
        );
        r4.integrate().unwrap();
        assert_relative_eq!(r4.x_out()[99_000], 0.099, max_relative = 1e-9);
        let theirs_rk4 = r4.y_out()[99_000][0];
        for (name, ours, theirs) in [
            ("dopri5", ours(Method::Dopri5), theirs_dopri5),
            ("dop853", ours(Method::Dop853), theirs_dopri5),
            ("rk4", ours(Method::Rk4), theirs_rk4),
        ] {
            assert!(
                (ours - theirs).abs() < 1e-8,
                "{waveform} {preload} {name}: {ours} vs {theirs}"
            );
        }
        if waveform == Waveform::Dc {
            let mut d8 = Dop853::new(
                Reference(model.clone()),
                0.0,
                end,
                1e-3,
                Vector2::new(y0[0], y0[1]),
                1e-12,
                1e-14,
            );
            d8.integrate().unwrap();
            assert_relative_eq!(d8.x_out()[k], 0.099, max_relative = 1e-12);
            let theirs = d8.y_out()[k][0];
            assert!(
                (ours(Method::Dop853) - theirs).abs() < 1e-8,
                "dop853 dc: {theirs}"
            );
        }
    }
}

/// Same inputs, same bits — also when runs happen on several threads at once.
#[test]
fn simulations_are_bit_identical_across_runs_and_threads() {
    let cases: Vec<Case> = [Preload::DeadLoad, Preload::Released]
        .into_iter()
        .flat_map(|p| {
            Waveform::ALL.into_iter().map(move |w| {
                let mut c = Case::paper_baseline();
                c.preload = p;
                c.drive = Drive::new(w, 1e4, 10.0).unwrap();
                c.duration = 0.3;
                c
            })
        })
        .collect();
    let bits = |s: &Simulation| -> Vec<u64> {
        s.trajectory
            .lambda
            .iter()
            .chain(&s.trajectory.dlambda_dt)
            .map(|x| x.to_bits())
            .collect()
    };
    let serial: Vec<Vec<u64>> = cases.iter().map(|c| bits(&simulate(c).unwrap())).collect();
    let parallel: Vec<Vec<u64>> = std::thread::scope(|s| {
        let handles: Vec<_> = cases
            .iter()
            .map(|c| s.spawn(move || bits(&simulate(c).unwrap())))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(serial, parallel);
}

/// Thickness scales the field (E = V₀/H₀), length the inertia (B = 6/(ρL₀²)).
#[test]
fn geometry_enters_through_field_and_inertia() {
    // Halving L₀ at fixed A·... : the linearised frequency scales as 1/L₀ when A ≪ 1.
    let f = |l0: f64| {
        let mut c = Case::paper_baseline();
        c.geometry = Geometry::new(l0, 1e-4).unwrap();
        c.model().unwrap().natural_frequency_hz()
    };
    assert_relative_eq!(f(0.02) / f(0.04), 2.0, max_relative = 1e-4);
}

/// With viscous damping, T + U + (energy dissipated) is conserved under a constant
/// field, and the dissipated energy never decreases.
#[test]
fn damped_energy_balance() {
    for preload in [Preload::DeadLoad, Preload::Released] {
        let mut c = Case::paper_baseline();
        c.drive = Drive::new(Waveform::Dc, 1e4, 10.0).unwrap();
        c.preload = preload;
        c.damping_ratio = 0.05;
        c.duration = 0.1;
        c.output_step = 1e-6;
        c.solver = tight();
        let model = c.model().unwrap();
        let sim = simulate(&c).unwrap();
        let tr = &sim.trajectory;
        let mut dissipated = 0.0;
        let mut worst: f64 = 0.0;
        let e0 = model.total_energy(tr.lambda[0], tr.dlambda_dt[0], 1.0);
        let scale = (0..tr.time.len())
            .map(|i| model.kinetic_energy(tr.lambda[i], tr.dlambda_dt[i]))
            .fold(0.0, f64::max);
        for i in 1..tr.time.len() {
            let p0 = model.dissipation_power(tr.lambda[i - 1], tr.dlambda_dt[i - 1]);
            let p1 = model.dissipation_power(tr.lambda[i], tr.dlambda_dt[i]);
            assert!(p0 >= 0.0 && p1 >= 0.0);
            dissipated += 0.5 * (p0 + p1) * (tr.time[i] - tr.time[i - 1]); // trapezoid, O(Δt²)
            let balance = model.total_energy(tr.lambda[i], tr.dlambda_dt[i], 1.0) + dissipated - e0;
            worst = worst.max(balance.abs());
        }
        assert!(dissipated > 0.0);
        assert!(
            worst <= 1e-4 * scale,
            "{preload}: balance off by {worst:e} of {scale:e}"
        );
    }
}

/// A small DC step on a damped film is a linear oscillator's step response:
/// Mp = exp(−πζ/√(1−ζ²)), and it settles.
#[test]
fn damped_small_step_overshoot_matches_linear_theory() {
    for zeta in [0.05, 0.2] {
        let sim = run(|c| {
            c.drive = Drive::new(Waveform::Dc, 300.0, 1.0).unwrap();
            c.damping_ratio = zeta;
            c.duration = 1.0;
            c.output_step = 1e-5;
        });
        let ind = sim.indicators.unwrap();
        let mp = 100.0 * (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
        assert_relative_eq!(ind.overshoot_percent.unwrap(), mp, max_relative = 0.01);
        let ts = ind.settling_time.unwrap();
        let env = -(0.01f64 * (1.0 - zeta * zeta).sqrt()).ln()
            / (zeta * 2.0 * std::f64::consts::PI * sim.natural_frequency_hz);
        assert!(ts <= env * 1.05, "ζ = {zeta}: Ts {ts} vs envelope {env}");
    }
}

/// The paper's baseline settles once it is damped.
#[test]
fn damped_baseline_settles() {
    let sim = run(|c| c.damping_ratio = 0.05);
    let ind = sim.indicators.unwrap();
    assert!(ind.settling_time.is_some(), "{ind:?}");
    let released = run(|c| {
        c.damping_ratio = 0.05;
        c.preload = Preload::Released;
    })
    .indicators
    .unwrap();
    assert!(released.settling_time.is_some(), "{released:?}");
}

/// A damping coefficient c makes the small free ring of a DC step decay as e^(−ct/2):
/// successive maxima of λ − λ∞ one damped period T_d apart shrink by e^(−cT_d/2).
#[test]
fn damping_coefficient_sets_the_decay_rate() {
    let c_rate = 40.0;
    let sim = run(|c| {
        c.drive = Drive::new(Waveform::Dc, 300.0, 1.0).unwrap();
        c.damping_coefficient = c_rate;
        c.duration = 0.05;
        c.output_step = 1e-6;
    });
    let tr = &sim.trajectory;
    let end = *tr.lambda.last().unwrap();
    // λ∞ from the last samples is not reached yet; use the mean of two successive
    // extremes instead: maxima and minima of λ(t).
    let peaks: Vec<(f64, f64)> = (1..tr.time.len() - 1)
        .filter(|&i| tr.lambda[i] > tr.lambda[i - 1] && tr.lambda[i] >= tr.lambda[i + 1])
        .map(|i| (tr.time[i], tr.lambda[i]))
        .collect();
    let troughs: Vec<f64> = (1..tr.time.len() - 1)
        .filter(|&i| tr.lambda[i] < tr.lambda[i - 1] && tr.lambda[i] <= tr.lambda[i + 1])
        .map(|i| tr.lambda[i])
        .collect();
    assert!(
        peaks.len() >= 4 && troughs.len() >= 4,
        "{} peaks",
        peaks.len()
    );
    // Peak-to-trough swings decay by e^(−cT_d/2) per period.
    let swing = |k: usize| peaks[k].1 - troughs[k];
    let td = peaks[2].0 - peaks[1].0;
    let measured = swing(2) / swing(1);
    let expected = (-c_rate * td / 2.0).exp();
    assert_relative_eq!(measured, expected, max_relative = 2e-3);
    assert!(end.is_finite());
    // Setting c = 2ζωₙ is the same model as the ratio ζ.
    let zeta = 0.05;
    let by_ratio = run(|c| {
        c.damping_ratio = zeta;
        c.duration = 0.2;
    });
    let wn = 2.0 * std::f64::consts::PI * by_ratio.natural_frequency_hz;
    let by_rate = run(|c| {
        c.damping_coefficient = 2.0 * zeta * wn;
        c.duration = 0.2;
    });
    let worst = by_ratio
        .trajectory
        .lambda
        .iter()
        .zip(&by_rate.trajectory.lambda)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-10, "{worst:e}");
    // Both at once are refused.
    let mut c = Case::paper_baseline();
    c.damping_ratio = 0.05;
    c.damping_coefficient = 10.0;
    assert!(c.validate().unwrap_err().to_string().contains("not both"));
}
