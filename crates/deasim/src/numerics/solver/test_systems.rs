//! Test problems with closed-form solutions, run through every method: the solvers'
//! unit tests below, and integration tests and benches through the `test-utils`
//! feature (as diffsol shares its test models).
//!
//! Each system's `exact(t)` is its analytic solution from its `initial_state()`.

use super::{FailureKind, OdeSystem};
use crate::base::math;

/// x″ = −ω²x, x(0) = 1, x′(0) = 0: x = cos ωt.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    /// ω, rad/s.
    pub omega: f64,
}

impl Harmonic {
    /// (x, x′)(0) = (1, 0).
    pub fn initial_state(&self) -> [f64; 2] {
        [1.0, 0.0]
    }

    /// (cos ωt, −ω sin ωt).
    pub fn exact(&self, t: f64) -> [f64; 2] {
        let (s, c) = math::sin_cos(self.omega * t);
        [c, -self.omega * s]
    }
}

impl OdeSystem<2> for Harmonic {
    type Piece = ();
    fn piece(&self, _t: f64) {}
    fn next_breakpoint(&self, _t: f64) -> f64 {
        f64::INFINITY
    }
    fn rhs(&self, _t: f64, y: &[f64; 2], _p: ()) -> [f64; 2] {
        [y[1], -self.omega * self.omega * y[0]]
    }
    fn check(&self, y: &[f64; 2]) -> Option<FailureKind> {
        (!y[0].is_finite() || !y[1].is_finite()).then_some(FailureKind::NonFinite)
    }
}

/// x″ + ω²x = F·sq(t), sq = ±1 square wave of frequency f (+1 first), from rest.
/// Its right-hand side jumps at every half period: the test of stepping onto
/// breakpoints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SquareForced {
    /// ω, rad/s.
    pub omega: f64,
    /// F.
    pub force: f64,
    /// f of the square wave, Hz.
    pub freq: f64,
}

impl SquareForced {
    fn level(&self, piece: i64) -> f64 {
        if piece.rem_euclid(2) == 0 {
            self.force
        } else {
            -self.force
        }
    }

    /// (x, x′)(0) = (0, 0).
    pub fn initial_state(&self) -> [f64; 2] {
        [0.0, 0.0]
    }

    /// Exact solution, propagated piece by piece in closed form.
    pub fn exact(&self, t: f64) -> [f64; 2] {
        let w = self.omega;
        let (mut x, mut v, mut t0) = (0.0, 0.0, 0.0);
        let mut k = 0i64;
        loop {
            let t1 = (k + 1) as f64 / (2.0 * self.freq);
            let te = t1.min(t);
            let xp = self.level(k) / (w * w);
            let tau = te - t0;
            let (s, c) = math::sin_cos(w * tau);
            let nx = xp + (x - xp) * c + v / w * s;
            let nv = -(x - xp) * w * s + v * c;
            x = nx;
            v = nv;
            if t1 >= t {
                return [x, v];
            }
            t0 = t1;
            k += 1;
        }
    }
}

impl OdeSystem<2> for SquareForced {
    type Piece = i64;
    fn piece(&self, t: f64) -> i64 {
        (2.0 * self.freq * t).floor() as i64
    }
    fn next_breakpoint(&self, t: f64) -> f64 {
        let k = (2.0 * self.freq * t).floor() + 1.0;
        let mut b = k / (2.0 * self.freq);
        if b <= t {
            b = (k + 1.0) / (2.0 * self.freq);
        }
        b
    }
    fn rhs(&self, _t: f64, y: &[f64; 2], piece: i64) -> [f64; 2] {
        [y[1], self.level(piece) - self.omega * self.omega * y[0]]
    }
    fn check(&self, y: &[f64; 2]) -> Option<FailureKind> {
        (!y[0].is_finite() || !y[1].is_finite()).then_some(FailureKind::NonFinite)
    }
}

