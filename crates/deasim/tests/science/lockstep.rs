//! Runs in lockstep on one thread (`solve_marked_pair`, `simulate_pair`, and the
//! study engine's DOP853 lanes, `simulate_each`, with the DPRKN12 cases between them)
//! give bit for bit what each run gives alone: the
//! interleaving may only change when results arrive, never what they are.

use deasim::numerics::solver::test_systems::SquareForced;
use deasim::numerics::solver::{
    solve_marked, solve_marked_pair, Method, OutputGrid, SolverSettings,
};
use deasim::physics::material::{ConstitutiveLaw, Material, Ogden};
use deasim::run::case::Case;
use deasim::run::case::{CaseBuilder, RawValue};
use deasim::run::simulate::{simulate, simulate_pair};

fn case(pairs: &[(&str, &str)]) -> Case {
    let mut b = CaseBuilder::new();
    for (k, v) in pairs {
        b.set(k, &RawValue::Text(v.to_string()), None).unwrap();
    }
    b.build().unwrap()
}

/// Everything a simulation reports, compared exactly (f64 bits through `==` on the
/// whole structure; NaN never appears in a completed run's outputs).
fn assert_same(a: &deasim::run::simulate::Simulation, b: &deasim::run::simulate::Simulation) {
    assert_eq!(a, b);
    assert_eq!(a.stats, b.stats);
}

#[test]
fn paired_solutions_are_those_of_each_run_alone() {
    let dop = SolverSettings {
        method: Method::Dop853,
        rtol: 1e-9,
        atol: 1e-11,
        ..SolverSettings::default()
    };
    // Different lengths, marks and grids; a square drive steps onto its jumps.
    let a = SquareForced {
        omega: 2.0 * std::f64::consts::PI * 3.0,
        force: 1.0,
        freq: 1.7,
    };
    let b = SquareForced {
        omega: 2.0 * std::f64::consts::PI * 11.0,
        force: -0.4,
        freq: 0.3,
    };
    let (ga, gb) = (
        OutputGrid::covering(2.0, 0.01).unwrap(),
        OutputGrid::covering(0.7, 0.003).unwrap(),
    );
    let (ma, mb) = ([0.5, 1.25, 2.0], [0.1]);
    let [pa, pb] = solve_marked_pair(
        (&a, a.initial_state(), 2.0, ga, &dop, &ma),
        (&b, b.initial_state(), 0.7, gb, &dop, &mb),
    );
    let alone_a = solve_marked(&a, a.initial_state(), 2.0, ga, &dop, &ma).unwrap();
    let alone_b = solve_marked(&b, b.initial_state(), 0.7, gb, &dop, &mb).unwrap();
    assert_eq!(pa.unwrap(), alone_a);
    assert_eq!(pb.unwrap(), alone_b);
    // Other methods and bad settings take the separate path, with its errors.
    let rk4 = SolverSettings::paper_rk4();
    let [pa, pb] = solve_marked_pair(
        (&a, a.initial_state(), 2.0, ga, &rk4, &ma),
        (&b, b.initial_state(), 0.7, gb, &dop, &mb),
    );
    assert_eq!(
        pa.unwrap(),
        solve_marked(&a, a.initial_state(), 2.0, ga, &rk4, &ma).unwrap()
    );
    assert_eq!(pb.unwrap(), alone_b);
    let bad = SolverSettings {
        rtol: f64::NAN,
        ..dop
    };
    let [pa, pb] = solve_marked_pair(
        (&a, a.initial_state(), 2.0, ga, &bad, &ma),
        (&b, b.initial_state(), 0.7, gb, &dop, &mb),
    );
    assert_eq!(
        pa.unwrap_err().to_string(),
        solve_marked(&a, a.initial_state(), 2.0, ga, &bad, &ma)
            .unwrap_err()
            .to_string()
    );
    assert_eq!(pb.unwrap(), alone_b);
}

#[test]
fn paired_simulations_are_those_of_each_case_alone() {
    let released = case(&[
        ("preload", "released"),
        ("prestretch", "2"),
        ("length", "10mm"),
        ("duration", "0.3s"),
    ]);
    let square = case(&[
        ("waveform", "square"),
        ("frequency", "7Hz"),
        ("voltage", "6kV"),
        ("duration", "0.4s"),
    ]);
    // Past pull-in: a neo-Hookean film collapses, one lane ends long before the other.
    let mut collapsing = case(&[
        ("voltage", "30kV"),
        ("waveform", "dc"),
        ("prestretch", "1"),
        ("duration", "0.2s"),
    ]);
    let law = ConstitutiveLaw::Ogden(Ogden::new(&[2.0e4], &[2.0]).unwrap());
    collapsing.material = Material::new("soft", 1000.0, 4.7, 8.85e-12, law).unwrap();
    let damped = case(&[("damping_ratio", "0.05"), ("duration", "0.2s")]);
    let rk4 = case(&[("solver", "rk4"), ("duration", "0.05s")]);
    let all = [&released, &square, &collapsing, &damped, &rk4];
    for a in all {
        for b in all {
            let [pa, pb] = simulate_pair(a, b);
            assert_same(&pa.unwrap(), &simulate(a).unwrap());
            assert_same(&pb.unwrap(), &simulate(b).unwrap());
        }
    }
    assert!(!simulate(&collapsing).unwrap().status.is_ok());
    // An invalid case keeps its own error; its partner runs as alone.
    let mut invalid = released.clone();
    invalid.output_step = -1.0;
    let [pa, pb] = simulate_pair(&invalid, &square);
    assert_eq!(
        pa.unwrap_err().to_string(),
        simulate(&invalid).unwrap_err().to_string()
    );
    assert_same(&pb.unwrap(), &simulate(&square).unwrap());
}

