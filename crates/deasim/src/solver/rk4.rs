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
    Failure, FailureKind, OdeSystem, OutputGrid, Recorder, Solution, SolverSettings, SolverStats,
    Termination,
};
use crate::error::{Error, Result};

/// One RK4 step of length h from (t, y) on `piece`. A stage state outside the
/// system's domain ends the step with that reason (so a collapse through λ = 0 is
/// reported as such, not as the NaN it would produce).
#[inline(always)]
fn step<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    piece: S::Piece,
    t: f64,
    y: &[f64; N],
    h: f64,
) -> Result<[f64; N], FailureKind> {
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
    Ok(out)
}

pub(super) fn integrate<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    y0: [f64; N],
    end: f64,
    grid: OutputGrid,
    settings: &SolverSettings,
) -> Result<Solution<N>> {
    let dt = settings.dt;
    if dt > end {
        return Err(Error::out_of_range(
            "dt",
            dt,
            &format!("must not exceed the duration {end} s"),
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
    if let Some(kind) = sys.check(&y0) {
        let failure = Failure {
            kind,
            time: 0.0,
            state: y0,
        };
        return Ok(rec.finish(Termination::Failed(failure), stats));
    }
    rec.push(y0);
    let mut y = y0;
    let mut next_bp = sys.next_breakpoint(0.0);
    for n in 0..steps {
        if stats.accepted_steps >= settings.max_steps {
            let failure = Failure {
                kind: FailureKind::TooManySteps,
                time: n as f64 * dt,
                state: y,
            };
            return Ok(rec.finish(Termination::Failed(failure), stats));
        }
        let ta = n as f64 * dt;
        let tb = if n + 1 == steps {
            end
        } else {
            (n + 1) as f64 * dt
        };
        let mut t = ta;
        let mut ynew = Ok(y);
        // Split at breakpoints strictly inside (t, tb).
        while next_bp < tb - 1e-9 * dt {
            let piece = sys.piece(0.5 * (t + next_bp));
            ynew = ynew.and_then(|yy| step(sys, piece, t, &yy, next_bp - t));
            stats.rhs_evaluations += 4;
            t = next_bp;
            next_bp = sys.next_breakpoint(t);
        }
        let piece = sys.piece(0.5 * (t + tb));
        let ynew = ynew.and_then(|yy| step(sys, piece, t, &yy, tb - t));
        stats.rhs_evaluations += 4;
        stats.accepted_steps += 1;
        if next_bp <= tb + 1e-9 * dt {
            next_bp = sys.next_breakpoint(tb.max(next_bp));
        }
        match ynew.and_then(|yy| sys.check(&yy).map_or(Ok(yy), Err)) {
            Ok(yy) => y = yy,
            Err(kind) => {
                let failure = Failure {
                    kind,
                    time: ta,
                    state: y,
                };
                return Ok(rec.finish(Termination::Failed(failure), stats));
            }
        }
        if (n + 1) % every == 0 && rec.pending().is_some() {
            rec.push(y);
        }
    }
    Ok(rec.finish(Termination::Completed, stats))
}
