//! A lumped load on the film's edges ([`deasim::physics::model::Load`]) against independent
//! references: no load is the unloaded run to the bit; energy is conserved undamped
//! and balanced through a circuit with losses; a very stiff spring blocks the motion
//! and carries the blocked force; the linearised frequency is the simulated ring's
//! and √(k_eff/m_eff)/2π; DPRKN12 (constant-mass coordinate) agrees with DOP853.

use deasim::numerics::solver::Method;
use deasim::physics::model::Load;
use deasim::run::case::{Case, CaseBuilder, RawValue};
use deasim::run::simulate::simulate;

fn case(settings: &[(&str, &str)]) -> Case {
    let mut b = CaseBuilder::new();
    for (k, v) in settings {
        b.set(k, &RawValue::Text(v.to_string()), None).unwrap();
    }
    b.build().unwrap()
}

#[test]
fn no_load_is_the_unloaded_run_to_the_bit() {
    for solver in ["dprkn12", "dop853", "rk4"] {
        let base = [("duration", "0.2s"), ("solver", solver)];
        let plain = simulate(&case(&base)).unwrap();
        let mut zero = base.to_vec();
        zero.extend([
            ("load_mass", "0kg"),
            ("load_stiffness", "0N/m"),
            ("load_force", "0N"),
        ]);
        let zeroed = simulate(&case(&zero)).unwrap();
        assert_eq!(
            plain.trajectory.lambda, zeroed.trajectory.lambda,
            "{solver}"
        );
        assert_eq!(
            plain.trajectory.dlambda_dt, zeroed.trajectory.dlambda_dt,
            "{solver}"
        );
        assert_eq!(plain.natural_frequency_hz, zeroed.natural_frequency_hz);
    }
}

#[test]
fn an_undamped_loaded_film_conserves_its_energy() {
    // A constant field (a step), every part of the load at once.
    let c = case(&[
        ("waveform", "dc"),
        ("voltage", "6kV"),
        ("load_mass", "3g"),
        ("load_stiffness", "2kN/m"),
        ("load_force", "0.2N"),
        ("duration", "0.05s"),
        ("solver", "dop853"),
        ("rtol", "1e-13"),
        ("atol", "1e-15"),
        ("lyapunov", "off"),
    ]);
    let sim = simulate(&c).unwrap();
    let m = c.model().unwrap();
    let tr = &sim.trajectory;
    let h = |k: usize| m.total_energy(tr.lambda[k], tr.dlambda_dt[k], 1.0);
    let h0 = h(0);
    let swing = (0..tr.lambda.len())
        .map(|k| m.kinetic_energy(tr.lambda[k], tr.dlambda_dt[k]))
        .fold(0.0, f64::max);
    let drift = (0..tr.lambda.len())
        .map(|k| (h(k) - h0).abs())
        .fold(0.0, f64::max);
    assert!(swing > 0.0);
    assert!(drift < 1e-9 * swing, "drift {drift:e} of kinetic {swing:e}");
}

#[test]
fn a_very_stiff_spring_blocks_the_motion_and_carries_the_blocked_force() {
    let settle = |k: &str| {
        let c = case(&[
            ("waveform", "dc"),
            ("film_voltage", "20kV"),
            ("load_stiffness", k),
            ("damping_ratio", "0.7"),
            ("duration", "0.05s"),
            ("lyapunov", "off"),
        ]);
        let sim = simulate(&c).unwrap();
        let m = c.model().unwrap();
        let last = *sim.trajectory.lambda.last().unwrap();
        let u = m.edge_displacement(last);
        (c, u)
    };
    let (c, free) = settle("0N/m");
    let blocked = deasim::run::physical::blocked_force(&c, c.drive.amplitude());
    let k_film = c.model().unwrap().effective_stiffness_n_per_m(1.0 / 2.56);
    let mut last_ratio = 0.0;
    for factor in [10.0, 100.0, 1000.0] {
        let k = factor * k_film;
        let (_, u) = settle(&format!("{k}"));
        // The spring's force k·u tends to the blocked force as k/k_film grows, and
        // the stroke to zero, both as 1/(1 + k/k_film) to first order.
        let ratio = k * u / blocked;
        assert!(u < free / factor * 1.2, "{factor}: u {u:e} free {free:e}");
        assert!(
            (ratio - 1.0).abs() < 2.0 / factor,
            "{factor}: k·u / F_b = {ratio}"
        );
        assert!(ratio > last_ratio);
        last_ratio = ratio;
    }
}

