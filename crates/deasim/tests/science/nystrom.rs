//! The Runge–Kutta–Nyström solvers (`deasim::numerics::solver::nystrom`) against independent
//! references only: closed-form solutions (the harmonic oscillator's cosine, Kepler's
//! equation for the two-body orbit) and DOP853 on the equivalent first-order system.
//! Nothing here is a number copied from the solvers' own output; the asserted
//! inequalities are the theory's (orders, tolerance proportionality) or robust margins.
//!
//! `cargo test -p deasim --test science nystrom:: -- --nocapture` prints the measured orders,
//! errors and evaluation counts.

// The platform's functions are this test's independent reference.
#![allow(clippy::disallowed_methods)]

use deasim::base::error::Error;
use deasim::numerics::solver::nystrom::{
    solve_second_order, DenseOutput, NystromMethod, NystromSettings, SecondOrderSolution,
    SecondOrderSystem,
};
use deasim::numerics::solver::{
    solve, FailureKind, Method, OdeSystem, OutputGrid, SolverSettings, Termination,
};
use std::f64::consts::PI;

// --- problems with closed-form solutions ------------------------------------------------

/// q″ = −ω²q, q(0) = 1, q′(0) = 0: q = cos ωt.
struct Oscillator {
    omega: f64,
}

impl SecondOrderSystem<1> for Oscillator {
    fn acceleration(&self, _t: f64, q: &[f64; 1]) -> [f64; 1] {
        [-self.omega * self.omega * q[0]]
    }
    fn jerk_and_snap(
        &self,
        _t: f64,
        _q: &[f64; 1],
        v: &[f64; 1],
        a: &[f64; 1],
        _mid: f64,
    ) -> Option<([f64; 1], [f64; 1])> {
        let w2 = self.omega * self.omega;
        Some(([-w2 * v[0]], [-w2 * a[0]]))
    }
}

impl Oscillator {
    fn exact(&self, t: f64) -> (f64, f64) {
        let (s, c) = (self.omega * t).sin_cos();
        (c, -self.omega * s)
    }
}

/// The two-body problem q″ = −q/|q|³ (μ = 1, semi-major axis 1, period 2π) from
/// perihelion with eccentricity e.
struct Kepler {
    e: f64,
}

impl SecondOrderSystem<2> for Kepler {
    fn acceleration(&self, _t: f64, q: &[f64; 2]) -> [f64; 2] {
        let r2 = q[0] * q[0] + q[1] * q[1];
        let r3 = r2 * r2.sqrt();
        [-q[0] / r3, -q[1] / r3]
    }
}

/// The same orbit as a first-order system y = (q, q′) for DOP853.
impl OdeSystem<4> for Kepler {
    type Piece = ();
    fn piece(&self, _t: f64) {}
    fn next_breakpoint(&self, _t: f64) -> f64 {
        f64::INFINITY
    }
    fn rhs(&self, t: f64, y: &[f64; 4], _p: ()) -> [f64; 4] {
        let a = self.acceleration(t, &[y[0], y[1]]);
        [y[2], y[3], a[0], a[1]]
    }
    fn check(&self, y: &[f64; 4]) -> Option<FailureKind> {
        (!y.iter().all(|v| v.is_finite())).then_some(FailureKind::NonFinite)
    }
}

impl Kepler {
    fn initial(&self) -> ([f64; 2], [f64; 2]) {
        let e = self.e;
        ([1.0 - e, 0.0], [0.0, ((1.0 + e) / (1.0 - e)).sqrt()])
    }

    /// Position and velocity at t from Kepler's equation M = E − e sin E (Newton).
    fn exact(&self, t: f64) -> ([f64; 2], [f64; 2]) {
        let e = self.e;
        let m = t.rem_euclid(2.0 * PI);
        let mut big_e = if e > 0.8 { PI } else { m };
        for _ in 0..50 {
            let step = (big_e - e * big_e.sin() - m) / (1.0 - e * big_e.cos());
            big_e -= step;
            if step.abs() < 1e-16 {
                break;
            }
        }
        let (s, c) = big_e.sin_cos();
        let b = (1.0 - e * e).sqrt();
        let den = 1.0 - e * c;
        ([c - e, b * s], [-s / den, b * c / den])
    }

    fn energy(q: &[f64; 2], v: &[f64; 2]) -> f64 {
        0.5 * (v[0] * v[0] + v[1] * v[1]) - 1.0 / (q[0] * q[0] + q[1] * q[1]).sqrt()
    }
}

