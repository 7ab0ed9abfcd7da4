//! Classical fixed-step fourth-order Runge–Kutta.
//!
//! k₁ = f(tₙ, yₙ), k₂ = f(tₙ + h/2, yₙ + h k₁/2), k₃ = f(tₙ + h/2, yₙ + h k₂/2),
//! k₄ = f(tₙ + h, yₙ + h k₃), yₙ₊₁ = yₙ + h (k₁ + 2k₂ + 2k₃ + k₄)/6.
//!
//! The grid is tₙ = n·Δt (computed by multiplication, never accumulated). A step
//! that would straddle a breakpoint of the right-hand side is split there, so the
//! method keeps its order for piecewise-smooth drives; the last step is shortened to
//! end exactly at the final time.

use super::{
    locate_turning_points, turning_probes, Failure, FailureKind, Marks, Observation, OdeSystem,
    OutputGrid, Recorder, Solution, SolverSettings, SolverStats, Termination,
};
use crate::base::error::{Error, Result};

/// One RK4 step of length h from (t, y) on `piece`: (y₁, k₁ = f(t, y)). A stage
/// state outside the system's domain ends the step with that reason (so a collapse
/// through λ = 0 is reported as such, not as the NaN it would produce).
#[inline(always)]
fn step<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    piece: S::Piece,
    t: f64,
    y: &[f64; N],
    h: f64,
) -> Result<([f64; N], [f64; N]), FailureKind> {
    let f = |tt: f64, yy: &[f64; N]| match sys.check(yy) {
        Some(kind) => Err(kind),
        None => Ok(sys.rhs(tt, yy, piece)),
    };
    let k1 = f(t, y)?;
    let mut tmp = *y;
    for i in 0..N {
        tmp[i] = y[i] + 0.5 * h * k1[i];
    }
    let k2 = f(t + 0.5 * h, &tmp)?;
    for i in 0..N {
        tmp[i] = y[i] + 0.5 * h * k2[i];
    }
    let k3 = f(t + 0.5 * h, &tmp)?;
    for i in 0..N {
        tmp[i] = y[i] + h * k3[i];
    }
    let k4 = f(t + h, &tmp)?;
    let mut out = *y;
    for i in 0..N {
        out[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    Ok((out, k1))
}

/// A finished (sub)step whose interpolant waits for f at its end (the next
/// step's k₁): the cubic Hermite of each component through (y₀, f₀) and (y₁, f₁),
/// third-order accurate, RK4's dense output.
struct Pending<const N: usize> {
    t: f64,
    h: f64,
    y0: [f64; N],
    f0: [f64; N],
    y1: [f64; N],
}

impl<const N: usize> Pending<N> {
    fn state(&self, f1: &[f64; N], th: f64) -> [f64; N] {
        let (t2, t3) = (th * th, th * th * th);
        let (h00, h10, h01, h11) = (
            2.0 * t3 - 3.0 * t2 + 1.0,
            t3 - 2.0 * t2 + th,
            3.0 * t2 - 2.0 * t3,
            t3 - t2,
        );
        let mut out = [0.0; N];
        for i in 0..N {
            out[i] = h00 * self.y0[i]
                + h10 * self.h * self.f0[i]
                + h01 * self.y1[i]
                + h11 * self.h * f1[i];
        }
        out
    }

    fn rate(&self, f1: &[f64; N], th: f64) -> [f64; N] {
        let t2 = th * th;
        let (d00, d10, d01, d11) = (
            6.0 * t2 - 6.0 * th,
            3.0 * t2 - 4.0 * th + 1.0,
            6.0 * th - 6.0 * t2,
            3.0 * t2 - 2.0 * th,
        );
        let mut out = [0.0; N];
        for i in 0..N {
            out[i] =
                (d00 * self.y0[i] + d01 * self.y1[i]) / self.h + d10 * self.f0[i] + d11 * f1[i];
        }
        out
    }

    /// Turning points and marks of the step, now that f₁ is known; the reason when
    /// the interpolant leaves the domain at a turning point.
    fn close<S: OdeSystem<N>>(
        &self,
        sys: &S,
        f1: &[f64; N],
        turning: &mut Vec<Observation>,
        marks: &mut Marks,
    ) -> Option<FailureKind> {
        let (x0, v0) = (
            sys.observed(&self.y0),
            sys.observed_rate(&self.y0, &self.f0),
        );
        let (x1, v1) = (sys.observed(&self.y1), sys.observed_rate(&self.y1, f1));
        let (probes, n) = turning_probes(x0, self.h * v0, x1, self.h * v1);
        if n > 0 {
            let outside = locate_turning_points(
                sys,
                self.t,
                self.h,
                &probes[..n],
                (v0, v1),
                |th| self.state(f1, th),
                |th| self.rate(f1, th),
                turning,
            );
            if outside.is_some() {
                return outside;
            }
        }
        marks.record(self.t, self.t + self.h, self.h, |th| {
            sys.observed(&self.state(f1, th))
        });
        None
    }
}

pub(super) fn integrate<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    y0: [f64; N],
    end: f64,
    grid: OutputGrid,
    settings: &SolverSettings,
    mut marks: Marks,
) -> Result<Solution<N>> {
    let dt = settings.dt;
    if dt > end {
        return Err(Error::out_of_range(
            "dt",
            dt,
            &format!(
                "must not exceed the duration {} s",
                crate::base::error::number(end)
            ),
        ));
    }
    let ratio = grid.step / dt;
    let every = ratio.round();
    if every < 1.0 || (ratio - every).abs() > 1e-6 * ratio {
        return Err(Error::out_of_range(
            "output_step",
            grid.step,
            &format!("with solver rk4 it must be a whole multiple (>= 1) of dt = {dt} s"),
        ));
    }
    let every = every as u64;
    let steps = (end / dt - 1e-9).ceil().max(1.0) as u64;
    let mut stats = SolverStats::default();
    let mut rec = Recorder::new(grid);
    let mut turning: Vec<Observation> = Vec::new();
    macro_rules! fail {
        ($kind:expr, $time:expr, $state:expr) => {{
            let failure = Failure {
                kind: $kind,
                time: $time,
                state: $state,
            };
            return Ok(rec.finish(Termination::Failed(failure), stats, turning, marks));
        }};
    }
    if let Some(kind) = sys.check(&y0) {
        fail!(kind, 0.0, y0);
    }
    rec.push(y0);
    marks.record(0.0, 0.0, 1.0, |_| sys.observed(&y0));
    let mut y = y0;
    let mut next_bp = sys.next_breakpoint(0.0);
    let mut pending: Option<(Pending<N>, S::Piece)> = None;
    for n in 0..steps {
        if stats.accepted_steps >= settings.max_steps {
            fail!(FailureKind::TooManySteps, n as f64 * dt, y);
        }
        if crate::base::interrupt::requested() {
            fail!(FailureKind::Interrupted, n as f64 * dt, y);
        }
        let ta = n as f64 * dt;
        let tb = if n + 1 == steps {
            end
        } else {
            (n + 1) as f64 * dt
        };
        let mut t = ta;
        let mut yy = y;
        // Sub-steps: split at breakpoints strictly inside (t, tb).
        loop {
            let split = next_bp < tb - 1e-9 * dt;
            let t_end = if split { next_bp } else { tb };
            let piece = sys.piece(0.5 * (t + t_end));
            let result = step(sys, piece, t, &yy, t_end - t);
            stats.rhs_evaluations += 4;
            let (y1, k1) = match result {
                Ok(v) => v,
                Err(kind) => fail!(kind, ta, y),
            };
            if let Some((p, _)) = pending.take() {
                if let Some(kind) = p.close(sys, &k1, &mut turning, &mut marks) {
                    fail!(kind, p.t + p.h, p.y1);
                }
            }
            if let Some(kind) = sys.check(&y1) {
                fail!(kind, ta, y);
            }
            pending = Some((
                Pending {
                    t,
                    h: t_end - t,
                    y0: yy,
                    f0: k1,
                    y1,
                },
                piece,
            ));
            yy = y1;
            t = t_end;
            if !split {
                break;
            }
            next_bp = sys.next_breakpoint(t);
        }
        stats.accepted_steps += 1;
        if next_bp <= tb + 1e-9 * dt {
            next_bp = sys.next_breakpoint(tb.max(next_bp));
        }
        y = yy;
        if (n + 1) % every == 0 && rec.pending().is_some() {
            rec.push(y);
        }
    }
    if let Some((p, piece)) = pending.take() {
        let f1 = sys.rhs(end, &y, piece);
        stats.rhs_evaluations += 1;
        if let Some(kind) = p.close(sys, &f1, &mut turning, &mut marks) {
            fail!(kind, p.t + p.h, p.y1);
        }
    }
    Ok(rec.finish(Termination::Completed, stats, turning, marks))
}
