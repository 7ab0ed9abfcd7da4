//! The shared driver of the embedded (error-controlled) Runge–Kutta pairs.
//!
//! A trial step h is accepted when its scaled error norm `err` ≤ 1. The step rules —
//! the initial step, the step towards the next stop, the retry of an inadmissible
//! trial and the error-based laws — are [`super::control`]'s, shared with the
//! Runge–Kutta–Nyström driver; each pair chooses its law: DOPRI5 Hairer's PI
//! controller with Lund stabilisation (β = 0.04), DOP853 Söderlind's H211b filter
//! (its error estimate dips when a component crosses zero, and the PI controller then
//! overshoots into a rejection; H211b cuts DOP853's rejections on the paper's
//! baseline from 15 % to 4 %).

use super::control::{self, Controller, StepLaw};
use super::{
    locate_turning_points, turning_probes, Failure, FailureKind, Marks, Observation, OdeSystem,
    OutputGrid, Recorder, Solution, SolverSettings, SolverStats, Termination, ROUNDING_MARGIN,
};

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
    /// Σ|eₛ| of the error estimate's weights: its rounding noise per unit h and δf
    /// ([`OdeSystem::rhs_rounding`]).
    const ERROR_WEIGHT: f64;

    /// Trial steps of K independent lanes (each from (t, y) with f(t, y) = `f0`),
    /// computed stage by stage across the lanes so that their evaluations overlap;
    /// returns each lane's y₁ and scaled error norm, bit for bit what the lane would
    /// get alone (K = 1). `fs` evaluate the right-hand sides on the current pieces.
    fn attempt_lanes<S: OdeSystem<N>, const K: usize>(
        lanes: &mut [(&mut Self, &mut Rhs<'_, S, N>); K],
        trials: &[Trial<N>; K],
    ) -> [([f64; N], f64); K];

    /// f(t + h, y₁) after an accepted step (free for FSAL pairs).
    fn end_derivative<S: OdeSystem<N>>(
        &mut self,
        f: &mut Rhs<'_, S, N>,
        t_end: f64,
        y1: &[f64; N],
    ) -> [f64; N];

    /// Builds the interpolant of the accepted step [t, t + h] (may evaluate f).
    fn prepare_dense<S: OdeSystem<N>>(
        &mut self,
        f: &mut Rhs<'_, S, N>,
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

/// One lane's trial step: from (t, y) with f(t, y) = `f0`, of length h, under rtol/atol.
#[derive(Debug, Clone, Copy)]
pub(super) struct Trial<const N: usize> {
    /// t.
    pub t: f64,
    /// y(t).
    pub y: [f64; N],
    /// f(t, y).
    pub f0: [f64; N],
    /// The step.
    pub h: f64,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// The floor of each component's scale per unit |h|: κ·Σ|eₛ|·δfᵢ
    /// ([`OdeSystem::rhs_rounding`]).
    pub floor: [f64; N],
}

/// The right-hand side as the pairs see it: f on the current piece of the system,
/// counting evaluations and noting the first stage state outside the domain (whose
/// derivative is returned as NaN, which rejects the step).
pub(super) struct Rhs<'a, S: OdeSystem<N>, const N: usize> {
    sys: &'a S,
    piece: S::Piece,
    evaluations: u64,
    bad: Option<FailureKind>,
}

impl<'a, S: OdeSystem<N>, const N: usize> Rhs<'a, S, N> {
    /// f of `sys` on `piece`, no evaluations yet.
    pub(super) fn new(sys: &'a S, piece: S::Piece) -> Self {
        Rhs {
            sys,
            piece,
            evaluations: 0,
            bad: None,
        }
    }

    /// [`OdeSystem::forcing`] at t on the current piece.
    #[inline(always)]
    pub(super) fn forcing(&self, t: f64) -> f64 {
        self.sys.forcing(t, self.piece)
    }

    /// f(t, y) with the forcing `w` at t already computed.
    #[inline(always)]
    pub(super) fn eval_forced(&mut self, t: f64, y: &[f64; N], w: f64) -> [f64; N] {
        self.evaluations += 1;
        if let Some(kind) = self.sys.check(y) {
            self.bad.get_or_insert(kind);
            return [f64::NAN; N];
        }
        self.sys.rhs_forced(t, y, self.piece, w)
    }

    /// f(t, y).
    #[inline(always)]
    pub(super) fn eval(&mut self, t: f64, y: &[f64; N]) -> [f64; N] {
        let w = self.forcing(t);
        self.eval_forced(t, y, w)
    }
}

/// Σ|wₛ|: the rounding noise a combination Σ wₛkₛ of stages carries per unit noise in
/// each stage ([`EmbeddedPair::ERROR_WEIGHT`]).
pub(crate) const fn abs_sum<const S: usize>(weights: &[f64; S]) -> f64 {
    let mut sum = 0.0;
    let mut s = 0;
    while s < S {
        sum += weights[s].abs();
        s += 1;
    }
    sum
}

/// Scaled RMS norm of `err` against atol + rtol·max(|y|, |y1|), floored at |h|·`floor`
/// ([`Trial::floor`]).
#[inline(always)]
pub(super) fn error_norm<const N: usize>(
    err: &[f64; N],
    y: &[f64; N],
    y1: &[f64; N],
    rtol: f64,
    atol: f64,
    h: f64,
    floor: &[f64; N],
) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        let sk = (atol + rtol * y[i].abs().max(y1[i].abs())).max(h.abs() * floor[i]);
        s += (err[i] / sk) * (err[i] / sk);
    }
    (s / N as f64).sqrt()
}