// --- helpers ------------------------------------------------------------------------------

fn grid_to(end: f64) -> OutputGrid {
    OutputGrid::covering(end, end).unwrap()
}

fn kepler_run(e: f64, end: f64, settings: &NystromSettings) -> SecondOrderSolution<2> {
    let k = Kepler { e };
    let (q0, v0) = k.initial();
    let sol = solve_second_order(&k, q0, v0, end, grid_to(end), settings).unwrap();
    assert_eq!(sol.termination, Termination::Completed);
    sol
}

/// max(|Δq|, |Δq′|) of the final state against Kepler's equation.
fn kepler_error(e: f64, sol: &SecondOrderSolution<2>) -> f64 {
    let (q, v) = Kepler { e }.exact(sol.last.time);
    let mut err: f64 = 0.0;
    for d in 0..2 {
        err = err
            .max((sol.last.position[d] - q[d]).abs())
            .max((sol.last.velocity[d] - v[d]).abs());
    }
    err
}

/// Least-squares slope of log(err) against log(h).
fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let xs: Vec<f64> = points.iter().map(|p| p.0.ln()).collect();
    let ys: Vec<f64> = points.iter().map(|p| p.1.ln()).collect();
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

fn dop853_kepler(e: f64, end: f64, rtol: f64, atol: f64) -> (f64, u64) {
    let k = Kepler { e };
    let (q0, v0) = k.initial();
    let settings = SolverSettings {
        method: Method::Dop853,
        rtol,
        atol,
        ..SolverSettings::default()
    };
    let sol = solve(
        &k,
        [q0[0], q0[1], v0[0], v0[1]],
        end,
        grid_to(end),
        &settings,
    )
    .unwrap();
    assert_eq!(sol.termination, Termination::Completed);
    let y = sol.states.last().unwrap();
    let (q, v) = k.exact(end);
    let err = (y[0] - q[0])
        .abs()
        .max((y[1] - q[1]).abs())
        .max((y[2] - v[0]).abs())
        .max((y[3] - v[1]).abs());
    (err, sol.stats.rhs_evaluations)
}

// --- observed orders, fixed steps ----------------------------------------------------------

/// Per method: step counts over ten periods of the oscillator, and the eccentricity and
/// step counts per orbit of the Kepler problem, chosen where the global error is in the
/// asymptotic range and well above roundoff (≥ 1e-12).
///
/// DPRKN6 takes e = 0.1: at e = 0.5 its leading error coefficient is small against the
/// next terms (the pair was optimised for a small principal error), and the local slope
/// is still 4.8–5.5 at 320–640 steps per orbit, where the error reaches 1e-12 and
/// roundoff takes over. At e = 0.1 it is 5.7–5.85.
fn order_runs(method: NystromMethod) -> (&'static [u32], f64, &'static [u32]) {
    match method {
        NystromMethod::Dprkn6 => (&[100, 140, 200, 280, 400], 0.1, &[80, 113, 160, 226]),
        NystromMethod::Dprkn8 => (&[100, 140, 200, 280], 0.5, &[56, 80, 113, 160, 226]),
        NystromMethod::Dprkn12 => (&[24, 28, 34, 40, 48], 0.5, &[28, 34, 40, 48, 56]),
    }
}

#[test]
fn fixed_steps_converge_at_the_methods_orders_on_the_oscillator_and_on_kepler() {
    for method in NystromMethod::ALL {
        let p = method.order() as f64;
        // The oscillator over 10 periods.
        let osc = Oscillator { omega: 1.0 };
        let end = 20.0 * PI;
        let mut pts = Vec::new();
        let (osc_steps, e, kepler_steps) = order_runs(method);
        for &n in osc_steps {
            let dt = end / n as f64;
            let s = NystromSettings::fixed(method, dt);
            let sol = solve_second_order(&osc, [1.0], [0.0], end, grid_to(end), &s).unwrap();
            assert_eq!(sol.stats.accepted_steps, n as u64);
            let (q, v) = osc.exact(end);
            let err = (sol.last.position[0] - q)
                .abs()
                .max((sol.last.velocity[0] - v).abs());
            pts.push((dt, err));
        }
        let so = slope(&pts);
        // Kepler, one orbit.
        let mut pts_k = Vec::new();
        for &n in kepler_steps {
            let dt = 2.0 * PI / n as f64;
            let sol = kepler_run(e, 2.0 * PI, &NystromSettings::fixed(method, dt));
            pts_k.push((dt, kepler_error(e, &sol)));
        }
        let sk = slope(&pts_k);
        eprintln!("{method}: observed order {so:.2} (oscillator, errors {:.1e}..{:.1e}), {sk:.2} (Kepler e = {e}, errors {:.1e}..{:.1e})",
            pts[0].1, pts.last().unwrap().1, pts_k[0].1, pts_k.last().unwrap().1);
        if method == NystromMethod::Dprkn12 {
            // f64 roundoff (~1e-15 per step) leaves a short usable range of h: ask ≥ 10.
            assert!(so >= 10.0 && sk >= 10.0, "{method}: {so} {sk}");
        } else {
            assert!((so - p).abs() <= 0.3, "{method}: oscillator order {so}");
            assert!((sk - p).abs() <= 0.3, "{method}: Kepler order {sk}");
        }
    }
}

