//! Failure is an outcome, not a crash: every run ends `ok` with finite indicators or
//! with a typed status, at a known time, with the outputs up to there.

use deasim::numerics::solver::{FailureKind, Method, SolverSettings};
use deasim::physics::drive::{Drive, Waveform};
use deasim::physics::material::{ConstitutiveLaw, Material, Ogden};
use deasim::physics::model::{Geometry, Preload};
use deasim::run::case::Case;
use deasim::run::simulate::{simulate, RunStatus};
use proptest::prelude::*;

fn soft_film() -> Material {
    // One Ogden term with α = 2 (neo-Hookean): no strain stiffening, so a high field
    // pulls the film through zero thickness.
    let law = ConstitutiveLaw::Ogden(Ogden::new(&[2.0e4], &[2.0]).unwrap());
    Material::new("soft", 1000.0, 4.7, 8.85e-12, law).unwrap()
}

#[test]
fn pull_in_collapse_is_reported_by_every_solver() {
    for method in Method::ALL {
        let mut c = Case::paper_baseline();
        c.material = soft_film();
        c.prestretch = 1.0;
        c.drive = Drive::new(Waveform::Dc, 3e4, 1.0).unwrap();
        c.duration = 0.2;
        c.solver = SolverSettings {
            method,
            ..SolverSettings::default()
        };
        let sim = simulate(&c).unwrap();
        let RunStatus::Failed {
            kind, time, lambda, ..
        } = sim.status
        else {
            panic!("{method}: no collapse")
        };
        assert_eq!(kind, FailureKind::Collapsed, "{method}");
        assert!(time > 0.0 && time < 0.2, "{method}: {time}");
        assert!(lambda > 0.0 && lambda < 0.2, "{method}: last λ {lambda}");
        let last = *sim.trajectory.time.last().unwrap();
        assert!(last <= time + 1e-12, "{method}: outputs after the failure");
        assert!(sim
            .trajectory
            .lambda
            .iter()
            .all(|l| *l > 0.0 && l.is_finite()));
        assert_eq!(sim.status.name(), "collapsed");
        assert!(sim.exceeds_critical_voltage);
        assert!(sim
            .status_detail(3e4)
            .unwrap()
            .contains("electromechanical instability"));
        assert!(sim.status.describe().unwrap().contains("collapsed"));
    }
}

#[test]
fn the_three_solvers_agree_on_when_the_film_collapses() {
    let times: Vec<f64> = Method::ALL
        .iter()
        .map(|&method| {
            let mut c = Case::paper_baseline();
            c.material = soft_film();
            c.prestretch = 1.0;
            c.drive = Drive::new(Waveform::Dc, 3e4, 1.0).unwrap();
            c.duration = 0.2;
            c.output_step = 1e-5;
            c.solver = SolverSettings {
                method,
                dt: 1e-6,
                ..SolverSettings::default()
            };
            match simulate(&c).unwrap().status {
                RunStatus::Failed { time, .. } => time,
                RunStatus::Ok => panic!("{method}"),
            }
        })
        .collect();
    for t in &times {
        assert!((t - times[2]).abs() < 1e-4, "{times:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 32,
        // Seeded: the same inputs on every run and machine (CONTRIBUTING.md).
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x00de_a520),
        ..ProptestConfig::default()
    })]

    #[test]
    fn every_run_ends_ok_and_finite_or_with_a_status(
        material in 0usize..4,
        prestretch in 1.0f64..3.0,
        length_mm in 2.0f64..80.0,
        thickness_mm in 0.05f64..3.0,
        kv in -40.0f64..40.0,
        freq in 0.5f64..200.0,
        waveform in 0usize..5,
        released in any::<bool>(),
    ) {
        let mut c = Case::paper_baseline();
        c.material = if material == 3 { soft_film() } else { Material::presets()[material].clone() };
        c.prestretch = prestretch;
        c.geometry = Geometry::new(length_mm * 1e-3, thickness_mm * 1e-3).unwrap();
        c.drive = Drive::new(Waveform::ALL[waveform], kv * 1e3, freq).unwrap();
        c.preload = if released { Preload::Released } else { Preload::DeadLoad };
        c.duration = 0.02;
        c.output_step = 1e-5;
        c.solver.max_steps = 2_000_000;
        let sim = simulate(&c).unwrap();
        let tr = &sim.trajectory;
        prop_assert!(tr.lambda.iter().chain(&tr.dlambda_dt).all(|x| x.is_finite()));
        prop_assert!(tr.lambda.iter().all(|l| *l > 0.0));
        match sim.status {
            RunStatus::Ok => {
                prop_assert_eq!(tr.time.len(), 2001);
                let ind = sim.indicators.unwrap();
                prop_assert!(ind.steady_amplitude.is_finite() && ind.steady_amplitude >= 0.0);
                prop_assert!(ind.lambda_max.is_finite() && ind.lambda_min.is_finite());
                prop_assert!(ind.lambda_min <= ind.lambda_max);
                // λ ≤ 0 is a collapsed film, never an `ok` result.
                prop_assert!(ind.lambda_min > 0.0, "λmin = {}", ind.lambda_min);
                prop_assert!(ind.overshoot_percent.is_none_or(f64::is_finite));
                prop_assert!(ind.settling_time.is_none_or(f64::is_finite));
            }
            RunStatus::Failed { time, .. } => {
                // A run that stopped early reports no indicators or dominant frequency.
                prop_assert!(sim.indicators.is_none() && sim.dominant.is_none());
                prop_assert!(time.is_finite() && (0.0..=c.duration).contains(&time));
                prop_assert!(tr.time.last().is_none_or(|&t| t <= time + 1e-12));
            }
        }
    }
}