/// Hairer's initial step guess.
fn initial_step<S: OdeSystem<N>, const N: usize>(
    f: &mut Rhs<'_, S, N>,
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
    let h = control::first_guess(dnf, dny, h_max);
    let mut y1 = *y;
    for i in 0..N {
        y1[i] = y[i] + h * f0[i];
    }
    let f1 = f.eval(t + h, &y1);
    let mut der2 = 0.0;
    for i in 0..N {
        let sk = atol + rtol * y[i].abs();
        der2 += ((f1[i] - f0[i]) / sk) * ((f1[i] - f0[i]) / sk);
    }
    control::refined_guess(h, der2.sqrt() / h, dnf, 1.0 / order, h_max)
}

/// The trial step that [`Lane::prepare`] chose for a lane (a macro, not a method,
/// so that the lane's pair and right-hand side stay borrowable mutably beside it).
macro_rules! trial {
    ($lane:expr) => {
        Trial {
            t: $lane.t,
            y: $lane.y,
            f0: $lane.f0,
            h: $lane.h_try,
            rtol: $lane.rtol,
            atol: $lane.atol,
            floor: $lane.floor,
        }
    };
}

/// One integration in progress: the driver's whole state between trial steps, so
/// that several independent runs can advance in lockstep on one thread
/// ([`integrate_stream`]) with exactly the arithmetic of a run alone ([`integrate`]).
pub(super) struct Lane<'a, P: EmbeddedPair<N>, S: OdeSystem<N>, const N: usize> {
    pair: P,
    f: Rhs<'a, S, N>,
    end: f64,
    rtol: f64,
    atol: f64,
    /// [`Trial::floor`].
    floor: [f64; N],
    max_steps: u64,
    stats: SolverStats,
    rec: Recorder<N>,
    turning: Vec<Observation>,
    marks: Marks,
    t: f64,
    y: [f64; N],
    f0: [f64; N],
    // x and ẋ at the start of the step.
    x0: f64,
    v0: f64,
    stop: f64,
    h: f64,
    h_try: f64,
    reaches_stop: bool,
    /// The step law and its memory of the steps before.
    law: StepLaw,
    last_bad: Option<FailureKind>,
    steps: u64,
    /// The solution once the run has ended.
    done: Option<Solution<N>>,
}

