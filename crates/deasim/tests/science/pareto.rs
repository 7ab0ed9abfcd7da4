//! NSGA-II (`deasim::design::pareto`) against problems with known Pareto fronts, and its
//! building blocks against hand-computed values.
//!
//! Oracles:
//! - ZDT1 and ZDT2 (Zitzler, Deb & Thiele 2000), 30 variables on [0, 1]:
//!   f₁ = x₁, g = 1 + 9/(n − 1)·Σᵢ₌₂ⁿ xᵢ, f₂ = g·(1 − √(f₁/g)) (ZDT1) or
//!   g·(1 − (f₁/g)²) (ZDT2). The fronts (g = 1) are f₂ = 1 − √f₁ and 1 − f₁²; their
//!   hypervolumes w.r.t. the reference (1, 1) are ∫₀¹ √f₁ df₁ = 2/3 and
//!   ∫₀¹ f₁² df₁ = 1/3.
//! - min (x, y) on [0, 1]² subject to x + y ≥ 1: the front is the segment
//!   x + y = 1.
//!
//! Every run is seeded; the bit-identity tests compare `f64::to_bits`.

// The platform's functions are this test's independent reference.
#![allow(clippy::disallowed_methods)]

use approx::assert_relative_eq;
use deasim::design::pareto::{
    constrained_dominates, crowding_distance, hypervolume, hypervolume_2d, non_dominated_sort,
    Evaluation, Nsga2, Settings, Variable,
};

/// ZDT1 (`square = false`) or ZDT2 (`square = true`).
fn zdt(x: &[f64], square: bool) -> Evaluation {
    let f1 = x[0];
    let g = 1.0 + 9.0 * x[1..].iter().sum::<f64>() / (x.len() - 1) as f64;
    let r = f1 / g;
    let f2 = g * (1.0 - if square { r * r } else { r.sqrt() });
    Evaluation::feasible(vec![f1, f2])
}

fn zdt_settings(seed: u64) -> Settings {
    let vars = (0..30)
        .map(|i| Variable::linear(&format!("x{}", i + 1), 0.0, 1.0))
        .collect();
    let mut s = Settings::new(vars, 2);
    s.population = 100;
    s.generations = 250;
    s.seed = seed;
    s
}

/// Hypervolume w.r.t. (1, 1) of the feasible first front of the population.
fn population_hv(nsga: &Nsga2) -> f64 {
    let pts: Vec<[f64; 2]> = nsga
        .population()
        .iter()
        .filter(|i| i.rank == 0 && i.evaluation.is_feasible())
        .map(|i| [i.evaluation.objectives[0], i.evaluation.objectives[1]])
        .collect();
    hypervolume_2d(&pts, [1.0, 1.0])
}

/// Hypervolume w.r.t. (1, 1) of the archive.
fn archive_hv(nsga: &Nsga2) -> f64 {
    let pts: Vec<[f64; 2]> = nsga
        .front()
        .iter()
        .map(|d| [d.evaluation.objectives[0], d.evaluation.objectives[1]])
        .collect();
    hypervolume_2d(&pts, [1.0, 1.0])
}

/// Runs ZDT to the end; returns the first generation (1-based count of generations
/// told) at which the population's and the archive's hypervolume came within 1 % of
/// `truth`, and the final engine.
fn run_zdt(square: bool, truth: f64, seed: u64) -> (Option<usize>, Option<usize>, Nsga2) {
    let mut nsga = Nsga2::new(zdt_settings(seed)).unwrap();
    let (mut pop_at, mut arch_at) = (None, None);
    while !nsga.finished() {
        let evals = nsga.ask().iter().map(|x| zdt(x, square)).collect();
        nsga.tell(evals).unwrap();
        let g = nsga.generation();
        if pop_at.is_none() && population_hv(&nsga) >= 0.99 * truth {
            pop_at = Some(g);
        }
        if arch_at.is_none() && archive_hv(&nsga) >= 0.99 * truth {
            arch_at = Some(g);
        }
    }
    (pop_at, arch_at, nsga)
}