#[test]
fn the_linearised_frequency_is_the_simulated_rings_and_the_effective_ones() {
    let load = [("load_mass", "4g"), ("load_stiffness", "3kN/m")];
    let mut settings = vec![
        ("waveform", "dc"),
        ("voltage", "500V"),
        ("duration", "0.2s"),
        ("output_step", "1e-5"),
        ("lyapunov", "off"),
    ];
    settings.extend(load);
    let c = case(&settings);
    let sim = simulate(&c).unwrap();
    let m = c.model().unwrap();
    let fn_bias = sim.natural_frequency_at_v0_hz.unwrap();
    // The ring's period from the upward crossings of its mean.
    let tr = &sim.trajectory;
    let mean = tr.lambda.iter().sum::<f64>() / tr.lambda.len() as f64;
    let mut ups = Vec::new();
    for k in 1..tr.lambda.len() {
        let (a, b) = (tr.lambda[k - 1] - mean, tr.lambda[k] - mean);
        if a < 0.0 && b >= 0.0 {
            ups.push(tr.time[k - 1] + (tr.time[k] - tr.time[k - 1]) * a / (a - b));
        }
    }
    let period = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64;
    assert!(
        (1.0 / period / fn_bias - 1.0).abs() < 2e-3,
        "ring {} Hz, linearised {fn_bias} Hz",
        1.0 / period
    );
    // By hand: fₙ at rest is √(k_eff/m_eff)/2π, m_eff the film's m_f/6·(1 + 2Aλ³)
    // plus the load's, and the spring adds exactly its k to k_eff.
    let rest = 1.0 / 2.56;
    let (k_eff, m_eff) = (
        m.effective_stiffness_n_per_m(rest),
        m.effective_mass_kg(rest),
    );
    let by_hand = (k_eff / m_eff).sqrt() / (2.0 * std::f64::consts::PI);
    assert!((by_hand / sim.natural_frequency_hz - 1.0).abs() < 1e-12);
    let bare = case(&[]).model().unwrap();
    let (l0, h0) = (c.geometry.half_length(), c.geometry.half_thickness());
    let film_mass = 8.0 * c.material.density() * l0 * l0 * h0;
    let a = (h0 / l0).powi(2);
    let film = film_mass / 6.0 * (1.0 + 2.0 * a * rest.powi(3));
    assert!((m_eff - (film + 4e-3)).abs() < 1e-15, "{m_eff} {film}");
    let spring = k_eff - bare.effective_stiffness_n_per_m(rest);
    assert!((spring / 3e3 - 1.0).abs() < 1e-9, "{spring}");
}

#[test]
fn dprkn12_follows_dop853_on_a_loaded_film() {
    let base = [
        ("load_mass", "5g"),
        ("load_stiffness", "1kN/m"),
        ("load_force", "0.1N"),
        ("duration", "0.2s"),
        ("lyapunov", "off"),
    ];
    let run = |solver: &str| {
        let mut s = base.to_vec();
        s.push(("solver", solver));
        let c = case(&s);
        if solver == "auto" {
            assert_eq!(
                c.method(),
                Method::Dprkn12,
                "auto picks dprkn12 for a loaded film"
            );
        }
        simulate(&c).unwrap().trajectory.lambda
    };
    let (a, b) = (run("auto"), run("dop853"));
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "{worst:e}");
}

#[test]
fn a_load_is_refused_where_it_is_not_modelled_and_bounded() {
    let mut b = CaseBuilder::new();
    for (k, v) in [("prestretch_y", "2.0"), ("load_mass", "1g")] {
        b.set(k, &RawValue::Text(v.into()), None).unwrap();
    }
    let e = b.build().unwrap_err().to_string();
    assert!(
        e.contains("prestretch_y") && e.contains("equi-biaxial"),
        "{e}"
    );
    for (k, v) in [
        ("load_mass", "-1g"),
        ("load_stiffness", "1e300"),
        ("load_force", "1e300"),
    ] {
        let mut b = CaseBuilder::new();
        let r = b
            .set(k, &RawValue::Text(v.into()), None)
            .and_then(|_| b.build().map(|_| ()));
        let e = r.unwrap_err().to_string();
        assert!(e.contains(k), "{k}: {e}");
    }
    assert!(Load::default().is_none());
}
