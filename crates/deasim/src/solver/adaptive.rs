//! The shared driver of the embedded (error-controlled) Runge–Kutta pairs.
//!
//! A trial step h is accepted when its scaled error norm `err` ≤ 1. The next step
//! comes from one of two controllers, chosen per method:
//!
//! - [`Controller::HairerPi`] (Hairer, Nørsett & Wanner, §II.4, with Lund
//!   stabilisation): fac = err^e / err_prev^β, h_new = h / clamp(fac/0.9, 1/fac_max,
//!   1/fac_min), e = 1/5 − 0.75β (DOPRI5, β = 0.04);
//! - [`Controller::H211b`] (Söderlind's digital filter, b = 4, k = 8):
//!   h_new = h · 0.9 (1/err)^(1/bk) (1/err_prev)^(1/bk) (h/h_prev)^(−1/b), clamped to
//!   [fac_min, fac_max] (DOP853: its error estimate dips when a component crosses
//!   zero, and the PI controller then overshoots into a rejection; H211b cuts DOP853's
//!   rejections on the paper's baseline from 15 % to 4 %).
//!
//! After a rejection the step may not grow; a rejected step is retried with
//! h / min(1/fac_min, err^(1/k)/0.9). The initial step is Hairer's `hinit`.

use super::{
    locate_turning_points, turning_probes, Failure, FailureKind, Marks, Observation, OdeSystem,
    OutputGrid, Recorder, Solution, SolverSettings, SolverStats, Termination,
};

/// Step-size controller of an embedded pair (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Controller {
    /// Hairer's PI controller with Lund stabilisation β.
    HairerPi {
        /// β.
        beta: f64,
    },
    /// Söderlind's H211b filter with b = 4.
    H211b,
}

/// An embedded explicit Runge–Kutta pair with dense output.
pub(super) trait EmbeddedPair<const N: usize>: Default {
    /// Order used by `hinit`.
    const ORDER: f64;
    /// The step-size controller.
    const CONTROLLER: Controller;
    /// Smallest allowed h_new/h.
    const FAC_MIN: f64;
    /// Largest allowed h_new/h.
    const FAC_MAX: f64;

    /// A trial step from (t, y) with f(t, y) = `f0`; returns y₁ and the scaled error
    /// norm. `f` evaluates the right-hand side on the current piece.
    fn attempt(
        &mut self,
        f: &mut impl FnMut(f64, &[f64; N]) -> [f64; N],
        t: f64,
        y: &[f64; N],
        f0: &[f64; N],
        h: f64,
        rtol: f64,
        atol: f64,
    ) -> ([f64; N], f64);

    /// f(t + h, y₁) after an accepted step (free for FSAL pairs).
    fn end_derivative(
        &mut self,
        f: &mut impl FnMut(f64, &[f64; N]) -> [f64; N],
        t_end: f64,
        y1: &[f64; N],
    ) -> [f64; N];

    /// Builds the interpolant of the accepted step [t, t + h] (may evaluate f).
    fn prepare_dense(
        &mut self,
        f: &mut impl FnMut(f64, &[f64; N]) -> [f64; N],
        t: f64,
        y: &[f64; N],
        y1: &[f64; N],
        f1: &[f64; N],
        h: f64,
    );

    /// The interpolant at θ = (τ − t)/h ∈ [0, 1].
    fn dense(&self, theta: f64) -> [f64; N];

    /// The time derivative of the interpolant at θ (equal to f at both ends).
    fn dense_rate(&self, theta: f64) -> [f64; N];
}

/// Scaled RMS norm of `err` against atol + rtol·max(|y|, |y1|).
#[inline(always)]
pub(super) fn error_norm<const N: usize>(
    err: &[f64; N],
    y: &[f64; N],
    y1: &[f64; N],
    rtol: f64,
    atol: f64,
) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        let sk = atol + rtol * y[i].abs().max(y1[i].abs());
        s += (err[i] / sk) * (err[i] / sk);
    }
    (s / N as f64).sqrt()
}

