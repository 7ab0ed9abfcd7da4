//! A stretch-dependent permittivity ε(λ) = ε·λ^β ([`deasim::physics::material::Dielectric`])
//! against independent references: the neo-Hookean pull-in in closed form, the
//! energy it must conserve (its force is the energy's derivative), the static curve
//! a damped run settles on, the energy method's dynamic pull-in against simulated
//! steps, and the circuit's energy balance.

// The platform's functions are this test's independent reference.
#![allow(clippy::disallowed_methods)]

use deasim::numerics::solver::{solve, OutputGrid, SolverSettings, Termination};
use deasim::physics::circuit::Circuit;
use deasim::physics::drive::{Drive, Waveform};
use deasim::physics::material::{Dielectric, Material};
use deasim::physics::model::Preload;
use deasim::run::case::Case;
use deasim::run::dynamics::DynamicModel;
use deasim::run::regime::LyapunovMode;
use deasim::run::simulate::simulate;

const NH: &str = "model = \"neo-hookean\"\nshear_modulus = 2.0e4\ndensity = 1000.0\nrelative_permittivity = 4.7\n";

fn neo_hookean(beta: f64) -> Material {
    Material::from_toml_str(&format!("{NH}permittivity_exponent = {beta}\n"), "nh").unwrap()
}

/// A neo-Hookean film at λp = 1 (q = 0): E² = μ(λ − λ⁴)/(ε(1 − β/2)λ^β) peaks where
/// (1 − 4λ³) = β(1 − λ³), λc³ = (1 − β)/(4 − β).
#[test]
fn the_neo_hookean_pull_in_moves_as_the_closed_form_says() {
    for beta in [-0.5, 0.0, 0.3, 0.8] {
        let m = neo_hookean(beta);
        let d = m.dielectric();
        let p = deasim::physics::statics::pull_in(m.law(), d, 0.0, 1.0).unwrap();
        let lc = ((1.0 - beta) / (4.0 - beta)).cbrt();
        let ec = (2e4 * (lc - lc.powi(4))
            / (m.permittivity() * (1.0 - 0.5 * beta) * lc.powf(beta)))
        .sqrt();
        assert!(
            (p.lambda / lc - 1.0).abs() < 1e-6,
            "β {beta}: λc {} vs {lc}",
            p.lambda
        );
        assert!(
            (p.field / ec - 1.0).abs() < 1e-10,
            "β {beta}: Ec {} vs {ec}",
            p.field
        );
    }
}

fn step(m: &Material, lp: f64, volts: f64, duration: f64) -> Case {
    let mut c = Case::paper_baseline();
    c.material = m.clone();
    c.prestretch = lp;
    c.drive = Drive::new(Waveform::Dc, volts, 10.0).unwrap();
    c.duration = duration;
    c.output_step = duration / 2000.0;
    c.lyapunov = LyapunovMode::Off;
    c
}

/// Under a constant field, T + U (with ½ε(λ)Ẽ² in U) is conserved by Eq. (19) with
/// ε_f(λ) in its force, on the interpolated right-hand side the runs use: the force
/// is the energy's derivative.
#[test]
fn the_energy_is_conserved_with_a_stretch_dependent_permittivity() {
    for beta in [-0.6, 0.5] {
        let vhb = Material::vhb4910()
            .with_permittivity_exponent(beta)
            .unwrap();
        for (m, lp, volts) in [(vhb, 1.6, 1.5e4), (neo_hookean(beta), 1.3, 4e3)] {
            let c = step(&m, lp, volts, 0.1);
            let model = c.model().unwrap().tabulated();
            let s = SolverSettings {
                rtol: 1e-12,
                atol: 1e-14,
                ..SolverSettings::default()
            };
            let grid = OutputGrid::covering(c.duration, 1e-4).unwrap();
            let sol = solve(&model, model.initial_state(), c.duration, grid, &s).unwrap();
            assert_eq!(sol.termination, Termination::Completed);
            let e = |y: &[f64; 2]| model.total_energy(y[0], y[1], 1.0);
            let e0 = e(&sol.states[0]);
            let swing = sol
                .states
                .iter()
                .map(|y| model.kinetic_energy(y[0], y[1]))
                .fold(0.0, f64::max);
            let drift = sol
                .states
                .iter()
                .map(|y| (e(y) - e0).abs())
                .fold(0.0, f64::max);
            assert!(swing > 0.0);
            assert!(
                drift < 1e-8 * swing,
                "β {beta}: drift {drift:e} of {swing:e} J"
            );
        }
    }
}