// --- adaptive: tolerance proportionality, agreement with DOP853, energy -----------------

#[test]
fn the_adaptive_error_falls_with_the_tolerance_and_matches_kepler_and_dop853() {
    let (e, orbits) = (0.5, 50.0);
    let end = orbits * 2.0 * PI;
    let (ref_err, _) = dop853_kepler(e, end, 1e-13, 1e-15);
    eprintln!(
        "DOP853 rtol 1e-13 over {orbits} orbits: error {ref_err:.2e} against Kepler's equation"
    );
    assert!(ref_err < 1e-8, "the DOP853 reference itself: {ref_err}");
    for method in NystromMethod::ALL {
        let mut errs = Vec::new();
        for tol in [1e-6, 1e-8, 1e-10, 1e-12] {
            let sol = kepler_run(e, end, &NystromSettings::adaptive(method, tol, tol));
            let err = kepler_error(e, &sol);
            eprintln!("{method} tol {tol:.0e}: error {err:.2e}, {:?}", sol.stats);
            errs.push(err);
        }
        // Each hundredfold tighter tolerance gains at least a factor 10 (proportionality
        // would give 100; the global error of an orbit grows with its phase error).
        for w in errs.windows(2) {
            assert!(w[1] < 0.1 * w[0], "{method}: {errs:?}");
        }
        // At 1e-12 the orbit agrees with Kepler's equation as well as the DOP853 reference
        // does, within a factor 100.
        assert!(
            errs[3] < 1e-7 && errs[3] < 100.0 * ref_err.max(1e-11),
            "{method}: {errs:?}"
        );
    }
}

#[test]
fn kepler_energy_drift_over_1000_orbits_is_bounded_and_shrinks_with_the_tolerance() {
    let e = 0.5;
    let k = Kepler { e };
    let (q0, v0) = k.initial();
    let e0 = Kepler::energy(&q0, &v0);
    let end = 1000.0 * 2.0 * PI;
    let grid = OutputGrid::covering(end, 2.0 * PI).unwrap();
    for method in [NystromMethod::Dprkn8, NystromMethod::Dprkn12] {
        let mut drifts = Vec::new();
        for tol in [1e-8, 1e-11] {
            let s = NystromSettings::adaptive(method, tol, tol);
            let sol = solve_second_order(&k, q0, v0, end, grid, &s).unwrap();
            assert_eq!(sol.termination, Termination::Completed);
            let drift = sol
                .positions
                .iter()
                .zip(&sol.velocities)
                .map(|(q, v)| (Kepler::energy(q, v) - e0).abs())
                .fold(0.0, f64::max);
            eprintln!("{method} tol {tol:.0e}: largest |ΔE| over 1000 orbits {drift:.2e} ({} evaluations)", sol.stats.rhs_evaluations);
            drifts.push(drift);
        }
        // Bounded by the tolerance times the number of steps (a loose, robust bound) …
        assert!(drifts[0] < 1e-3 && drifts[1] < 1e-6, "{method}: {drifts:?}");
        // … and a thousandfold tighter tolerance drifts at least 30 times less.
        assert!(drifts[1] < drifts[0] / 30.0, "{method}: {drifts:?}");
    }
}

// --- work at equal error against DOP853 ---------------------------------------------------

/// (error, evaluations) over a sweep of tolerances.
fn sweep(run: impl Fn(f64) -> (f64, u64)) -> Vec<(f64, u64)> {
    [1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13, 1e-14]
        .iter()
        .map(|&t| run(t))
        .collect()
}