/// The hypervolume w.r.t. (1, 1) of `n` points on the true front f₂ = φ(f₁), evenly
/// spaced in f₁ on [0, 1]: what a population of `n` can reach, short of the true
/// value by about Δ/2·(φ(0) − φ(1)) = 1/(2(n − 1)) (the staircase's triangles), i.e.
/// 0.75 % of ZDT1's and 1.5 % of ZDT2's for n = 100.
fn even_front_hv(n: usize, square: bool) -> f64 {
    let pts: Vec<[f64; 2]> = (0..n)
        .map(|i| {
            let f1 = i as f64 / (n - 1) as f64;
            [f1, 1.0 - if square { f1 * f1 } else { f1.sqrt() }]
        })
        .collect();
    hypervolume_2d(&pts, [1.0, 1.0])
}

fn check_zdt(square: bool, truth: f64, name: &str) {
    let (pop_at, arch_at, nsga) = run_zdt(square, truth, 1);
    let (hp, ha) = (population_hv(&nsga), archive_hv(&nsga));
    let even = even_front_hv(100, square);
    eprintln!(
        "{name}: true HV {truth:.6}; after {} generations archive HV {ha:.6} ({:+.3} %, within 1 % from generation {arch_at:?}), \
         population HV {hp:.6} ({:+.3} %; {:+.3} % of 100 evenly spaced front points' {even:.6}, within 1 % of the true value from generation {pop_at:?})",
        nsga.generation(),
        100.0 * (ha / truth - 1.0),
        100.0 * (hp / truth - 1.0),
        100.0 * (hp / even - 1.0),
    );
    assert!(hp <= truth && ha <= truth, "above the true front");
    assert!(
        ha >= 0.99 * truth,
        "{name}: archive HV {ha} < 99 % of {truth}"
    );
    assert!(arch_at.is_some_and(|g| g <= 250));
    assert!(
        hp >= 0.99 * even,
        "{name}: population HV {hp} < 99 % of {even}"
    );
    // Every archived design is near the true front: g close to 1.
    for d in nsga.front() {
        let g = 1.0 + 9.0 * d.x[1..].iter().sum::<f64>() / 29.0;
        assert!(g < 1.05, "{name}: archived design off the front, g = {g}");
    }
}

#[test]
fn zdt1_reaches_99_percent_of_the_true_hypervolume() {
    check_zdt(false, 2.0 / 3.0, "ZDT1");
}

#[test]
fn zdt2_reaches_99_percent_of_the_true_hypervolume() {
    check_zdt(true, 1.0 / 3.0, "ZDT2");
}

/// The generation at which the archive comes within 1 % of the true hypervolume,
/// over seeds 1–10 (a measurement, not a check: `cargo test --release -p deasim --test science pareto::
/// -- --ignored --nocapture`).
#[test]
#[ignore]
fn zdt_generations_to_one_percent_over_seeds() {
    for (square, truth, name) in [(false, 2.0 / 3.0, "ZDT1"), (true, 1.0 / 3.0, "ZDT2")] {
        let at: Vec<Option<usize>> = (1..=10)
            .map(|seed| run_zdt(square, truth, seed).1)
            .collect();
        eprintln!("{name}: archive within 1 % at generations {at:?}");
    }
}

/// min (x, y) subject to g = 1 − x − y ≤ 0.
fn on_segment(x: &[f64]) -> Evaluation {
    Evaluation::from_constraints(vec![x[0], x[1]], &[1.0 - x[0] - x[1]])
}