impl<'a, P: EmbeddedPair<N>, S: OdeSystem<N>, const N: usize> Lane<'a, P, S, N> {
    /// A run from y(0) = `y0` (already finished when `y0` is outside the domain).
    pub(super) fn new(
        sys: &'a S,
        y0: [f64; N],
        end: f64,
        grid: OutputGrid,
        settings: &SolverSettings,
        mut marks: Marks,
    ) -> Self {
        let (rtol, atol) = (settings.rtol, settings.atol);
        let mut rec = Recorder::new(grid);
        let initial = sys.check(&y0);
        if initial.is_none() {
            rec.push(y0);
            marks.record(0.0, 0.0, 1.0, |_| sys.observed(&y0));
        }
        let t = 0.0f64;
        let stop = sys.next_breakpoint(t).min(end);
        let mut f = Rhs::new(sys, sys.piece(0.5 * (t + stop)));
        // A start outside the domain ends the run before any evaluation.
        let (f0, h) = match initial {
            Some(_) => ([0.0; N], 0.0),
            None => {
                let f0 = f.eval(t, &y0);
                let h = initial_step(&mut f, t, &y0, &f0, P::ORDER, end, rtol, atol);
                (f0, h)
            }
        };
        let rounding = sys.rhs_rounding();
        let floor = std::array::from_fn(|i| ROUNDING_MARGIN * P::ERROR_WEIGHT * rounding[i]);
        let mut lane = Lane {
            pair: P::default(),
            end,
            rtol,
            atol,
            floor,
            max_steps: settings.max_steps,
            stats: SolverStats::default(),
            rec,
            turning: Vec::new(),
            marks,
            t,
            y: y0,
            f0,
            x0: sys.observed(&y0),
            v0: sys.observed_rate(&y0, &f0),
            stop,
            h,
            h_try: 0.0,
            reaches_stop: false,
            law: StepLaw::new(P::CONTROLLER, P::ORDER, P::FAC_MIN, P::FAC_MAX),
            last_bad: None,
            steps: 0,
            done: None,
            f,
        };
        if let Some(kind) = initial {
            lane.fail(kind);
        }
        lane
    }

    /// Ends the run with `kind` at the current time and state.
    fn fail(&mut self, kind: FailureKind) {
        let failure = Failure {
            kind,
            time: self.t,
            state: self.y,
        };
        self.end(Termination::Failed(failure));
    }

    /// Ends the run: its solution, with the outputs and observations made so far.
    fn end(&mut self, termination: Termination<N>) {
        self.stats.rhs_evaluations = self.f.evaluations;
        let rec = std::mem::replace(
            &mut self.rec,
            Recorder::new(OutputGrid { step: 1.0, len: 0 }),
        );
        let marks = std::mem::replace(&mut self.marks, Marks::new(Vec::new()));
        self.done = Some(rec.finish(
            termination,
            self.stats,
            std::mem::take(&mut self.turning),
            marks,
        ));
    }

    /// Chooses the next trial step; `false` when the run has ended instead.
    #[inline]
    pub(super) fn prepare(&mut self) -> bool {
        if self.done.is_some() {
            return false;
        }
        if self.steps >= self.max_steps {
            // A budget spent on ever smaller steps towards the system's singularity
            // (λ → 0) is that singularity.
            let kind = match self.f.sys.underflow_reason(&self.y) {
                FailureKind::StepUnderflow => FailureKind::TooManySteps,
                near => near,
            };
            self.fail(kind);
            return false;
        }
        if crate::base::interrupt::requested() {
            self.fail(FailureKind::Interrupted);
            return false;
        }
        let (t, stop, end) = (self.t, self.stop, self.end);
        let Some((h_try, reaches_stop)) = control::trial_step(t, self.h.min(end), stop, end) else {
            let kind = self
                .last_bad
                .unwrap_or_else(|| self.f.sys.underflow_reason(&self.y));
            self.fail(kind);
            return false;
        };
        self.steps += 1;
        self.f.bad = None;
        self.h_try = h_try;
        self.reaches_stop = reaches_stop;
        true
    }

    /// The trial step chosen by [`Lane::prepare`], alone.
    #[inline]
    pub(super) fn attempt(&mut self) -> ([f64; N], f64) {
        let trial = [trial!(self)];
        let [out] = P::attempt_lanes::<S, 1>(&mut [(&mut self.pair, &mut self.f)], &trial);
        out
    }