/// Hairer's initial step guess.
fn initial_step<const N: usize>(
    f: &mut impl FnMut(f64, &[f64; N]) -> [f64; N],
    t: f64,
    y: &[f64; N],
    f0: &[f64; N],
    order: f64,
    h_max: f64,
    rtol: f64,
    atol: f64,
) -> f64 {
    let mut dnf = 0.0;
    let mut dny = 0.0;
    for i in 0..N {
        let sk = atol + rtol * y[i].abs();
        dnf += (f0[i] / sk) * (f0[i] / sk);
        dny += (y[i] / sk) * (y[i] / sk);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(h_max);
    let mut y1 = *y;
    for i in 0..N {
        y1[i] = y[i] + h * f0[i];
    }
    let f1 = f(t + h, &y1);
    let mut der2 = 0.0;
    for i in 0..N {
        let sk = atol + rtol * y[i].abs();
        der2 += ((f1[i] - f0[i]) / sk) * ((f1[i] - f0[i]) / sk);
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / order)
    };
    let h = (100.0 * h).min(h1).min(h_max);
    if h.is_finite() && h > 0.0 {
        h
    } else {
        1e-6f64.min(h_max)
    }
}

pub(super) fn integrate<P: EmbeddedPair<N>, S: OdeSystem<N>, const N: usize>(
    sys: &S,
    y0: [f64; N],
    end: f64,
    grid: OutputGrid,
    settings: &SolverSettings,
    mut marks: Marks,
) -> Solution<N> {
    let (rtol, atol) = (settings.rtol, settings.atol);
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
            return rec.finish(Termination::Failed(failure), stats, turning, marks);
        }};
    }
    if let Some(kind) = sys.check(&y0) {
        fail!(kind, 0.0, y0);
    }
    rec.push(y0);
    marks.record(0.0, 0.0, 1.0, |_| sys.observed(&y0));

    let mut pair = P::default();
    let mut t = 0.0f64;
    let mut y = y0;
    let mut next_bp = sys.next_breakpoint(t);
    let mut stop = next_bp.min(end);
    let mut piece = sys.piece(0.5 * (t + stop));
    // First stage that left the domain during the current trial step.
    let mut bad: Option<FailureKind> = None;
    let evals = std::cell::Cell::new(0u64);
    macro_rules! rhs {
        () => {
            &mut |tt: f64, yy: &[f64; N]| -> [f64; N] {
                evals.set(evals.get() + 1);
                if let Some(kind) = sys.check(yy) {
                    bad.get_or_insert(kind);
                    return [f64::NAN; N];
                }
                sys.rhs(tt, yy, piece)
            }
        };
    }
    let mut f0 = (rhs!())(t, &y);
    // x and ẋ at the start of the step.
    let (mut x0, mut v0) = (sys.observed(&y), sys.observed_rate(&y, &f0));
    let h_max = end;
    let mut h = initial_step(rhs!(), t, &y, &f0, P::ORDER, h_max, rtol, atol);
    let mut err_prev: f64 = 1e-4;
    let mut h_prev: f64 = 0.0;
    let mut rejected_last = false;
    let mut last_bad: Option<FailureKind> = None;
    let mut steps: u64 = 0;

    loop {
        if steps >= settings.max_steps {
            stats.rhs_evaluations = evals.get();
            // A budget spent on ever smaller steps towards the system's singularity
            // (λ → 0) is that singularity.
            let kind = match sys.underflow_reason(&y) {
                FailureKind::StepUnderflow => FailureKind::TooManySteps,
                near => near,
            };
            fail!(kind, t, y);
        }
        let mut h_try = h.min(h_max);
        let reaches_stop = t + 1.01 * h_try >= stop;
        if reaches_stop {
            h_try = stop - t;
        }
        if h_try <= 10.0 * f64::EPSILON * t.abs().max(end) || h_try.is_nan() {
            stats.rhs_evaluations = evals.get();
            let kind = last_bad.unwrap_or_else(|| sys.underflow_reason(&y));
            fail!(kind, t, y);
        }
        steps += 1;
        bad = None;
        let (y1, err) = pair.attempt(rhs!(), t, &y, &f0, h_try, rtol, atol);
        let inadmissible = bad.or_else(|| sys.check(&y1));
        if inadmissible.is_some() || !err.is_finite() {
            last_bad = inadmissible.or(Some(FailureKind::NonFinite));
            stats.rejected_steps += 1;
            rejected_last = true;
            h = 0.25 * h_try;
            continue;
        }
        if err <= 1.0 {
            let t_new = if reaches_stop { stop } else { t + h_try };
            let f1 = pair.end_derivative(rhs!(), t_new, &y1);
            let (x1, v1) = (sys.observed(&y1), sys.observed_rate(&y1, &f1));
            let mut dense_ready = false;
            // Turning points of x in (t, t_new], on the interpolant; one that leaves
            // the domain (λ ≤ 0 between two admissible ends) rejects the step.
            let (probes, n_probes) = turning_probes(x0, h_try * v0, x1, h_try * v1);
            if n_probes > 0 {
                pair.prepare_dense(rhs!(), t, &y, &y1, &f1, h_try);
                dense_ready = true;
                let before = turning.len();
                let outside = locate_turning_points(
                    sys,
                    t,
                    h_try,
                    &probes[..n_probes],
                    (v0, v1),
                    |th| pair.dense(th),
                    |th| pair.dense_rate(th),
                    &mut turning,
                );
                if let Some(kind) = outside {
                    turning.truncate(before);
                    last_bad = Some(kind);
                    stats.rejected_steps += 1;
                    rejected_last = true;
                    h = 0.25 * h_try;
                    continue;
                }
            }
            if v1 == 0.0 && t_new < end {
                turning.push(Observation {
                    time: t_new,
                    value: x1,
                });
            }
            last_bad = None;
            stats.accepted_steps += 1;
            if marks.pending_until(t_new) {
                if !dense_ready {
                    pair.prepare_dense(rhs!(), t, &y, &y1, &f1, h_try);
                    dense_ready = true;
                }
                marks.record(t, t_new, h_try, |th| {
                    if th >= 1.0 {
                        x1
                    } else {
                        sys.observed(&pair.dense(th))
                    }
                });
            }
            // Outputs in (t, t_new].
            while let Some(tk) = rec.pending() {
                if tk > t_new + rec.slack() {
                    break;
                }
                if tk >= t_new - rec.slack() {
                    rec.push(y1);
                } else {
                    if !dense_ready {
                        pair.prepare_dense(rhs!(), t, &y, &y1, &f1, h_try);
                        dense_ready = true;
                    }
                    rec.push(pair.dense((tk - t) / h_try));
                }
            }
            // Controller.
            let mut h_new = match P::CONTROLLER {
                Controller::HairerPi { beta } => {
                    let e = 1.0 / P::ORDER - 0.75 * beta;
                    let fac = (err.powf(e) / err_prev.powf(beta) / 0.9)
                        .clamp(1.0 / P::FAC_MAX, 1.0 / P::FAC_MIN);
                    h_try / fac
                }
                Controller::H211b => {
                    // (1/err)^(1/bk)·(1/err_prev)^(1/bk)·(h/h_prev)^(−1/4), one powf.
                    let ratio = if h_prev > 0.0 { h_try / h_prev } else { 1.0 };
                    let r = 0.9 * (1.0 / (err.max(1e-10) * err_prev)).powf(1.0 / (4.0 * P::ORDER))
                        / ratio.sqrt().sqrt();
                    h_try * r.clamp(P::FAC_MIN, P::FAC_MAX)
                }
            };
            h_prev = h_try;
            if rejected_last {
                h_new = h_new.min(h_try);
            }
            err_prev = err.max(1e-4);
            rejected_last = false;
            t = t_new;
            y = y1;
            f0 = f1;
            (x0, v0) = (x1, v1);
            h = h_new;
            if reaches_stop {
                if stop >= end {
                    stats.rhs_evaluations = evals.get();
                    return rec.finish(Termination::Completed, stats, turning, marks);
                }
                // A breakpoint: restart on the next piece.
                next_bp = sys.next_breakpoint(stop);
                stop = next_bp.min(end);
                let new_piece = sys.piece(0.5 * (t + stop));
                if new_piece != piece {
                    piece = new_piece;
                    f0 = (rhs!())(t, &y);
                    v0 = sys.observed_rate(&y, &f0);
                }
            }
        } else {
            stats.rejected_steps += 1;
            rejected_last = true;
            h = h_try / (1.0 / P::FAC_MIN).min(err.powf(1.0 / P::ORDER) / 0.9);
        }
    }
}