#[test]
fn a_constrained_front_lies_on_the_constraint() {
    let vars = vec![
        Variable::linear("x", 0.0, 1.0),
        Variable::linear("y", 0.0, 1.0),
    ];
    let mut s = Settings::new(vars, 2);
    s.population = 40;
    s.generations = 400;
    s.seed = 3;
    let mut nsga = Nsga2::new(s).unwrap();
    while !nsga.finished() {
        let evals = nsga.ask().iter().map(|x| on_segment(x)).collect();
        nsga.tell(evals).unwrap();
    }
    assert!(nsga.population().iter().all(|i| i.evaluation.is_feasible()));
    let front = nsga.front();
    assert!(front.len() >= 40, "{} designs", front.len());
    let worst = |s: &mut dyn Iterator<Item = f64>| s.fold(0.0, f64::max);
    let archive_off = worst(&mut front.iter().map(|d| d.x[0] + d.x[1] - 1.0));
    let population_off = worst(&mut nsga.population().iter().map(|i| i.x[0] + i.x[1] - 1.0));
    let median = {
        let mut v: Vec<f64> = front.iter().map(|d| d.x[0] + d.x[1] - 1.0).collect();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    eprintln!("constrained: {} archived, x + y − 1 at most {archive_off:e} (median {median:e}); population at most {population_off:e}", front.len());
    // The segment's hypervolume w.r.t. (1, 1) is the triangle above it, 1/2.
    let pts: Vec<[f64; 2]> = front.iter().map(|d| [d.x[0], d.x[1]]).collect();
    let hv = hypervolume_2d(&pts, [1.0, 1.0]);
    assert!(hv > 0.99 * 0.5 && hv <= 0.5, "HV {hv}");
    // SBX and polynomial mutation act along the variables' axes, the segment runs
    // at 45° to them: the designs close in on it slowly (measured: x + y − 1 at most
    // 1.2e-2, median 1.7e-3 after 400 generations of 40).
    assert!(median < 3e-3, "median x + y − 1 = {median}");
    for d in front {
        let s = d.x[0] + d.x[1];
        assert!((1.0..1.0 + 2e-2).contains(&s), "x + y = {s}");
    }
    // Spread along the segment, not bunched: both ends are reached.
    let lo = front.iter().map(|d| d.x[0]).fold(f64::INFINITY, f64::min);
    let hi = front
        .iter()
        .map(|d| d.x[0])
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(lo < 0.02 && hi > 0.98, "x from {lo} to {hi}");
    // The final population's first front lies on it too.
    for i in nsga.population().iter().filter(|i| i.rank == 0) {
        assert!(i.x[0] + i.x[1] < 1.0 + 3e-2, "{:?}", i.x);
    }
}

/// Deb's CONSTR (Deb 2001, §14.1): min (x₁, (1 + x₂)/x₁) on [0.1, 1] × [0, 5]
/// subject to x₂ + 9x₁ ≥ 6 and −x₂ + 9x₁ ≥ 1. Its front: f₂ = 7/f₁ − 9 for
/// f₁ ∈ [7/18, 2/3] (on the first constraint, x₂ = 6 − 9x₁) and f₂ = 1/f₁ for
/// f₁ ∈ [2/3, 1] (x₂ = 0).
fn constr(x: &[f64]) -> Evaluation {
    Evaluation::from_constraints(
        vec![x[0], (1.0 + x[1]) / x[0]],
        &[6.0 - (x[1] + 9.0 * x[0]), 1.0 - (9.0 * x[0] - x[1])],
    )
}

/// CONSTR's true front f₂ = φ(f₁).
fn constr_front(f1: f64) -> f64 {
    if f1 < 2.0 / 3.0 {
        7.0 / f1 - 9.0
    } else {
        1.0 / f1
    }
}

#[test]
fn deb_constr_ends_on_its_analytic_front() {
    let vars = vec![
        Variable::linear("x1", 0.1, 1.0),
        Variable::linear("x2", 0.0, 5.0),
    ];
    let mut s = Settings::new(vars, 2);
    s.population = 100;
    s.generations = 100;
    s.seed = 4;
    let mut nsga = Nsga2::new(s).unwrap();
    while !nsga.finished() {
        let evals = nsga.ask().iter().map(|x| constr(x)).collect();
        nsga.tell(evals).unwrap();
    }
    // HV w.r.t. (1, 9) = ∫ (9 − φ) df₁ over [7/18, 1]
    //                  = 18·(2/3 − 7/18) − 7 ln(12/7) + 9/3 − ln(3/2).
    let truth = 8.0 - 7.0 * (12.0f64 / 7.0).ln() - 1.5f64.ln();
    let pts: Vec<[f64; 2]> = nsga
        .front()
        .iter()
        .map(|d| [d.evaluation.objectives[0], d.evaluation.objectives[1]])
        .collect();
    let hv = hypervolume_2d(&pts, [1.0, 9.0]);
    let worst = pts
        .iter()
        .map(|p| p[1] / constr_front(p[0]) - 1.0)
        .fold(0.0, f64::max);
    // In the designs: on the front either x₂ = 6 − 9x₁ (the first constraint
    // active) or x₂ = 0, so min(x₂ + 9x₁ − 6, x₂) is 0 there.
    let mut slack: Vec<f64> = nsga
        .front()
        .iter()
        .map(|d| (d.x[1] + 9.0 * d.x[0] - 6.0).min(d.x[1]))
        .collect();
    slack.sort_by(f64::total_cmp);
    let (median_slack, worst_slack) = (slack[slack.len() / 2], slack[slack.len() - 1]);
    eprintln!(
        "CONSTR: {} archived, HV {hv:.6} vs {truth:.6} ({:+.3} %), f₂ at most {:.3} % above the front, \
         slack min(x₂ + 9x₁ − 6, x₂) median {median_slack:e}, at most {worst_slack:e}",
        pts.len(),
        100.0 * (hv / truth - 1.0),
        100.0 * worst
    );
    assert!(hv <= truth && hv > 0.99 * truth, "HV {hv} vs {truth}");
    for p in &pts {
        assert!(
            p[1] >= constr_front(p[0]) * (1.0 - 1e-12),
            "below the front: {p:?}"
        );
    }
    // Measured with seed 4: median slack 9e-7; the worst points (f₂ 6 % above the
    // front, slack 0.09) sit at the steep end f₁ → 7/18, where nothing feasible
    // lies further left to dominate them.
    assert!(median_slack < 1e-4, "median slack {median_slack}");
    assert!(worst < 0.1, "f₂ {worst} above the front");
}

#[test]
fn failed_evaluations_never_enter_the_front() {
    // A 2-variable ZDT1 that fails (both kinds of failure) where x₁ < 0.3.
    let vars = vec![
        Variable::linear("a", 0.0, 1.0),
        Variable::linear("b", 0.0, 1.0),
    ];
    let mut s = Settings::new(vars, 2);
    s.population = 20;
    s.generations = 40;
    s.seed = 5;
    let mut nsga = Nsga2::new(s).unwrap();
    let mut failures = 0;
    while !nsga.finished() {
        let evals = nsga
            .ask()
            .iter()
            .map(|x| {
                if x[0] < 0.15 {
                    failures += 1;
                    Evaluation::failed(2)
                } else if x[0] < 0.3 {
                    failures += 1;
                    // A NaN objective with a zero violation is a failure too.
                    Evaluation::feasible(vec![f64::NAN, 0.0])
                } else {
                    zdt(x, false)
                }
            })
            .collect();
        nsga.tell(evals).unwrap();
    }
    assert!(failures > 0);
    assert!(!nsga.front().is_empty());
    for d in nsga.front() {
        assert!(d.x[0] >= 0.3, "{:?}", d.x);
        assert!(d.evaluation.objectives.iter().all(|f| f.is_finite()));
    }
    // Failed designs rank behind every evaluated one.
    let ranked_failed = nsga
        .population()
        .iter()
        .filter(|i| i.evaluation.is_failed())
        .map(|i| i.rank)
        .min();
    let ranked_good = nsga
        .population()
        .iter()
        .filter(|i| !i.evaluation.is_failed())
        .map(|i| i.rank)
        .max();
    if let (Some(f), Some(g)) = (ranked_failed, ranked_good) {
        assert!(f > g);
    }
}

/// The designs asked in every generation of a ZDT1 run, as bits.
fn asked_bits(seed: u64, generations: usize) -> Vec<Vec<Vec<u64>>> {
    let mut s = zdt_settings(seed);
    s.generations = generations;
    let mut nsga = Nsga2::new(s).unwrap();
    let mut out = Vec::new();
    while !nsga.finished() {
        let designs = nsga.ask();
        out.push(bits(&designs));
        let evals = designs.iter().map(|x| zdt(x, false)).collect();
        nsga.tell(evals).unwrap();
    }
    out
}

fn bits(designs: &[Vec<f64>]) -> Vec<Vec<u64>> {
    designs
        .iter()
        .map(|d| d.iter().map(|x| x.to_bits()).collect())
        .collect()
}

#[test]
fn the_same_seed_gives_the_same_bits_and_another_seed_other_designs() {
    let a = asked_bits(11, 20);
    let b = asked_bits(11, 20);
    assert_eq!(a, b);
    let c = asked_bits(12, 20);
    assert_ne!(a[0], c[0]);
    assert_ne!(a[19], c[19]);
}

#[test]
fn a_run_rebuilt_from_its_journal_asks_the_same_bits() {
    // A mixed problem: a log-scale, a levels and a linear variable, one constraint,
    // and some failed evaluations, so that every code path is replayed.
    let vars = vec![
        Variable::log("thickness", 1e-5, 1e-3),
        Variable::levels("material", 3),
        Variable::linear("prestretch", 1.0, 4.0),
    ];
    let mut s = Settings::new(vars, 2);
    s.population = 24;
    s.generations = 15;
    s.seed = 2026;
    let evaluate = |x: &[f64]| {
        let t = x[0].log10() + 4.0; // −1 … 1
        let m = x[1];
        let p = x[2];
        if (p - 2.5).abs() < 0.05 {
            return Evaluation::failed(2);
        }
        Evaluation::from_constraints(
            vec![t * t + m, (t - 1.0).powi(2) + (p - 2.0).powi(2) - 0.1 * m],
            &[p - 3.5],
        )
    };
    // Run A straight through, recording what was asked and told (the journal).
    let mut a = Nsga2::new(s.clone()).unwrap();
    let mut asked = Vec::new();
    let mut journal: Vec<Vec<Evaluation>> = Vec::new();
    while !a.finished() {
        let designs = a.ask();
        asked.push(bits(&designs));
        // Evaluated "in parallel": computed in reverse order, told in design order.
        let mut evals: Vec<(usize, Evaluation)> = designs
            .iter()
            .enumerate()
            .rev()
            .map(|(i, x)| (i, evaluate(x)))
            .collect();
        evals.sort_by_key(|(i, _)| *i);
        let evals: Vec<Evaluation> = evals.into_iter().map(|(_, e)| e).collect();
        journal.push(evals.clone());
        a.tell(evals).unwrap();
    }
    // Run B: for each g, a fresh engine re-told generations 0 … g − 1 from the
    // journal (without asking) asks generation g with the same bits.
    for g in 0..s.generations {
        let mut b = Nsga2::new(s.clone()).unwrap();
        for evals in &journal[..g] {
            b.tell(evals.clone()).unwrap();
        }
        assert_eq!(b.generation(), g);
        assert_eq!(bits(&b.ask()), asked[g], "generation {g}");
    }
    // And the rebuilt end state is the same.
    let mut b = Nsga2::new(s.clone()).unwrap();
    for evals in &journal {
        b.tell(evals.clone()).unwrap();
    }
    assert_eq!(b.front(), a.front());
    assert_eq!(b.population(), a.population());
    // The discrete and log variables stayed in their domains.
    for d in a.population() {
        for (x, v) in d.x.iter().zip(&s.variables) {
            assert!(v.contains(*x), "{} = {x}", v.name);
        }
    }
}

#[test]
fn hypervolume_2d_of_hand_computed_points() {
    // Strips in ascending f₁: 0.8·0.4 + 0.5·0.3 + 0.2·0.2 = 0.51; a dominated
    // point, one outside the box, a duplicate and a NaN add nothing.
    let pts = [[0.2, 0.6], [0.5, 0.3], [0.8, 0.1]];
    assert_relative_eq!(hypervolume_2d(&pts, [1.0, 1.0]), 0.51, max_relative = 1e-14);
    let noisy = [
        [0.8, 0.1],
        [0.6, 0.6],
        [1.2, 0.0],
        [0.2, 0.6],
        [f64::NAN, 0.0],
        [0.5, 0.3],
        [0.5, 0.3],
    ];
    assert_relative_eq!(
        hypervolume_2d(&noisy, [1.0, 1.0]),
        0.51,
        max_relative = 1e-14
    );
    assert_eq!(hypervolume_2d(&[], [1.0, 1.0]), 0.0);
    // Another reference: 1.3·0.9 + 1.0·0.3 + 0.7·0.2 = 1.61.
    assert_relative_eq!(hypervolume_2d(&pts, [1.5, 1.5]), 1.61, max_relative = 1e-14);
}

#[test]
fn hypervolume_3d_by_slicing_of_two_overlapping_boxes() {
    // [0.5,1]×[0,1]×[0,1] (0.5) ∪ [0,1]×[0.5,1]×[0.5,1] (0.25), overlap 0.125.
    let pts = vec![vec![0.5, 0.0, 0.0], vec![0.0, 0.5, 0.5]];
    assert_relative_eq!(
        hypervolume(&pts, &[1.0, 1.0, 1.0]).unwrap(),
        0.625,
        max_relative = 1e-14
    );
    assert!(hypervolume(&[vec![0.0, 0.0]], &[1.0, 1.0, 1.0]).is_err());
    assert!(hypervolume(&pts, &[1.0, f64::INFINITY, 1.0]).is_err());
}

fn ev(f: [f64; 2], violation: f64) -> Evaluation {
    Evaluation {
        objectives: f.to_vec(),
        violation,
    }
}

#[test]
fn non_dominated_sort_of_a_hand_made_set() {
    let set = vec![
        ev([1.0, 5.0], 0.0),      // 0: F1
        ev([2.0, 3.0], 0.0),      // 1: F1
        ev([4.0, 1.0], 0.0),      // 2: F1
        ev([3.0, 4.0], 0.0),      // 3: dominated by 1
        ev([5.0, 5.0], 0.0),      // 4: dominated by 3
        ev([0.0, 0.0], 0.5),      // 5: infeasible, behind every feasible design
        Evaluation::failed(2),    // 6: failed, behind every finite violation
        ev([1.0, 1.0], 0.5),      // 7: same violation as 5: same front
        ev([9.0, 9.0], 0.2),      // 8: a smaller violation beats 5 and 7
        ev([f64::NAN, 0.0], 0.0), // 9: a NaN objective is a failure too
    ];
    let fronts = non_dominated_sort(&set);
    assert_eq!(
        fronts,
        vec![
            vec![0, 1, 2],
            vec![3],
            vec![4],
            vec![8],
            vec![5, 7],
            vec![6, 9]
        ]
    );
    assert!(constrained_dominates(&set[4], &set[5]));
    assert!(!constrained_dominates(&set[5], &set[7]));
    assert!(!constrained_dominates(&set[6], &set[9]));
    assert!(!constrained_dominates(&set[0], &set[0]));
}

#[test]
fn crowding_distance_is_infinite_at_the_boundary() {
    let set = vec![
        ev([0.0, 4.0], 0.0),
        ev([1.0, 2.0], 0.0),
        ev([2.0, 1.0], 0.0),
        ev([4.0, 0.0], 0.0),
    ];
    let d = crowding_distance(&set, &[0, 1, 2, 3]);
    assert_eq!(d[0], f64::INFINITY);
    assert_eq!(d[3], f64::INFINITY);
    // f₁: (2 − 0)/4 and (4 − 1)/4; f₂: (4 − 1)/4 and (2 − 0)/4.
    assert_relative_eq!(d[1], 1.25, max_relative = 1e-15);
    assert_relative_eq!(d[2], 1.25, max_relative = 1e-15);
    // Order of the front does not matter; two members are both boundaries.
    let d = crowding_distance(&set, &[2, 0, 3, 1]);
    assert_eq!(d[1], f64::INFINITY);
    assert_relative_eq!(d[0], 1.25, max_relative = 1e-15);
    assert_eq!(crowding_distance(&set, &[1, 2]), vec![f64::INFINITY; 2]);
}

#[test]
fn settings_and_tell_errors_say_what_to_change() {
    let vars = || vec![Variable::linear("x", 0.0, 1.0)];
    let mut s = Settings::new(vars(), 1);
    s.population = 5;
    let e = Nsga2::new(s).unwrap_err().to_string();
    assert!(e.contains("population") && e.contains("even"), "{e}");
    let e = Nsga2::new(Settings::new(vec![Variable::log("t", 0.0, 1.0)], 1))
        .unwrap_err()
        .to_string();
    assert!(e.contains("'t'") && e.contains("log"), "{e}");
    let e = Nsga2::new(Settings::new(vec![Variable::linear("t", 1.0, 1.0)], 1))
        .unwrap_err()
        .to_string();
    assert!(e.contains("max"), "{e}");
    let e = Nsga2::new(Settings::new(
        vec![Variable::linear("t", 0.0, 1.0), Variable::levels("t", 2)],
        1,
    ))
    .unwrap_err()
    .to_string();
    assert!(e.contains("twice"), "{e}");

    let mut s = Settings::new(vars(), 1);
    s.population = 4;
    s.generations = 1;
    let mut nsga = Nsga2::new(s).unwrap();
    let e = nsga
        .tell(vec![Evaluation::feasible(vec![0.0]); 3])
        .unwrap_err()
        .to_string();
    assert!(e.contains("must be 4"), "{e}");
    let e = nsga
        .tell(vec![Evaluation::feasible(vec![0.0, 1.0]); 4])
        .unwrap_err()
        .to_string();
    assert!(e.contains("objectives") && e.contains("1 values"), "{e}");
    assert_eq!(nsga.generation(), 0);
    nsga.tell(vec![Evaluation::feasible(vec![0.0]); 4]).unwrap();
    assert!(nsga.finished());
    assert!(nsga.ask().is_empty());
    let e = nsga
        .tell(vec![Evaluation::feasible(vec![0.0]); 4])
        .unwrap_err()
        .to_string();
    assert!(e.contains("finished"), "{e}");
}