    /// Accepts or rejects the trial step (y₁, err); `false` when the run has ended.
    pub(super) fn conclude(&mut self, y1: [f64; N], err: f64) -> bool {
        let sys = self.f.sys;
        let (t, h_try, reaches_stop, stop, end) =
            (self.t, self.h_try, self.reaches_stop, self.stop, self.end);
        let inadmissible = self.f.bad.or_else(|| sys.check(&y1));
        if inadmissible.is_some() || !err.is_finite() {
            self.last_bad = inadmissible.or(Some(FailureKind::NonFinite));
            self.stats.rejected_steps += 1;
            self.h = self.law.inadmissible(h_try);
            return true;
        }
        if err > 1.0 {
            self.stats.rejected_steps += 1;
            self.h = self.law.rejected(err, h_try);
            return true;
        }
        let y = self.y;
        let t_new = if reaches_stop { stop } else { t + h_try };
        let f1 = self.pair.end_derivative(&mut self.f, t_new, &y1);
        let (x1, v1) = (sys.observed(&y1), sys.observed_rate(&y1, &f1));
        let mut dense_ready = false;
        // Turning points of x in (t, t_new], on the interpolant; one that leaves
        // the domain (λ ≤ 0 between two admissible ends) rejects the step.
        let (probes, n_probes) = turning_probes(self.x0, h_try * self.v0, x1, h_try * v1);
        if n_probes > 0 {
            self.pair.prepare_dense(&mut self.f, t, &y, &y1, &f1, h_try);
            dense_ready = true;
            let before = self.turning.len();
            let pair = &self.pair;
            let outside = locate_turning_points(
                sys,
                t,
                h_try,
                &probes[..n_probes],
                (self.v0, v1),
                |th| pair.dense(th),
                |th| pair.dense_rate(th),
                &mut self.turning,
            );
            if let Some(kind) = outside {
                self.turning.truncate(before);
                self.last_bad = Some(kind);
                self.stats.rejected_steps += 1;
                self.h = self.law.inadmissible(h_try);
                return true;
            }
        }
        if v1 == 0.0 && t_new < end {
            self.turning.push(Observation {
                time: t_new,
                value: x1,
            });
        }
        self.last_bad = None;
        self.stats.accepted_steps += 1;
        if self.marks.pending_until(t_new) {
            if !dense_ready {
                self.pair.prepare_dense(&mut self.f, t, &y, &y1, &f1, h_try);
                dense_ready = true;
            }
            let pair = &self.pair;
            self.marks.record(t, t_new, h_try, |th| {
                if th >= 1.0 {
                    x1
                } else {
                    sys.observed(&pair.dense(th))
                }
            });
        }
        // Outputs in (t, t_new].
        while let Some(tk) = self.rec.pending() {
            if tk > t_new + self.rec.slack() {
                break;
            }
            if tk >= t_new - self.rec.slack() {
                self.rec.push(y1);
            } else {
                if !dense_ready {
                    self.pair.prepare_dense(&mut self.f, t, &y, &y1, &f1, h_try);
                    dense_ready = true;
                }
                self.rec.push(self.pair.dense((tk - t) / h_try));
            }
        }
        let h_new = self.law.accepted(err, h_try);
        self.t = t_new;
        self.y = y1;
        self.f0 = f1;
        (self.x0, self.v0) = (x1, v1);
        self.h = h_new;
        if reaches_stop {
            if stop >= end {
                self.end(Termination::Completed);
                return false;
            }
            // A breakpoint: restart on the next piece.
            self.stop = sys.next_breakpoint(stop).min(end);
            let new_piece = sys.piece(0.5 * (self.t + self.stop));
            if new_piece != self.f.piece {
                self.f.piece = new_piece;
                self.f0 = self.f.eval(self.t, &self.y);
                self.v0 = sys.observed_rate(&self.y, &self.f0);
            }
        }
        true
    }

    /// The solution (once [`Lane::prepare`] or [`Lane::conclude`] returned `false`).
    pub(super) fn into_solution(self) -> Solution<N> {
        self.done
            .expect("a lane is read only after its run has ended")
    }
}

pub(super) fn integrate<P: EmbeddedPair<N>, S: OdeSystem<N>, const N: usize>(
    sys: &S,
    y0: [f64; N],
    end: f64,
    grid: OutputGrid,
    settings: &SolverSettings,
    marks: Marks,
) -> Solution<N> {
    let mut lane = Lane::<P, S, N>::new(sys, y0, end, grid, settings, marks);
    while lane.prepare() {
        let (y1, err) = lane.attempt();
        if !lane.conclude(y1, err) {
            break;
        }
    }
    lane.into_solution()
}