/// The fewest evaluations of a sweep point with an error ≤ `target`.
fn cost_at(points: &[(f64, u64)], target: f64) -> Option<u64> {
    points.iter().filter(|p| p.0 <= target).map(|p| p.1).min()
}

#[test]
fn dprkn12_needs_fewer_evaluations_than_dop853_at_equal_error_on_kepler() {
    let e = 0.5;
    for orbits in [100.0, 1000.0] {
        let end = orbits * 2.0 * PI;
        let dop = sweep(|tol| dop853_kepler(e, end, tol, tol));
        let mut rkn = Vec::new();
        for method in NystromMethod::ALL {
            rkn.push(sweep(|tol| {
                let sol = kepler_run(e, end, &NystromSettings::adaptive(method, tol, tol));
                (kepler_error(e, &sol), sol.stats.rhs_evaluations)
            }));
        }
        eprintln!(
            "Kepler e = {e}, {orbits} orbits, error of the final state against Kepler's equation:"
        );
        let names = std::iter::once("dop853").chain(NystromMethod::ALL.iter().map(|m| m.name()));
        for (name, pts) in names.zip(std::iter::once(&dop).chain(&rkn)) {
            let row: Vec<String> = pts
                .iter()
                .map(|(err, n)| format!("{err:.1e}/{n}"))
                .collect();
            eprintln!(
                "  {name:8} error/evaluations at rtol = atol = 1e-7..1e-14: {}",
                row.join(" ")
            );
            let costs: Vec<String> = [1e-4, 1e-5, 1e-6, 1e-8, 1e-9]
                .iter()
                .map(|&t| format!("<= {t:.0e}: {:?}", cost_at(pts, t)))
                .collect();
            eprintln!("    fewest evaluations for error {}", costs.join(", "));
        }
        // DPRKN12 reaches the best error DOP853 reaches in the sweep with fewer
        // evaluations than DOP853 spent on it.
        let best = dop.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
        let dop_cost = cost_at(&dop, best).unwrap();
        let rkn12_cost = cost_at(&rkn[2], best).expect("DPRKN12 reaches DOP853's best error");
        assert!(
            rkn12_cost < dop_cost,
            "{orbits} orbits: DPRKN12 {rkn12_cost} vs DOP853 {dop_cost} at {best:e}"
        );
    }
}

// --- dense output ----------------------------------------------------------------------------

/// Largest error on a grid of 37 points per period (none on a step end) over two
/// periods of the oscillator, with fixed steps of 2π/n.
fn dense_error(method: NystromMethod, dense: DenseOutput, n: u32) -> (f64, f64) {
    let osc = Oscillator { omega: 1.0 };
    let end = 4.0 * PI;
    let grid = OutputGrid::covering(end, 2.0 * PI / 37.0).unwrap();
    let s = NystromSettings {
        dense,
        ..NystromSettings::fixed(method, 2.0 * PI / n as f64)
    };
    let sol = solve_second_order(&osc, [1.0], [0.0], end, grid, &s).unwrap();
    let (mut eq, mut ev): (f64, f64) = (0.0, 0.0);
    for (t, (q, v)) in sol
        .times
        .iter()
        .zip(sol.positions.iter().zip(&sol.velocities))
    {
        let (qe, ve) = osc.exact(*t);
        eq = eq.max((q[0] - qe).abs());
        ev = ev.max((v[0] - ve).abs());
    }
    (eq, ev)
}

