//! The Runge–Kutta–Nyström solvers (`deasim::solver::nystrom`) against independent
//! references only: closed-form solutions (the harmonic oscillator's cosine, Kepler's
//! equation for the two-body orbit) and DOP853 on the equivalent first-order system.
//! Nothing here is a number copied from the solvers' own output; the asserted
//! inequalities are the theory's (orders, tolerance proportionality) or robust margins.
//!
//! `cargo test -p deasim --test nystrom -- --nocapture` prints the measured orders,
//! errors and evaluation counts.

use deasim::error::Error;
use deasim::solver::nystrom::{
    solve_second_order, DenseOutput, NystromMethod, NystromSettings, SecondOrderSolution, SecondOrderSystem,
};
use deasim::solver::{solve, FailureKind, Method, OdeSystem, OutputGrid, SolverSettings, Termination};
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
        err = err.max((sol.last.position[d] - q[d]).abs()).max((sol.last.velocity[d] - v[d]).abs());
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
    let sol = solve(&k, [q0[0], q0[1], v0[0], v0[1]], end, grid_to(end), &settings).unwrap();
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
            let err = (sol.last.position[0] - q).abs().max((sol.last.velocity[0] - v).abs());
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
