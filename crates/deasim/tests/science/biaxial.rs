//! The general biaxial (two-degree-of-freedom) model against independent
//! references: it coincides with the one-degree-of-freedom Eq. (19) when the
//! pre-stretch is equi-biaxial, it conserves T + U under a constant field, and its
//! dead loads hold an unequal pre-stretch at rest.

// The platform's functions are this test's independent reference.
#![allow(clippy::disallowed_methods)]

use deasim::numerics::solver::{solve, Method, OutputGrid, SolverSettings, Termination};
use deasim::physics::biaxial::BiaxialModel;
use deasim::physics::drive::{Drive, Waveform};
use deasim::physics::material::Material;
use deasim::physics::model::{DeaModel, Geometry, Preload};
use deasim::run::case::Case;
use deasim::run::simulate::simulate;

fn tight() -> SolverSettings {
    SolverSettings {
        method: Method::Dop853,
        rtol: 1e-12,
        atol: 1e-14,
        ..SolverSettings::default()
    }
}

#[test]
fn equi_biaxial_two_dof_is_the_one_dof_model() {
    let geometry = Geometry::new(0.01, 1e-3).unwrap();
    for material in [Material::vhb4910(), Material::pdms_sc2()] {
        for preload in [Preload::DeadLoad, Preload::Released] {
            for waveform in [Waveform::Sine, Waveform::Square] {
                let drive = Drive::new(waveform, 10e3, 10.0).unwrap();
                let one = DeaModel::new(&material, geometry, 1.6, preload, drive).unwrap();
                let two =
                    BiaxialModel::new(&material, geometry, (1.6, 1.6), preload, drive).unwrap();
                let grid = OutputGrid::covering(0.1, 1e-4).unwrap();
                let a = solve(&one, one.initial_state(), 0.1, grid, &tight()).unwrap();
                let b = solve(&two, two.initial_state(), 0.1, grid, &tight()).unwrap();
                assert!(matches!(a.termination, Termination::Completed));
                assert!(matches!(b.termination, Termination::Completed));
                let mut worst: f64 = 0.0;
                for (ya, yb) in a.states.iter().zip(&b.states) {
                    let (l3, v3) = BiaxialModel::thickness(yb);
                    worst = worst.max((ya[0] - l3).abs()).max(1e-4 * (ya[1] - v3).abs());
                    // λ₁ = λ₂ throughout.
                    assert!((yb[0] - yb[1]).abs() < 1e-9 * yb[0]);
                }
                assert!(
                    worst < 1e-7,
                    "{} {preload} {waveform:?}: {worst:e}",
                    material.name()
                );
            }
        }
    }
}

#[test]
fn energy_is_conserved_under_a_constant_field_with_unequal_prestretch() {
    let geometry = Geometry::new(0.02, 0.5e-3).unwrap();
    for preload in [Preload::DeadLoad, Preload::Released] {
        let drive = Drive::new(Waveform::Dc, 5e3, 10.0).unwrap();
        let m =
            BiaxialModel::new(&Material::vhb4910(), geometry, (2.0, 1.2), preload, drive).unwrap();
        let grid = OutputGrid::covering(0.05, 1e-5).unwrap();
        let sol = solve(&m, m.initial_state(), 0.05, grid, &tight()).unwrap();
        assert!(matches!(sol.termination, Termination::Completed));
        let e0 = m.total_energy(&sol.states[0], 1.0);
        let scale = sol
            .states
            .iter()
            .map(|y| m.kinetic_energy(y))
            .fold(0.0, f64::max);
        assert!(scale > 0.0);
        for y in &sol.states {
            let drift = (m.total_energy(y, 1.0) - e0).abs();
            assert!(
                drift < 1e-8 * scale,
                "{preload}: drift {drift:e} of {scale:e}"
            );
        }
        // The two in-plane stretches move differently.
        let last = sol.states.last().unwrap();
        assert!((last[0] / 2.0 - last[1] / 1.2).abs() > 1e-6);
    }
}

#[test]
fn dead_loads_hold_a_uniaxial_prestretch_at_rest() {
    let mut c = Case::paper_baseline();
    c.prestretch = 2.0;
    c.prestretch_y = Some(1.0);
    c.drive = Drive::new(Waveform::Dc, 0.0, 10.0).unwrap();
    c.duration = 0.05;
    let sim = simulate(&c).unwrap();
    assert!(sim.status.is_ok());
    let [l1, l2] = sim.trajectory.in_plane.as_ref().unwrap();
    for i in 0..l1.len() {
        assert!((l1[i] - 2.0).abs() < 1e-12 && (l2[i] - 1.0).abs() < 1e-12);
        assert!((sim.trajectory.lambda[i] - 0.5).abs() < 1e-12);
    }
    // The x dead load is the uniaxial-plane-strain nominal stress: for Ogden,
    // s₁ = Σ μ (λ₁^α − λ₃^α)/λ₁ with λ₃ = 1/2.
    let s: f64 = [(3.0e4, 5.3), (-1.5e4, -3.8)]
        .iter()
        .map(|(mu, a): &(f64, f64)| mu * (2f64.powf(*a) - 0.5f64.powf(*a)) / 2.0)
        .sum();
    assert!((sim.dead_load_pa - s).abs() < 1e-9 * s.abs());
}

#[test]
fn unsupported_combinations_are_refused() {
    let mut c = Case::paper_baseline();
    c.prestretch_y = Some(1.2);
    c.damping_ratio = 0.05;
    let e = c.validate().unwrap_err().to_string();
    assert!(e.contains("damping_ratio"), "{e}");
    c.damping_ratio = 0.0;
    c.prestretch_y = Some(0.5);
    let e = c.validate().unwrap_err().to_string();
    assert!(e.contains("prestretch_y"), "{e}");
    // Equal stretches are the equi-biaxial model.
    c.prestretch_y = Some(c.prestretch);
    assert!(c.biaxial_y().is_none());
}