#[test]
fn dense_output_has_its_documented_order() {
    // (method, interpolant, step counts, expected order of q, of q′). DPRKN6's extension:
    // local O(h⁷)/O(h⁶) on top of the global O(h⁶); the quintic Hermite: O(h⁶)/O(h⁵)
    // dominating DPRKN8's O(h⁸); re-stepping: the method's own order; the degree-9
    // Hermite from (q … q⁗) at both ends: O(h¹⁰)/O(h⁹), below DPRKN12's O(h¹²).
    let cases: [(NystromMethod, DenseOutput, &[u32], f64, f64); 4] = [
        (
            NystromMethod::Dprkn12,
            DenseOutput::Hermite,
            &[4, 5, 6, 8],
            10.0,
            9.0,
        ),
        (
            NystromMethod::Dprkn6,
            DenseOutput::Interpolant,
            &[10, 14, 20, 28],
            6.0,
            6.0,
        ),
        (
            NystromMethod::Dprkn8,
            DenseOutput::Interpolant,
            &[10, 14, 20, 28],
            6.0,
            5.0,
        ),
        (
            NystromMethod::Dprkn8,
            DenseOutput::Restep,
            &[8, 10, 12, 14],
            8.0,
            8.0,
        ),
    ];
    for (method, dense, ns, pq, pv) in cases {
        let (mut pts_q, mut pts_v) = (Vec::new(), Vec::new());
        for &n in ns {
            let (eq, ev) = dense_error(method, dense, n);
            let h = 2.0 * PI / n as f64;
            pts_q.push((h, eq));
            pts_v.push((h, ev));
        }
        let (sq, sv) = (slope(&pts_q), slope(&pts_v));
        eprintln!("{method} {dense:?}: dense-output order {sq:.2} (q, errors {:.1e}..{:.1e}), {sv:.2} (q′)",
            pts_q[0].1, pts_q.last().unwrap().1);
        assert!(
            (sq - pq).abs() <= 0.4 && (sv - pv).abs() <= 0.4,
            "{method} {dense:?}: {sq} {sv}"
        );
    }
}

// --- bad inputs and failures ---------------------------------------------------------------

/// q″ = 1 from rest: q = t²/2, leaving the domain q ≤ 1 at t = √2.
struct Falling;

impl SecondOrderSystem<1> for Falling {
    fn acceleration(&self, _t: f64, _q: &[f64; 1]) -> [f64; 1] {
        [1.0]
    }
    fn check(&self, q: &[f64; 1]) -> Option<FailureKind> {
        (q[0] > 1.0).then_some(FailureKind::Diverged)
    }
}

/// q″ = 2q³ from q = 1, q′ = 1: q = 1/(1 − t), infinite at t = 1.
struct BlowUp;

impl SecondOrderSystem<1> for BlowUp {
    fn acceleration(&self, _t: f64, q: &[f64; 1]) -> [f64; 1] {
        [2.0 * q[0] * q[0] * q[0]]
    }
}

#[test]
fn bad_inputs_are_typed_errors() {
    let osc = Oscillator { omega: 1.0 };
    let grid = grid_to(1.0);
    let run = |s: NystromSettings, end: f64, q0: f64| {
        solve_second_order(&osc, [q0], [0.0], end, grid, &s)
    };
    let ok = NystromSettings::default();
    let out_of_range = |r: Result<SecondOrderSolution<1>, Error>, name: &str| match r {
        Err(Error::OutOfRange { name: n, .. }) => assert_eq!(n, name),
        other => panic!("expected an out-of-range {name}, got {other:?}"),
    };
    out_of_range(
        run(
            NystromSettings {
                rtol: f64::NAN,
                ..ok
            },
            1.0,
            1.0,
        ),
        "rtol",
    );
    out_of_range(run(NystromSettings { rtol: -1e-8, ..ok }, 1.0, 1.0), "rtol");
    out_of_range(run(NystromSettings { rtol: 1e-17, ..ok }, 1.0, 1.0), "rtol");
    out_of_range(run(NystromSettings { atol: -1e-8, ..ok }, 1.0, 1.0), "atol");
    out_of_range(
        run(
            NystromSettings {
                atol: f64::NAN,
                ..ok
            },
            1.0,
            1.0,
        ),
        "atol",
    );
    out_of_range(
        run(NystromSettings { max_steps: 0, ..ok }, 1.0, 1.0),
        "max_steps",
    );
    out_of_range(
        run(
            NystromSettings::fixed(NystromMethod::Dprkn8, -0.1),
            1.0,
            1.0,
        ),
        "fixed_step",
    );
    out_of_range(
        run(
            NystromSettings::fixed(NystromMethod::Dprkn8, f64::NAN),
            1.0,
            1.0,
        ),
        "fixed_step",
    );
    out_of_range(run(ok, 0.0, 1.0), "duration");
    out_of_range(run(ok, -1.0, 1.0), "duration");
    out_of_range(run(ok, f64::NAN, 1.0), "duration");
    out_of_range(run(ok, 0.5, 1.0), "output grid"); // the grid reaches t = 1 > end
    out_of_range(run(ok, 1.0, f64::NAN), "initial position");
    assert!(matches!(
        "rk4".parse::<NystromMethod>(),
        Err(Error::InvalidValue { .. })
    ));
}