/// y′ = −1 on the domain y > 0 from y = 1: reaches the edge at t = 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Falling;

impl Falling {
    /// y(0) = 1.
    pub fn initial_state(&self) -> [f64; 1] {
        [1.0]
    }
    /// y = 1 − t (for t < 1).
    pub fn exact(&self, t: f64) -> [f64; 1] {
        [1.0 - t]
    }
}

impl OdeSystem<1> for Falling {
    type Piece = ();
    fn piece(&self, _t: f64) {}
    fn next_breakpoint(&self, _t: f64) -> f64 {
        f64::INFINITY
    }
    fn rhs(&self, _t: f64, _y: &[f64; 1], _p: ()) -> [f64; 1] {
        [-1.0]
    }
    fn check(&self, y: &[f64; 1]) -> Option<FailureKind> {
        if y[0].is_nan() {
            Some(FailureKind::NonFinite)
        } else if y[0] <= 0.0 {
            Some(FailureKind::Collapsed)
        } else {
            None
        }
    }
}

/// y′ = y² from y = 1: blows up at t = 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlowUp;

impl BlowUp {
    /// y(0) = 1.
    pub fn initial_state(&self) -> [f64; 1] {
        [1.0]
    }
    /// y = 1/(1 − t) (for t < 1).
    pub fn exact(&self, t: f64) -> [f64; 1] {
        [1.0 / (1.0 - t)]
    }
}

