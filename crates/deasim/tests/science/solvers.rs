//! Every public solver method on the test systems with closed-form solutions
//! (`deasim::numerics::solver::test_systems`, shared through the `test-utils` feature).

use approx::assert_abs_diff_eq;
use deasim::numerics::solver::test_systems::{BlowUp, Falling, Harmonic, SquareForced};
use deasim::numerics::solver::{
    solve, FailureKind, Method, OutputGrid, SolverSettings, Termination,
};

fn settings(method: Method) -> SolverSettings {
    SolverSettings {
        method,
        dt: 1e-4,
        rtol: 1e-10,
        atol: 1e-12,
        ..SolverSettings::default()
    }
}

#[test]
fn smooth_and_jumping_oscillators_match_their_closed_forms() {
    let harmonic = Harmonic {
        omega: 2.0 * std::f64::consts::PI,
    };
    let square = SquareForced {
        omega: 2.0 * std::f64::consts::PI * 3.0,
        force: 1.0,
        freq: 1.7,
    };
    let grid = OutputGrid::covering(2.0, 0.01).unwrap();
    for method in Method::ALL {
        let s = settings(method);
        let sol = solve(&harmonic, harmonic.initial_state(), 2.0, grid, &s).unwrap();
        assert_eq!(sol.termination, Termination::Completed);
        for (t, y) in sol.times.iter().zip(&sol.states) {
            assert_abs_diff_eq!(y[0], harmonic.exact(*t)[0], epsilon = 1e-7);
        }
        let sol = solve(&square, square.initial_state(), 2.0, grid, &s).unwrap();
        assert_eq!(sol.termination, Termination::Completed);
        for (t, y) in sol.times.iter().zip(&sol.states) {
            assert_abs_diff_eq!(y[0], square.exact(*t)[0], epsilon = 1e-8);
        }
    }
}

#[test]
fn leaving_the_domain_is_an_outcome_near_the_exact_time() {
    let grid = OutputGrid::covering(2.0, 0.01).unwrap();
    for method in Method::ALL {
        let s = settings(method);
        let sol = solve(&Falling, Falling.initial_state(), 2.0, grid, &s).unwrap();
        let Termination::Failed(f) = sol.termination else {
            panic!("{method}: y = 1 − t crossed 0 without a failure")
        };
        assert_eq!(f.kind, FailureKind::Collapsed);
        assert!(f.time <= 1.0 && f.time > 0.99, "{method}: {}", f.time);
        assert_abs_diff_eq!(f.state[0], Falling.exact(f.time)[0], epsilon = 1e-9);
        let sol = solve(&BlowUp, BlowUp.initial_state(), 2.0, grid, &s).unwrap();
        assert!(
            matches!(sol.termination, Termination::Failed(_)),
            "{method}: y = 1/(1 − t) did not stop"
        );
        // Before the blow-up the samples follow it (a fixed step cannot stop at
        // t = 1 exactly, so only the failure, not its time, is asserted).
        for (t, y) in sol
            .times
            .iter()
            .zip(&sol.states)
            .filter(|(t, _)| **t <= 0.9)
        {
            approx::assert_relative_eq!(y[0], BlowUp.exact(*t)[0], max_relative = 1e-6);
        }
    }
}

#[test]
fn only_dprkn12_of_the_nystrom_pairs_is_a_dea_solver() {
    for name in ["dprkn6", "DPRKN8"] {
        let e = name.parse::<Method>().unwrap_err().to_string();
        assert!(e.contains("depends on λ̇") && e.contains("dprkn12"), "{e}");
    }
    assert_eq!(" DPRKN12 ".parse::<Method>().unwrap(), Method::Dprkn12);
    assert!("euler"
        .parse::<Method>()
        .unwrap_err()
        .to_string()
        .contains("rk4, dopri5, dop853, dprkn12"));
    // A general first-order system is not special: solve refuses it.
    let settings = SolverSettings {
        method: Method::Dprkn12,
        ..Default::default()
    };
    let grid = OutputGrid { step: 0.5, len: 3 };
    let e = deasim::numerics::solver::solve(
        &deasim::physics::model::DeaModel::new(
            &deasim::physics::material::Material::preset("VHB4910").unwrap(),
            deasim::physics::model::Geometry::new(0.04, 0.001).unwrap(),
            1.6,
            deasim::physics::model::Preload::DeadLoad,
            deasim::physics::drive::Drive::new(deasim::physics::drive::Waveform::Sine, 1e4, 10.0)
                .unwrap(),
        )
        .unwrap(),
        [0.39, 0.0],
        1.0,
        grid,
        &settings,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("constant-mass coordinate"), "{e}");
}