#[test]
fn leaving_the_domain_or_blowing_up_ends_the_run_without_panicking() {
    let exit = 2f64.sqrt();
    for method in NystromMethod::ALL {
        // Adaptive: rejections shrink the step onto the exit time.
        let grid = OutputGrid::covering(3.0, 0.1).unwrap();
        let s = NystromSettings::adaptive(method, 1e-10, 1e-12);
        let sol = solve_second_order(&Falling, [0.0], [0.0], 3.0, grid, &s).unwrap();
        let Termination::Failed(f) = sol.termination else {
            panic!("{method}: completed")
        };
        assert_eq!(f.kind, FailureKind::Diverged, "{method}");
        assert!(
            f.time <= exit && f.time > exit - 1e-6,
            "{method}: stopped at {}",
            f.time
        );
        assert!(sol.times.last().unwrap() <= &exit);
        // Fixed steps: the step that leaves the domain ends the run.
        let s = NystromSettings::fixed(method, 0.25);
        let sol = solve_second_order(&Falling, [0.0], [0.0], 3.0, grid, &s).unwrap();
        let Termination::Failed(f) = sol.termination else {
            panic!("{method}: completed")
        };
        assert_eq!(f.kind, FailureKind::Diverged);
        assert!(f.time <= exit && f.time > exit - 0.26);
        // A solution that becomes infinite at t = 1.
        let grid = OutputGrid::covering(2.0, 0.5).unwrap();
        let s = NystromSettings::adaptive(method, 1e-8, 1e-8);
        let sol = solve_second_order(&BlowUp, [1.0], [1.0], 2.0, grid, &s).unwrap();
        let Termination::Failed(f) = sol.termination else {
            panic!("{method}: completed")
        };
        assert!(
            matches!(
                f.kind,
                FailureKind::NonFinite | FailureKind::StepUnderflow | FailureKind::TooManySteps
            ),
            "{method}: {:?}",
            f.kind
        );
        // (An adaptive step may straddle the pole at |q| ~ 1e12 before the run ends.)
        assert!((f.time - 1.0).abs() < 1e-2, "{method}: {}", f.time);
        // The step budget.
        let s = NystromSettings {
            max_steps: 3,
            ..NystromSettings::adaptive(method, 1e-12, 1e-12)
        };
        let sol = solve_second_order(
            &Kepler { e: 0.5 },
            [0.5, 0.0],
            [0.0, 3f64.sqrt()],
            100.0,
            grid_to(100.0),
            &s,
        )
        .unwrap();
        let Termination::Failed(f) = sol.termination else {
            panic!("{method}: completed")
        };
        assert_eq!(f.kind, FailureKind::TooManySteps);
        assert_eq!(sol.stats.accepted_steps + sol.stats.rejected_steps, 3);
    }
}

// --- passengers and probes ---------------------------------------------------------------

/// The Duffing oscillator q″ = −q − q³, alone (N = 1) or with a separation δ of its
/// variational equation δ″ = −(1 + 3q²)δ as a passenger (N = 2, controlled 1).
struct Duffing;

impl SecondOrderSystem<1> for Duffing {
    fn acceleration(&self, _t: f64, q: &[f64; 1]) -> [f64; 1] {
        [-q[0] - q[0] * q[0] * q[0]]
    }
}

struct DuffingWithSeparation;

impl SecondOrderSystem<2> for DuffingWithSeparation {
    const CONTROLLED: usize = 1;
    fn acceleration(&self, _t: f64, q: &[f64; 2]) -> [f64; 2] {
        [
            -q[0] - q[0] * q[0] * q[0],
            -(1.0 + 3.0 * q[0] * q[0]) * q[1],
        ]
    }
}

/// The same four equations, first order, for DOP853.
struct DuffingFirstOrder;

impl OdeSystem<4> for DuffingFirstOrder {
    type Piece = ();
    fn piece(&self, _t: f64) {}
    fn next_breakpoint(&self, _t: f64) -> f64 {
        f64::INFINITY
    }
    fn check(&self, y: &[f64; 4]) -> Option<FailureKind> {
        (!y.iter().all(|v| v.is_finite())).then_some(FailureKind::NonFinite)
    }
    fn rhs(&self, _t: f64, y: &[f64; 4], _piece: ()) -> [f64; 4] {
        [
            y[1],
            -y[0] - y[0] * y[0] * y[0],
            y[3],
            -(1.0 + 3.0 * y[0] * y[0]) * y[2],
        ]
    }
}