#[test]
fn cases_run_four_at_a_time_give_what_each_gives_alone() {
    use deasim::run::simulate::simulate_each;
    use std::sync::atomic::AtomicBool;
    use std::sync::Mutex;
    // Lanes end at different times and take the next case; other models and
    // methods, and a case that fails to start, run alone in between.
    let mut cases = Vec::new();
    for (i, p) in ["1.0", "1.2", "1.5", "2.0", "1.1"].iter().enumerate() {
        cases.push(case(&[
            ("preload", if i % 2 == 0 { "released" } else { "dead-load" }),
            ("prestretch", p),
            ("length", "20mm"),
            ("duration", if i % 3 == 0 { "0.1s" } else { "0.25s" }),
        ]));
    }
    cases.push(case(&[("solver", "rk4"), ("duration", "0.05s")]));
    cases.push(case(&[("prestretch_y", "1.3"), ("duration", "0.05s")]));
    let mut viscous = cases[1].clone();
    viscous.duration = 0.05;
    let nh = |mu: f64| deasim::physics::material::InvariantModel::NeoHookean { shear_modulus: mu };
    // A neo-Hookean film (it pulls in, where the Ogden presets stiffen).
    let neo_hookean = Material::new(
        "nh",
        1000.0,
        4.7,
        8.85e-12,
        ConstitutiveLaw::Invariant(nh(5e4)),
    )
    .unwrap();
    viscous.material = neo_hookean
        .clone()
        .with_maxwell(vec![deasim::physics::material::MaxwellBranch::new(
            nh(2e4),
            0.01,
        )
        .unwrap()])
        .unwrap();
    cases.push(viscous);
    let mut bad = cases[0].clone();
    bad.output_step = 0.0;
    cases.push(bad);
    // DPRKN12 cases (solver = auto on these undamped films), which run alone between
    // the lanes: with the regime analysis carried along and without it, a square
    // drive's breakpoints, a film that pulls in, a forced dprkn12 that is refused
    // (damping), and a forced dop853 beside them.
    for (i, p) in ["1.3", "1.6", "2.0"].iter().enumerate() {
        cases.push(case(&[
            ("prestretch", p),
            ("length", "20mm"),
            ("duration", "0.2s"),
            ("lyapunov", if i == 1 { "estimate" } else { "off" }),
        ]));
    }
    cases.push(case(&[
        ("waveform", "square"),
        ("frequency", "30Hz"),
        ("duration", "0.15s"),
    ]));
    cases.push(case(&[
        ("waveform", "square"),
        ("frequency", "30Hz"),
        ("duration", "0.15s"),
        ("lyapunov", "off"),
    ]));
    let mut pull_in = case(&[
        ("waveform", "dc"),
        ("voltage", "40kV"),
        ("duration", "0.1s"),
    ]);
    pull_in.material = neo_hookean;
    cases.push(pull_in);
    // (The builder refuses it; a case made by hand reaches the solver.)
    let mut refused = case(&[("damping_ratio", "0.05"), ("duration", "0.05s")]);
    refused.solver.method = Method::Dprkn12;
    cases.push(refused);
    cases.push(case(&[("solver", "dop853"), ("duration", "0.05s")]));
    let refs: Vec<&Case> = cases.iter().collect();
    let order: Vec<usize> = (0..cases.len()).rev().collect();
    let got: Mutex<Vec<Option<String>>> = Mutex::new(vec![None; cases.len()]);
    let never = AtomicBool::new(false);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    pool.install(|| {
        simulate_each(&refs, &order, &never, &|i, r| {
            got.lock().unwrap()[i] = Some(format!("{r:?}"));
        })
    })
    .unwrap();
    let (mut pulled_in, mut refused) = (false, false);
    for (i, c) in cases.iter().enumerate() {
        let alone = format!("{:?}", simulate(c));
        pulled_in |= alone.contains("Collapsed");
        refused |= alone.starts_with("Err") && alone.contains("dprkn12");
        assert_eq!(
            got.lock().unwrap()[i].as_deref(),
            Some(alone.as_str()),
            "case {i}"
        );
    }
    assert!(pulled_in, "a case that fails mid-run");
    assert!(refused, "a dprkn12 case that is refused");
    assert_eq!(
        cases
            .iter()
            .filter(|c| c.method() == Method::Dprkn12)
            .count(),
        13,
        "DPRKN12 cases (the refused and the invalid case among them)"
    );
    // Stopped before it starts: nothing runs.
    let stop = AtomicBool::new(true);
    let ran = Mutex::new(0);
    simulate_each(&refs, &order, &stop, &|_, _| *ran.lock().unwrap() += 1).unwrap();
    assert_eq!(*ran.lock().unwrap(), 0);
    // An order naming no case, or one case twice, is refused before any work.
    for bad in [vec![0, cases.len()], vec![1, 2, 1]] {
        let e = simulate_each(&refs, &bad, &never, &|_, _| *ran.lock().unwrap() += 1);
        assert!(e.unwrap_err().to_string().contains("order"));
    }
    assert_eq!(*ran.lock().unwrap(), 0);
}