impl OdeSystem<1> for BlowUp {
    type Piece = ();
    fn piece(&self, _t: f64) {}
    fn next_breakpoint(&self, _t: f64) -> f64 {
        f64::INFINITY
    }
    fn rhs(&self, _t: f64, y: &[f64; 1], _p: ()) -> [f64; 1] {
        [y[0] * y[0]]
    }
    fn check(&self, y: &[f64; 1]) -> Option<FailureKind> {
        if !y[0].is_finite() {
            Some(FailureKind::NonFinite)
        } else if y[0] > 1e8 {
            Some(FailureKind::Diverged)
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::solver::*;

    fn settings(method: Method, dt: f64, rtol: f64) -> SolverSettings {
        SolverSettings {
            method,
            dt,
            rtol,
            atol: rtol * 1e-2,
            ..Default::default()
        }
    }

    fn max_error<S: OdeSystem<2>>(
        sys: &S,
        exact: impl Fn(f64) -> [f64; 2],
        end: f64,
        out: f64,
        s: &SolverSettings,
    ) -> f64 {
        let grid = OutputGrid::covering(end, out).unwrap();
        let sol = solve(sys, exact(0.0), end, grid, s).unwrap();
        assert_eq!(sol.termination, Termination::Completed);
        assert_eq!(sol.times.len(), grid.len);
        sol.times
            .iter()
            .zip(&sol.states)
            .map(|(&t, y)| (y[0] - exact(t)[0]).abs())
            .fold(0.0, f64::max)
    }

    #[test]
    fn rk4_is_fourth_order() {
        let sys = Harmonic {
            omega: 2.0 * std::f64::consts::PI,
        };
        let exact = |t: f64| {
            let (s, c) = math::sin_cos(sys.omega * t);
            [c, -sys.omega * s]
        };
        let e1 = max_error(&sys, exact, 2.0, 0.01, &settings(Method::Rk4, 1e-2, 1e-6));
        let e2 = max_error(&sys, exact, 2.0, 0.01, &settings(Method::Rk4, 5e-3, 1e-6));
        let e3 = max_error(&sys, exact, 2.0, 0.01, &settings(Method::Rk4, 2.5e-3, 1e-6));
        let (p1, p2) = (math::log2(e1 / e2), math::log2(e2 / e3));
        assert!(
            (p1 - 4.0).abs() < 0.1 && (p2 - 4.0).abs() < 0.1,
            "observed orders {p1}, {p2}"
        );
    }

    #[test]
    fn rk4_keeps_its_order_across_jumps() {
        // Jumps at k/14 s never fall on the Δt grid: splitting the step there keeps O(Δt⁴).
        let sys = SquareForced {
            omega: 9.0,
            force: 3.0,
            freq: 7.0,
        };
        let exact = |t: f64| sys.exact(t);
        let e1 = max_error(&sys, exact, 1.0, 0.01, &settings(Method::Rk4, 1e-2, 1e-6));
        let e2 = max_error(&sys, exact, 1.0, 0.01, &settings(Method::Rk4, 5e-3, 1e-6));
        let p = math::log2(e1 / e2);
        assert!(
            (p - 4.0).abs() < 0.3,
            "observed order {p} ({e1:e} → {e2:e})"
        );
    }

    #[test]
    fn adaptive_error_is_proportional_to_tolerance() {
        let sys = Harmonic {
            omega: 2.0 * std::f64::consts::PI,
        };
        let exact = |t: f64| {
            let (s, c) = math::sin_cos(sys.omega * t);
            [c, -sys.omega * s]
        };
        for method in [Method::Dopri5, Method::Dop853] {
            let tols = [1e-5, 1e-7, 1e-9, 1e-11];
            let errs: Vec<f64> = tols
                .iter()
                .map(|&tol| max_error(&sys, exact, 5.0, 0.01, &settings(method, 1e-3, tol)))
                .collect();
            for (tol, err) in tols.iter().zip(&errs) {
                assert!(
                    *err < 300.0 * tol,
                    "{method}: error {err:e} at rtol {tol:e}"
                );
            }
            // Log-log slope of error against tolerance over six decades.
            let slope = math::log10(errs[0] / errs[3]) / 6.0;
            assert!(
                (0.7..=1.2).contains(&slope),
                "{method}: slope {slope} from {errs:?}"
            );
        }
    }

    #[test]
    fn adaptive_steps_onto_jumps() {
        let sys = SquareForced {
            omega: 9.0,
            force: 3.0,
            freq: 7.0,
        };
        let exact = |t: f64| sys.exact(t);
        for method in [Method::Dopri5, Method::Dop853] {
            let err = max_error(&sys, exact, 3.0, 1e-3, &settings(method, 1e-3, 1e-10));
            // Response amplitude ~2F/ω² ≈ 0.07: relative error ~1e-9.
            assert!(err < 1e-9, "{method}: {err:e}");
        }
    }

    #[test]
    fn dense_output_is_as_accurate_as_the_steps() {
        let sys = Harmonic {
            omega: 2.0 * std::f64::consts::PI,
        };
        let exact = |t: f64| {
            let (s, c) = math::sin_cos(sys.omega * t);
            [c, -sys.omega * s]
        };
        for method in [Method::Dopri5, Method::Dop853] {
            // Loose tolerance: large steps, many output points inside each.
            let coarse = max_error(&sys, exact, 2.0, 1e-3, &settings(method, 1e-3, 1e-6));
            assert!(coarse < 3e-4, "{method}: {coarse:e}");
        }
    }

    #[test]
    fn failures_are_outcomes() {
        let grid = OutputGrid::covering(2.0, 0.01).unwrap();
        for method in Method::ALL {
            let s = settings(method, 1e-3, 1e-8);
            let sol = solve(&Falling, [1.0], 2.0, grid, &s).unwrap();
            let Termination::Failed(f) = sol.termination else {
                panic!("{method}: completed through the edge")
            };
            assert_eq!(f.kind, FailureKind::Collapsed, "{method}");
            assert!((f.time - 1.0).abs() < 2e-3, "{method}: {}", f.time);
            assert!(sol.times.last().unwrap() <= &1.0);
            assert!(sol.states.iter().all(|y| y[0] > 0.0));

            let sol = solve(&BlowUp, [1.0], 2.0, grid, &s).unwrap();
            let Termination::Failed(f) = sol.termination else {
                panic!("{method}: completed through a blow-up")
            };
            assert!(
                matches!(f.kind, FailureKind::Diverged | FailureKind::NonFinite),
                "{method}: {:?}",
                f.kind
            );
            // Fixed-step RK4 lags the singularity slightly.
            assert!(f.time < 1.01 && f.time > 0.9, "{method}: {}", f.time);
        }
    }

    #[test]
    fn step_budget_is_enforced() {
        let sys = Harmonic { omega: 1.0 };
        let grid = OutputGrid::covering(10.0, 0.1).unwrap();
        let s = SolverSettings {
            max_steps: 5,
            ..settings(Method::Dop853, 1e-3, 1e-12)
        };
        let sol = solve(&sys, [1.0, 0.0], 10.0, grid, &s).unwrap();
        assert!(matches!(
            sol.termination,
            Termination::Failed(Failure {
                kind: FailureKind::TooManySteps,
                ..
            })
        ));
    }

    #[test]
    fn identical_inputs_identical_bits() {
        let sys = SquareForced {
            omega: 9.0,
            force: 3.0,
            freq: 7.0,
        };
        let grid = OutputGrid::covering(1.0, 1e-3).unwrap();
        for method in Method::ALL {
            let s = settings(method, 1e-4, 1e-9);
            let a = solve(&sys, [0.0, 0.0], 1.0, grid, &s).unwrap();
            let b = solve(&sys, [0.0, 0.0], 1.0, grid, &s).unwrap();
            let bits = |sol: &Solution<2>| -> Vec<u64> {
                sol.states
                    .iter()
                    .flat_map(|y| y.map(f64::to_bits))
                    .collect()
            };
            assert_eq!(bits(&a), bits(&b), "{method}");
        }
    }

    #[test]
    fn rk4_rejects_output_step_not_multiple_of_dt() {
        let sys = Harmonic { omega: 1.0 };
        let grid = OutputGrid::covering(1.0, 1.5e-3).unwrap();
        let err = solve(
            &sys,
            [1.0, 0.0],
            1.0,
            grid,
            &settings(Method::Rk4, 1e-3, 1e-6),
        )
        .unwrap_err();
        assert!(err.to_string().contains("whole multiple"), "{err}");
    }

    #[test]
    fn settings_are_validated() {
        for bad in [
            SolverSettings {
                dt: 0.0,
                ..Default::default()
            },
            SolverSettings {
                dt: f64::NAN,
                ..Default::default()
            },
            SolverSettings {
                rtol: 0.0,
                ..Default::default()
            },
            SolverSettings {
                rtol: 1e-17,
                ..Default::default()
            },
            SolverSettings {
                atol: -1.0,
                ..Default::default()
            },
        ] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
        assert!(SolverSettings::default().validate().is_ok());
    }

    #[test]
    fn turning_points_of_cos_are_located_by_every_method() {
        // x = cos ωt: turning points at t = kπ/ω with x = (−1)^k, exactly.
        let sys = Harmonic {
            omega: 2.0 * std::f64::consts::PI * 3.0,
        };
        let end = 2.0;
        for (method, dt, rtol, tol_x, tol_t) in [
            (Method::Dop853, 1e-5, 1e-12, 1e-11, 1e-8),
            (Method::Dopri5, 1e-5, 1e-12, 1e-10, 1e-7),
            (Method::Rk4, 1e-4, 1e-6, 1e-9, 1e-6),
        ] {
            // A coarse output grid: the turning points must not depend on it.
            let grid = OutputGrid::covering(end, 0.1).unwrap();
            let sol = solve_marked(
                &sys,
                [1.0, 0.0],
                end,
                grid,
                &settings(method, dt, rtol),
                &[0.05, end],
            )
            .unwrap();
            // k = 1 … 11 inside (0, end); k = 12 falls on the end itself, where a method
            // may or may not see ẋ change sign.
            let expected = (end * sys.omega / std::f64::consts::PI - 1e-9).floor() as usize;
            let n = sol.turning_points.len();
            assert!(
                n == expected || n == expected + 1,
                "{method}: {:?}",
                sol.turning_points
            );
            for (k, p) in sol.turning_points.iter().enumerate() {
                let k = k + 1;
                let t = k as f64 * std::f64::consts::PI / sys.omega;
                let x = if k % 2 == 0 { 1.0 } else { -1.0 };
                assert!((p.time - t).abs() < tol_t, "{method}: t {} vs {t}", p.time);
                assert!(
                    (p.value - x).abs() < tol_x,
                    "{method}: x {} vs {x}",
                    p.value
                );
            }
            // Marks: the requested times, from the interpolant.
            let m: Vec<f64> = sol.marks.iter().map(|m| m.time).collect();
            assert_eq!(m, vec![0.05, end], "{method}");
            for mk in &sol.marks {
                assert!(
                    (mk.value - math::cos(sys.omega * mk.time)).abs() < tol_x,
                    "{method}"
                );
            }
        }
    }

    #[test]
    fn turning_probes_find_two_roots_with_equal_end_slopes() {
        // p(θ) = θ³ − 1.5θ² + 0.56θ: p′ = 3θ² − 3θ + 0.56 > 0 at both ends, zero at 0.28
        // and 0.72 — a wiggle inside one step.
        let (x0, x1) = (0.0, 1.0 - 1.5 + 0.56);
        let (m0, m1) = (0.56, 3.0 - 3.0 + 0.56);
        let (p, n) = turning_probes(x0, m0, x1, m1);
        assert_eq!(n, 5, "{p:?}");
        assert!(
            p[1] < 0.28 && 0.28 < p[2] && p[2] < 0.72 && 0.72 < p[3],
            "{p:?}"
        );
        // Monotone: none.
        assert_eq!(turning_probes(0.0, 1.0, 1.0, 1.0).1, 0);
        // A sign change: one root of p′, bracketed by 0, r/2, (r + 1)/2, 1.
        assert_eq!(turning_probes(0.0, 1.0, 0.0, -1.0).1, 4);
    }

    #[test]
    fn dense_rate_is_the_derivative_of_dense_output() {
        let sys = Harmonic { omega: 7.0 };
        let y0 = [1.0, 0.3];
        fn check<P: adaptive::EmbeddedPair<2>>(sys: &Harmonic, y0: [f64; 2]) {
            let mut pair = P::default();
            let mut f = adaptive::Rhs::new(sys, ());
            let h = 0.05;
            let f0 = f.eval(0.0, &y0);
            let trial = [adaptive::Trial {
                t: 0.0,
                y: y0,
                f0,
                h,
                rtol: 1e-10,
                atol: 1e-12,
                floor: [0.0; 2],
            }];
            let [(y1, _)] = P::attempt_lanes::<Harmonic, 1>(&mut [(&mut pair, &mut f)], &trial);
            let f1 = pair.end_derivative(&mut f, h, &y1);
            pair.prepare_dense(&mut f, 0.0, &y0, &y1, &f1, h);
            for i in 0..2 {
                assert!((pair.dense_rate(0.0)[i] - f0[i]).abs() < 1e-12);
                assert!((pair.dense_rate(1.0)[i] - f1[i]).abs() < 1e-12);
            }
            for th in [0.1, 0.37, 0.8] {
                let d = 1e-6;
                let fd = (pair.dense(th + d)[0] - pair.dense(th - d)[0]) / (2.0 * d * h);
                assert!((pair.dense_rate(th)[0] - fd).abs() < 1e-6, "{th}");
            }
        }
        check::<dop853::Dop853<2>>(&sys, y0);
        check::<dopri5::Dopri5<2>>(&sys, y0);
    }
}