#[test]
fn a_passenger_rides_along_without_changing_a_step_and_probes_are_full_order() {
    use deasim::numerics::solver::nystrom::{solve_second_order_marked, solve_second_order_probed};
    let settings = NystromSettings {
        dense: DenseOutput::Restep,
        ..NystromSettings::adaptive(NystromMethod::Dprkn12, 1e-10, 1e-12)
    };
    let (end, grid) = (
        50.0,
        OutputGrid {
            step: 0.5,
            len: 101,
        },
    );
    let alone =
        solve_second_order_marked(&Duffing, [1.5], [0.0], end, grid, &settings, &[7.3]).unwrap();
    let probes = [0.0, 3.7, 12.25, 31.0, 49.999, 50.0];
    let with = solve_second_order_probed(
        &DuffingWithSeparation,
        [1.5, 1.0],
        [0.0, 0.0],
        end,
        grid,
        &settings,
        &[7.3],
        &probes,
    )
    .unwrap();
    // The same steps, the same controlled component, to the bit.
    assert_eq!(alone.stats, with.stats);
    assert_eq!(alone.turning_points, with.turning_points);
    assert_eq!(alone.marks, with.marks);
    for (a, b) in alone.positions.iter().zip(&with.positions) {
        assert_eq!(a[0], b[0]);
    }
    assert!(with.probe_evaluations > 0);
    assert_eq!(with.passenger_log2_scale, 0);
    // The probes against DOP853 on the first-order system at rtol 1e-13.
    assert_eq!(with.probes.len(), probes.len());
    let reference = SolverSettings {
        method: Method::Dop853,
        rtol: 1e-13,
        atol: 1e-15,
        ..SolverSettings::default()
    };
    for (p, &t) in with.probes.iter().zip(&probes) {
        assert_eq!(p.state.time, t);
        let y = if t == 0.0 {
            [1.5, 0.0, 1.0, 0.0]
        } else {
            let sol = solve(
                &DuffingFirstOrder,
                [1.5, 0.0, 1.0, 0.0],
                t,
                OutputGrid { step: t, len: 2 },
                &reference,
            )
            .unwrap();
            sol.states[1]
        };
        let got = [
            p.state.position[0],
            p.state.velocity[0],
            p.state.position[1],
            p.state.velocity[1],
        ];
        // The separation grows (the period depends on the amplitude): compare
        // relative to its size.
        let scale = y[2].abs().max(y[3].abs()).max(1.0);
        for j in 0..2 {
            assert!((got[j] - y[j]).abs() < 1e-8, "t = {t}: {got:?} vs {y:?}");
            assert!(
                (got[j + 2] - y[j + 2]).abs() < 1e-8 * scale,
                "t = {t}: {got:?} vs {y:?}"
            );
        }
    }
}

/// q″ = −q with a passenger p″ = k²p, p = e^(kt): past e^709 it would overflow. (A
/// passenger is only as accurate as the steps make it: k must be of the controlled
/// motion's time scale.)
struct Growing {
    k: f64,
}

impl SecondOrderSystem<2> for Growing {
    const CONTROLLED: usize = 1;
    fn acceleration(&self, _t: f64, q: &[f64; 2]) -> [f64; 2] {
        [-q[0], self.k * self.k * q[1]]
    }
}

#[test]
fn passengers_are_kept_in_range_by_exact_powers_of_two() {
    use deasim::numerics::solver::nystrom::solve_second_order_probed;
    let k = 1.0;
    let settings = NystromSettings::adaptive(NystromMethod::Dprkn12, 1e-10, 1e-12);
    let sol = solve_second_order_probed(
        &Growing { k },
        [1.0, 1.0],
        [0.0, k],
        1500.0,
        OutputGrid {
            step: 1500.0,
            len: 2,
        },
        &settings,
        &[],
        &[500.0, 1000.0, 1500.0],
    )
    .unwrap();
    assert_eq!(sol.termination, Termination::Completed);
    // ln p = kt, from the reported value and its binary exponent.
    for p in &sol.probes {
        let ln_p = p.state.position[1].ln() + f64::from(p.log2_scale) * std::f64::consts::LN_2;
        let exact = k * p.state.time;
        assert!(
            (ln_p - exact).abs() < 1e-7 * exact,
            "{p:?}: {ln_p} vs {exact}"
        );
        assert!(p.log2_scale > 0 && p.log2_scale % 400 == 0, "{p:?}");
    }
    assert_eq!(sol.passenger_log2_scale, sol.probes[2].log2_scale);
    // The controlled component is the oscillator's, unaffected.
    assert!((sol.last.position[0] - 1500f64.cos()).abs() < 1e-6);
}