/// One run handed to [`integrate_stream`]: a tag for the caller, the system, y(0),
/// the final time, the output grid, the settings and the mark times.
pub(super) type Problem<'a, S, T, const N: usize> = (
    T,
    &'a S,
    [f64; N],
    f64,
    OutputGrid,
    &'a SolverSettings,
    Marks,
);

/// How many runs [`integrate_stream`] keeps going on one thread (its step code has
/// arms for up to four).
pub(super) const LANES: usize = 4;
// Four chains fill the pipeline: on the benchmark report's studies, two lanes run 1.3× and
// four 1.45× faster than one; eight are no faster than four.

/// Trial steps of K active lanes at once (stage by stage across them), each then
/// accepted or rejected; `false` for each lane whose run ended.
fn step_lanes<P: EmbeddedPair<N>, S: OdeSystem<N>, T, const N: usize, const K: usize>(
    mut lanes: [&mut (T, Lane<'_, P, S, N>); K],
) -> [bool; K] {
    let trials: [Trial<N>; K] = std::array::from_fn(|c| trial!(lanes[c].1));
    let results = {
        let mut views = lanes.each_mut().map(|l| (&mut l.1.pair, &mut l.1.f));
        P::attempt_lanes::<S, K>(&mut views, &trials)
    };
    std::array::from_fn(|c| {
        let lane = &mut lanes[c].1;
        let (y1, err) = results[c];
        lane.conclude(y1, err) && lane.prepare()
    })
}

/// Runs the problems that `next` hands out, [`LANES`] at a time on this thread: their
/// trial steps interleave stage by stage ([`EmbeddedPair::attempt_lanes`]), so that the
/// processor overlaps the chains of dependent evaluations, and a lane whose run ends
/// takes the next problem at once. Each run's arithmetic is exactly that of
/// [`integrate`]; `done` receives each solution with its tag as the run ends.
pub(super) fn integrate_stream<'a, P, S, T, const N: usize>(
    mut next: impl FnMut() -> Option<Problem<'a, S, T, N>>,
    mut done: impl FnMut(T, Solution<N>),
) where
    P: EmbeddedPair<N>,
    S: OdeSystem<N> + 'a,
{
    let mut slots: [Option<(T, Lane<'a, P, S, N>)>; LANES] = std::array::from_fn(|_| None);
    loop {
        for slot in slots.iter_mut() {
            while slot.is_none() {
                let Some((tag, sys, y0, end, grid, settings, marks)) = next() else {
                    break;
                };
                let mut lane = Lane::<P, S, N>::new(sys, y0, end, grid, settings, marks);
                if lane.prepare() {
                    *slot = Some((tag, lane));
                } else {
                    done(tag, lane.into_solution());
                }
            }
        }
        let mut live = [true; LANES];
        {
            let mut refs = slots.each_mut().map(|s| s.as_mut());
            let mut index = [0usize; LANES];
            let mut count = 0;
            for (i, r) in refs.iter().enumerate() {
                if r.is_some() {
                    index[count] = i;
                    count += 1;
                }
            }
            macro_rules! take {
                ($($k:literal),*) => {
                    [$(refs[index[$k]].take().expect("an active lane")),*]
                };
            }
            // Fewer than LANES active: nothing is left to start (the tail).
            fn widen<const K: usize>(x: [bool; K]) -> [bool; LANES] {
                let mut out = [true; LANES];
                out[..K].copy_from_slice(&x);
                out
            }
            let stepped = match count {
                0 => return,
                1 => widen(step_lanes(take!(0))),
                2 => widen(step_lanes(take!(0, 1))),
                3 => widen(step_lanes(take!(0, 1, 2))),
                _ => widen(step_lanes(take!(0, 1, 2, 3))),
            };
            for k in 0..count {
                live[index[k]] = stepped[k];
            }
        }
        for (slot, live) in slots.iter_mut().zip(live) {
            if !live {
                if let Some((tag, lane)) = slot.take() {
                    done(tag, lane.into_solution());
                }
            }
        }
    }
}