/// A damped DC run settles where the static curve (with ε_f) says.
#[test]
fn a_damped_run_settles_on_the_static_curve() {
    for beta in [-0.5, 0.6] {
        let m = neo_hookean(beta);
        let mut c = step(&m, 1.5, 3e3, 3.0);
        c.damping_ratio = 0.5;
        c.preload = Preload::DeadLoad;
        let sim = simulate(&c).unwrap();
        assert!(sim.status.is_ok());
        let model = c.model().unwrap();
        let want = deasim::physics::statics::equilibrium(
            m.law(),
            model.dielectric(),
            model.dead_load(),
            model.rest_stretch(),
            3e3 / 1e-3,
        )
        .unwrap();
        let got = *sim.trajectory.lambda.last().unwrap();
        assert!((got / want - 1.0).abs() < 1e-8, "β {beta}: {got} vs {want}");
        // and the constant permittivity's equilibrium is elsewhere.
        let constant = deasim::physics::statics::equilibrium(
            m.law(),
            m.permittivity(),
            model.dead_load(),
            model.rest_stretch(),
            3e3 / 1e-3,
        )
        .unwrap();
        assert!((constant / want - 1.0).abs() > 1e-3);
    }
}

/// The energy method's dynamic pull-in (with ε(λ) in the energy) is the step
/// voltage at which simulated runs start to collapse.
#[test]
fn the_dynamic_pull_in_agrees_with_simulated_steps() {
    for beta in [-0.4, 0.4] {
        let m = neo_hookean(beta);
        let c = step(&m, 1.0, 1e4, 0.5);
        let vd = c.model().unwrap().dynamic_pull_in_voltage().unwrap();
        let found = deasim::analysis::critical::critical_amplitude(&c, 2.0 * vd, 4, 1e-6).unwrap();
        let v = found.voltage_v.unwrap();
        eprintln!("β {beta}: energy method {vd} V, simulated {v} V");
        assert!((v / vd - 1.0).abs() < 2e-5, "β {beta}: {v} vs {vd}");
    }
}

/// The circuit with C(λ) = C₀λ^β/λ² keeps its energy balance.
#[test]
fn the_circuit_balance_closes_with_a_stretch_dependent_permittivity() {
    let m = Material::vhb4910().with_permittivity_exponent(0.5).unwrap();
    let mut c = step(&m, 1.6, 8e3, 0.1);
    c.drive = Drive::new(Waveform::Sine, 8e3, 20.0).unwrap();
    c.circuit.source_resistance = 2e5;
    c.circuit.leakage_conductivity = 1e-12;
    c.circuit.leakage_field = Some(2e7);
    c.validate().unwrap();
    let model = <Circuit as DynamicModel<6>>::from_case(&c).unwrap();
    let s = SolverSettings {
        rtol: 1e-12,
        atol: 1e-14,
        ..SolverSettings::default()
    };
    let grid = OutputGrid::covering(c.duration, 1e-4).unwrap();
    let sol = solve(&model, model.initial_state(), c.duration, grid, &s).unwrap();
    assert_eq!(sol.termination, Termination::Completed);
    let b = |y: &[f64; 6]| model.total_energy(y, 0.0) + model.dissipated_energy(y).unwrap();
    let b0 = b(&sol.states[0]);
    let work = sol.states.last().unwrap()[3];
    let drift = sol
        .states
        .iter()
        .map(|y| (b(y) - b0).abs())
        .fold(0.0, f64::max);
    assert!(
        work > 1e-4 && drift < 1e-11 * work,
        "drift {drift:e} of {work:e} J"
    );
    // The time constant uses C(λ0) = C0·λ0^β/λ0².
    let l0 = 1.0 / 2.56;
    let d = Dielectric::new(m.permittivity(), 0.5).unwrap();
    let cap = deasim::physics::circuit::capacitance(d, 0.04, 0.001, l0);
    assert!((model.time_constant(l0) / (2e5 * cap) - 1.0).abs() < 1e-14);
}

/// The 2-DOF biaxial model does not take a stretch-dependent permittivity.
#[test]
fn the_biaxial_model_refuses_it() {
    let mut c = step(&neo_hookean(0.3), 1.4, 1e3, 0.1);
    c.prestretch_y = Some(1.2);
    let e = c.validate().unwrap_err().to_string();
    assert!(e.contains("permittivity_exponent"), "{e}");
}