// --- a tolerance below the rounding floor -----------------------------------------------

/// q″ = −ω²q + ω²Q: an oscillator about an offset Q ≫ its amplitude, its two forces
/// computed apart so that they cancel, as the elastic force and the load of a film near
/// equilibrium do; q(0) = Q + a, q′(0) = 0, q = Q + a·cos ωt. With `hint`, it reports
/// the rounding of its acceleration, ω²·ε·Q.
struct OffsetOscillator {
    omega: f64,
    offset: f64,
    hint: bool,
}

impl SecondOrderSystem<1> for OffsetOscillator {
    fn acceleration(&self, _t: f64, q: &[f64; 1]) -> [f64; 1] {
        let w2 = self.omega * self.omega;
        [-w2 * q[0] + w2 * self.offset]
    }
    fn acceleration_rounding(&self) -> f64 {
        if self.hint {
            self.omega * self.omega * f64::EPSILON * self.offset
        } else {
            0.0
        }
    }
}

#[test]
fn a_tolerance_below_the_rounding_floor_costs_no_steps_and_no_accuracy() {
    // A ring of amplitude 1e-9 at 1 kHz about Q = 1, for 1,000 periods: the velocity's
    // error estimate sits at the rounding noise of the cancelling forces (ω²·ε·Q ≈ 9e-9
    // per evaluation), so without the hint the steps shrink until h times that noise is
    // below atol and the cost goes as 1/atol. With the hint the estimate is never asked to
    // resolve its own noise: a hundred times smaller atol costs about the same, and the
    // run is as accurate as the exact solution can be told apart from rounding.
    let (omega, offset, amplitude, end) = (2.0 * PI * 1000.0, 1.0, 1e-9, 1.0);
    let run = |hint: bool, atol: f64| {
        let sys = OffsetOscillator {
            omega,
            offset,
            hint,
        };
        let settings = NystromSettings::adaptive(NystromMethod::Dprkn12, 1e-12, atol);
        let sol = solve_second_order(
            &sys,
            [offset + amplitude],
            [0.0],
            end,
            grid_to(end),
            &settings,
        )
        .unwrap();
        assert_eq!(sol.termination, Termination::Completed);
        let (s, c) = (omega * end).sin_cos();
        let last = &sol.last;
        let error = ((last.position[0] - (offset + amplitude * c)).abs())
            .max((last.velocity[0] + amplitude * omega * s).abs() / omega);
        (sol.stats.rhs_evaluations, error)
    };
    let (plain_12, plain_error_12) = run(false, 1e-12);
    let (plain_14, plain_error_14) = run(false, 1e-14);
    let (hint_12, hint_error_12) = run(true, 1e-12);
    let (hint_14, hint_error_14) = run(true, 1e-14);
    println!(
        "plain: {plain_12} evaluations at atol 1e-12 (error {plain_error_12:.1e}), {plain_14} at 1e-14 ({plain_error_14:.1e}); \
         with the rounding floor: {hint_12} ({hint_error_12:.1e}), {hint_14} ({hint_error_14:.1e})"
    );
    // Without the floor, 1/atol: a hundredfold atol costs tens of times the steps.
    assert!(plain_14 > 20 * plain_12, "{plain_14} against {plain_12}");
    // With it, no more than a fifth more, and fewer than without it at either atol.
    assert!(5 * hint_14 <= 6 * hint_12, "{hint_14} against {hint_12}");
    assert!(hint_12 <= plain_12 && hint_14 < plain_14);
    // And as accurate as rounding lets any run be: within 500 ulp of Q of the exact
    // solution, 1e-4 of the ring's amplitude (measured: 53 and 130 ulp; the plain runs
    // 19 and 77 ulp, the second one at 88 times the evaluations).
    let ulp = f64::EPSILON * offset;
    for e in [hint_error_12, hint_error_14, plain_error_12, plain_error_14] {
        assert!(e < 500.0 * ulp, "{:.0} ulp", e / ulp);
    }
}
