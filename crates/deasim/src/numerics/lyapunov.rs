//! The largest Lyapunov exponent λ₁ of a run, by Benettin's method on the
//! tangent-linear (variational) equations.
//!
//! # Equations
//! Along a solution y(t) of y′ = f(t, y), a small separation δy obeys the
//! variational equation
//!
//! δy′ = J(t, y) δy,  J = ∂f/∂y,
//!
//! integrated here together with the state as one system of 2N components
//! ([`Variational`]). The separation grows as ‖δy(t)‖ ~ e^(λ₁t) for almost every
//! δy(0), where λ₁ (1/s) is the largest Lyapunov exponent: λ₁ > 0 is chaos (a
//! 1e-10 error of the initial state, or of the solver, reaches O(1) after
//! ≈ 23/λ₁ s), λ₁ < 0 an attracting equilibrium or a response locked to the drive,
//! λ₁ = 0 a ring or a quasi-periodic motion (the separation grows only
//! polynomially, by the shear of nearby orbits of slightly different frequency).
//!
//! # Benettin's method
//! The run is cut into segments [t_k, t_k+1] of length τ (a drive period, or a
//! part of one). Each segment starts from ‖δy‖ = 1 and ends with the growth factor
//! g_k = ‖δy(t_k+1)‖, after which δy is renormalised to unit length (Benettin,
//! Galgani, Giorgilli & Strelcyn, Meccanica 15, 1980). Then
//!
//! λ₁ ≈ Σ_k ln g_k / Σ_k τ_k
//!
//! over the segments of a measurement window after a transient
//! ([`LyapunovSettings::transient_fraction`]). Its uncertainty comes from B
//! consecutive blocks of segments ([`LyapunovSettings::blocks`]): the half-width of
//! the 95 % confidence interval is t₀.₉₇₅,B−1 · s_B/√B, with s_B the standard
//! deviation of the blocks' own exponents (a batch-means estimate: the blocks are
//! long enough to be nearly independent).
//!
//! # The Jacobian
//! [`Linearised::tangent`] gives J·δy. The equi-biaxial and viscoelastic DEA models
//! derive it analytically (in [`crate::physics::model`] and [`crate::physics::viscoelastic`], tested
//! against finite differences); the default, used by the two-degree-of-freedom
//! model, is the central difference (f(y + hδy) − f(y − hδy))/(2h) with h scaled to
//! the state ([`finite_difference_tangent`]), accurate to ~1e-10 relative, far
//! below what an exponent estimated over a finite run can resolve.
//!
//! The separation is measured in the norm ‖δy‖ = √Σ(wⱼδyⱼ)² of
//! [`Linearised::separation_weights`]: the DEA models weigh a rate by 1/(2πfₙ), so
//! that a ring's separation keeps a nearly constant norm. A state component that
//! only accumulates (the dissipated energy 𝒟 of the viscoelastic model, which feeds
//! back into nothing) has weight 0: its row and column of J are zero and its tangent
//! component stays 0.

use crate::base::error::{require_positive, Error, Result};
use crate::base::math;
use crate::numerics::solver::{
    self, FailureKind, Observation, OdeSystem, OutputGrid, SolverSettings,
};
use crate::numerics::solver::{SolverStats, Termination};

/// A system whose Jacobian-vector products J(t, y)·v are available.
pub trait Linearised<const N: usize>: OdeSystem<N> {
    /// J(t, y)·v on `piece`, with `w` = [`OdeSystem::forcing`]`(t, piece)`.
    /// Default: [`finite_difference_tangent`].
    fn tangent(&self, t: f64, y: &[f64; N], piece: Self::Piece, w: f64, v: &[f64; N]) -> [f64; N] {
        finite_difference_tangent(self, t, y, piece, w, v)
    }

    /// (f(t, y), J·v) together, given `w` = [`OdeSystem::forcing`]`(t, piece)`:
    /// what the variational system evaluates. Default: [`OdeSystem::rhs_forced`] and
    /// [`Linearised::tangent`]; the DEA models share their constitutive law's powers
    /// of λ between the two.
    fn rhs_and_tangent(
        &self,
        t: f64,
        y: &[f64; N],
        piece: Self::Piece,
        w: f64,
        v: &[f64; N],
    ) -> ([f64; N], [f64; N]) {
        (
            self.rhs_forced(t, y, piece, w),
            self.tangent(t, y, piece, w, v),
        )
    }

    /// The weights wⱼ of the separation's norm ‖δy‖ = √Σ(wⱼδyⱼ)²: by default 1.
    /// The exponent does not depend on the norm, but its estimate over a finite
    /// window does, by up to ln(ratio of the norm's extremes along an orbit)/window:
    /// an oscillator's (δx, δẋ) under the plain norm swings by its ω between
    /// δx-like and δẋ-like phases, so the DEA models weigh a rate by 1/(2πfₙ),
    /// which makes the norm of a ring nearly constant. A weight of 0 leaves a
    /// component out: its column of J must be zero (it does not act on the others),
    /// and its separation is held at 0 ([`Variational`]).
    fn separation_weights(&self) -> [f64; N] {
        [1.0; N]
    }
}

/// The unit separation δy(0) of `weights`: equal weighted parts of every
/// component that counts (what every tangent run starts from).
pub fn initial_separation<const N: usize>(weights: &[f64; N]) -> [f64; N] {
    let n = weights.iter().filter(|w| **w > 0.0).count().max(1) as f64;
    weights.map(|w| if w > 0.0 { 1.0 / (w * n.sqrt()) } else { 0.0 })
}

/// ‖δy‖ = √Σ(wⱼδyⱼ)².
fn weighted_norm<const N: usize>(dy: &[f64; N], weights: &[f64; N]) -> f64 {
    dy.iter()
        .zip(weights)
        .map(|(x, w)| (x * w) * (x * w))
        .sum::<f64>()
        .sqrt()
}

/// Relative size of the central-difference step of [`finite_difference_tangent`]:
/// ∛ε balances truncation (h²) against rounding (ε/h).
pub const DIFFERENCE_STEP: f64 = 6.0e-6;

/// J(t, y)·v by the central difference (f(y + hv) − f(y − hv))/(2h), with h chosen
/// so that no component moves by more than [`DIFFERENCE_STEP`]·(|yⱼ| + 1).
pub fn finite_difference_tangent<S: OdeSystem<N> + ?Sized, const N: usize>(
    system: &S,
    t: f64,
    y: &[f64; N],
    piece: S::Piece,
    w: f64,
    v: &[f64; N],
) -> [f64; N] {
    let reach = y
        .iter()
        .zip(v)
        .map(|(yj, vj)| vj.abs() / (yj.abs() + 1.0))
        .fold(0.0, f64::max);
    if reach == 0.0 || !reach.is_finite() {
        return [0.0; N];
    }
    let h = DIFFERENCE_STEP / reach;
    let shifted = |sign: f64| {
        let mut z = *y;
        for (zj, vj) in z.iter_mut().zip(v) {
            *zj += sign * h * vj;
        }
        system.rhs_forced(t, &z, piece, w)
    };
    let (plus, minus) = (shifted(1.0), shifted(-1.0));
    let mut out = [0.0; N];
    for j in 0..N {
        out[j] = (plus[j] - minus[j]) / (2.0 * h);
    }
    out
}

/// The state and its separation, (y, δy), as one system of M = 2N components, with
/// its time shifted by `start` (a segment of Benettin's method starts at t = 0 of
/// the solver and at t = `start` of the system).
#[derive(Debug, Clone, Copy)]
pub struct Variational<'a, S, const N: usize, const M: usize> {
    system: &'a S,
    start: f64,
    length: f64,
    /// Which components count ([`Linearised::separation_weights`] > 0): the
    /// separation of the others is held at 0.
    counted: [bool; N],
}

impl<'a, S: Linearised<N>, const N: usize, const M: usize> Variational<'a, S, N, M> {
    /// The variational system of `system` on the segment [`start`, `start` +
    /// `length`] of its time; `None` unless M = 2N.
    pub fn new(system: &'a S, start: f64, length: f64) -> Option<Self> {
        let weights = system.separation_weights();
        (M == 2 * N).then(|| Variational {
            system,
            start,
            length,
            counted: weights.map(|w| w > 0.0),
        })
    }

    /// The state part of an extended state.
    pub fn state(y: &[f64; M]) -> [f64; N] {
        std::array::from_fn(|j| y[j])
    }

    /// The separation part of an extended state.
    pub fn separation(y: &[f64; M]) -> [f64; N] {
        std::array::from_fn(|j| y[N + j])
    }

    /// The extended state (y, δy).
    pub fn join(y: &[f64; N], dy: &[f64; N]) -> [f64; M] {
        std::array::from_fn(|j| if j < N { y[j] } else { dy[j - N] })
    }
}

impl<S: Linearised<N>, const N: usize, const M: usize> OdeSystem<M> for Variational<'_, S, N, M> {
    type Piece = S::Piece;

    fn piece(&self, t: f64) -> S::Piece {
        self.system.piece(self.start + t)
    }

    /// The system's next breakpoint in the segment's time. Rounding of start + t
    /// may put a breakpoint the solver has just stepped onto at or behind t: it is
    /// skipped, so that the solver never steps back onto it; and a breakpoint within
    /// rounding of the segment's end is the end (the next segment starts on it),
    /// not a point a few ulps before it.
    fn next_breakpoint(&self, t: f64) -> f64 {
        let mut b = self.system.next_breakpoint(self.start + t);
        while b.is_finite() && b - self.start <= t {
            b = self.system.next_breakpoint(b);
        }
        let local = b - self.start;
        if local >= self.length * (1.0 - 1e-12) {
            f64::INFINITY
        } else {
            local
        }
    }

    fn rhs(&self, t: f64, y: &[f64; M], piece: S::Piece) -> [f64; M] {
        self.rhs_forced(t, y, piece, self.forcing(t, piece))
    }

    fn forcing(&self, t: f64, piece: S::Piece) -> f64 {
        self.system.forcing(self.start + t, piece)
    }

    fn rhs_forced(&self, t: f64, y: &[f64; M], piece: S::Piece, w: f64) -> [f64; M] {
        let (x, mut v) = (Self::state(y), Self::separation(y));
        let t = self.start + t;
        // A component left out (weight 0, e.g. a circuit's work and loss
        // accumulators) keeps a zero separation even where its row of J is not
        // zero: grown, it would shrink the finite-difference step to rounding noise.
        for (vj, &c) in v.iter_mut().zip(&self.counted) {
            if !c {
                *vj = 0.0;
            }
        }
        let (f, mut jv) = self.system.rhs_and_tangent(t, &x, piece, w, &v);
        for (j, &c) in jv.iter_mut().zip(&self.counted) {
            if !c {
                *j = 0.0;
            }
        }
        Self::join(&f, &jv)
    }

    fn check(&self, y: &[f64; M]) -> Option<FailureKind> {
        self.system.check(&Self::state(y)).or_else(|| {
            Self::separation(y)
                .iter()
                .any(|x| !x.is_finite())
                .then_some(FailureKind::NonFinite)
        })
    }

    fn underflow_reason(&self, y: &[f64; M]) -> FailureKind {
        self.system.underflow_reason(&Self::state(y))
    }

    fn observed(&self, y: &[f64; M]) -> f64 {
        self.system.observed(&Self::state(y))
    }

    fn observed_rate(&self, y: &[f64; M], dy: &[f64; M]) -> f64 {
        self.system.observed_rate(&Self::state(y), &Self::state(dy))
    }
}

/// How a Lyapunov exponent is estimated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LyapunovSettings {
    /// The solver of the extended system (adaptive; its error control covers the
    /// separation as well as the state).
    pub solver: SolverSettings,
    /// The fraction of the run discarded at its start before measuring (the
    /// separation first turns into the most unstable direction). Default 0.25.
    pub transient_fraction: f64,
    /// Blocks of segments of the confidence interval (≥ 2). Default 8.
    pub blocks: usize,
}

impl Default for LyapunovSettings {
    fn default() -> Self {
        LyapunovSettings {
            solver: SolverSettings {
                rtol: 1e-8,
                atol: 1e-10,
                ..SolverSettings::default()
            },
            transient_fraction: 0.25,
            blocks: 8,
        }
    }
}

/// One segment of Benettin's method.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment<const N: usize> {
    /// Start t_k, s.
    pub start: f64,
    /// End t_k+1, s.
    pub end: f64,
    /// The state at the end.
    pub state: [f64; N],
    /// ln g_k: the logarithm of the separation's growth over the segment.
    pub log_growth: f64,
    /// The observed quantity x (λ for the DEA) at the start and end and at every
    /// turning point inside, in time order: its extremes over the segment.
    pub extremes: (f64, f64),
}

/// The segments of a run with its separation (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct TangentRun<const N: usize> {
    /// The initial state.
    pub initial: [f64; N],
    /// The segments reached, in time order.
    pub segments: Vec<Segment<N>>,
    /// How the run ended (a failure keeps the segments before it).
    pub termination: Termination<N>,
    /// Solver work over all segments (of the 2N-component system); for a run that
    /// carried the separation ([`carried_run`]), that run's steps and the evaluations
    /// its probes added.
    pub stats: SolverStats,
    /// Whether the separation was carried along one run ([`carried_run`]) rather
    /// than integrated segment by segment ([`tangent_run`]).
    pub carried: bool,
}

/// An estimate of the largest Lyapunov exponent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LyapunovEstimate {
    /// λ₁, 1/s.
    pub exponent: f64,
    /// Half-width of its 95 % confidence interval, 1/s.
    pub half_width: f64,
    /// The measurement window (t_start, t_end), s.
    pub window: (f64, f64),
    /// Segments measured.
    pub segments: usize,
}

impl LyapunovEstimate {
    /// λ₁ times the window's length: the number of e-foldings the separation grew
    /// (or shrank, negative) over the window.
    pub fn e_folds(&self) -> f64 {
        self.exponent * (self.window.1 - self.window.0)
    }
}

/// Largest state size N of [`tangent_run`].
pub const MAX_STATE: usize = 8;

/// Integrates `system` and its separation from y(0) = `y0` to `end` in segments of
/// length `segment` (the last one shorter if `segment` does not divide `end`),
/// renormalising the separation after each. N ≤ [`MAX_STATE`].
pub fn tangent_run<S: Linearised<N>, const N: usize>(
    system: &S,
    y0: [f64; N],
    end: f64,
    segment: f64,
    solver_settings: &SolverSettings,
) -> Result<TangentRun<N>> {
    let s = (system, y0, end, segment, solver_settings);
    match N {
        1 => sized::<S, N, 2>(s),
        2 => sized::<S, N, 4>(s),
        3 => sized::<S, N, 6>(s),
        4 => sized::<S, N, 8>(s),
        5 => sized::<S, N, 10>(s),
        6 => sized::<S, N, 12>(s),
        7 => sized::<S, N, 14>(s),
        8 => sized::<S, N, 16>(s),
        _ => Err(Error::out_of_range(
            "state size",
            N as f64,
            &format!("the tangent run supports 1 to {MAX_STATE} components"),
        )),
    }
}

/// [`tangent_run`] with the extended size M = 2N named.
fn sized<S: Linearised<N>, const N: usize, const M: usize>(
    (system, y0, end, segment, solver_settings): (&S, [f64; N], f64, f64, &SolverSettings),
) -> Result<TangentRun<N>> {
    tangent_run_sized::<S, N, M>(system, y0, end, segment, solver_settings)
}

fn tangent_run_sized<S: Linearised<N>, const N: usize, const M: usize>(
    system: &S,
    y0: [f64; N],
    end: f64,
    segment: f64,
    solver_settings: &SolverSettings,
) -> Result<TangentRun<N>> {
    require_positive("duration", end)?;
    require_positive("segment", segment)?;
    if !solver_settings.method.is_adaptive() {
        return Err(Error::invalid(
            "solver",
            solver_settings.method.name(),
            "the Lyapunov exponent needs an adaptive solver (dopri5 or dop853)",
        ));
    }
    if M != 2 * N {
        return Err(Error::invalid(
            "state size",
            &M.to_string(),
            &format!(
                "internal: the extended system must have 2N = {} components",
                2 * N
            ),
        ));
    }
    let ends = segment_ends(end, segment)?;
    let count = ends.len();
    let weights = system.separation_weights();
    let mut separation = initial_separation(&weights);
    let mut y = y0;
    let mut out = TangentRun {
        initial: y0,
        segments: Vec::with_capacity(count),
        termination: Termination::Completed,
        stats: SolverStats::default(),
        carried: false,
    };
    for k in 0..count {
        let start = if k == 0 { 0.0 } else { ends[k - 1] };
        let stop = ends[k];
        let length = stop - start;
        let ext = Variational::<S, N, M>::new(system, start, length).expect("M = 2N checked");
        let grid = OutputGrid {
            step: length,
            len: 2,
        };
        let sol = solver::solve(
            &ext,
            Variational::<S, N, M>::join(&y, &separation),
            length,
            grid,
            solver_settings,
        )?;
        out.stats.rhs_evaluations += sol.stats.rhs_evaluations;
        out.stats.accepted_steps += sol.stats.accepted_steps;
        out.stats.rejected_steps += sol.stats.rejected_steps;
        if let Termination::Failed(f) = sol.termination {
            out.termination = Termination::Failed(solver::Failure {
                kind: f.kind,
                time: start + f.time,
                state: Variational::<S, N, M>::state(&f.state),
            });
            break;
        }
        let last = sol
            .states
            .last()
            .expect("a completed run has its end state");
        let (state, sep) = (
            Variational::<S, N, M>::state(last),
            Variational::<S, N, M>::separation(last),
        );
        let norm = weighted_norm(&sep, &weights);
        if !(norm.is_finite() && norm > 0.0) {
            out.termination = Termination::Failed(solver::Failure {
                kind: FailureKind::NonFinite,
                time: stop,
                state,
            });
            break;
        }
        let x0 = system.observed(&y);
        let x1 = system.observed(&state);
        let extremes = sol
            .turning_points
            .iter()
            .map(|o: &Observation| o.value)
            .fold((x0.max(x1), x0.min(x1)), |(hi, lo), x| {
                (hi.max(x), lo.min(x))
            });
        out.segments.push(Segment {
            start,
            end: stop,
            state,
            log_growth: math::ln(norm),
            extremes,
        });
        separation = sep.map(|x| x / norm);
        y = state;
    }
    Ok(out)
}

/// The ends t₁ … t_K = `end` of Benettin's segments of length `segment` over
/// [0, `end`] (the last one shorter if `segment` does not divide `end`): t_k = k·τ.
///
/// Errors: `end` or `segment` not finite and > 0, or more than 1e7 segments.
pub fn segment_ends(end: f64, segment: f64) -> Result<Vec<f64>> {
    require_positive("duration", end)?;
    require_positive("segment", segment)?;
    let count = (end / segment - 1e-9).ceil().max(1.0);
    if count > 1e7 {
        return Err(Error::out_of_range(
            "segment",
            segment,
            &format!("gives {count:e} segments over {end} s, more than 1e7"),
        ));
    }
    let count = count as usize;
    Ok((1..=count)
        .map(|k| if k == count { end } else { k as f64 * segment })
        .collect())
}

/// The state and the separation at the end of a segment of a run that carries the
/// separation along ([`carried_run`]), rather than integrating it segment by
/// segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarriedSample<const N: usize> {
    /// t_k, s.
    pub time: f64,
    /// y(t_k).
    pub state: [f64; N],
    /// δy(t_k) / 2^`log2_scale`: the separation of the variational equation started
    /// from [`initial_separation`] at t = 0 and never renormalised (it is linear).
    pub separation: [f64; N],
    /// The separation's binary exponent left out of `separation`.
    pub log2_scale: i32,
}

/// A [`TangentRun`] from a separation carried along one run instead of integrated
/// segment by segment: the same segments, with ln g_k = ln‖δy(t_k)‖ − ln‖δy(t_k−1)‖
/// (Benettin's renormalisation only rescales a solution of a linear equation, so it
/// need not be done to measure the growth), and each segment's extremes of the
/// observed quantity from its ends and the run's `turning_points` inside it.
/// `samples` are at the segment ends of [`segment_ends`], in order; a non-finite or
/// zero separation ends the run there ([`FailureKind::NonFinite`]), as a missing
/// sample ends it at the last one reached (`failure`, the run's own).
pub fn carried_run<S: Linearised<N>, const N: usize>(
    system: &S,
    y0: [f64; N],
    samples: &[CarriedSample<N>],
    turning_points: &[Observation],
    failure: Option<solver::Failure<N>>,
    stats: SolverStats,
) -> TangentRun<N> {
    let weights = system.separation_weights();
    let mut out = TangentRun {
        initial: y0,
        segments: Vec::with_capacity(samples.len()),
        termination: Termination::Completed,
        stats,
        carried: true,
    };
    let (mut start, mut state, mut log_norm) = (0.0, y0, 0.0f64);
    let mut turning = turning_points.iter().peekable();
    for sample in samples {
        let norm = weighted_norm(&sample.separation, &weights);
        if !(norm.is_finite() && norm > 0.0) {
            out.termination = Termination::Failed(solver::Failure {
                kind: FailureKind::NonFinite,
                time: sample.time,
                state: sample.state,
            });
            return out;
        }
        let log = math::ln(norm) + f64::from(sample.log2_scale) * std::f64::consts::LN_2;
        let (x0, x1) = (system.observed(&state), system.observed(&sample.state));
        let mut extremes = (x0.max(x1), x0.min(x1));
        while let Some(o) = turning.next_if(|o| o.time <= sample.time) {
            if o.time > start {
                extremes = (extremes.0.max(o.value), extremes.1.min(o.value));
            }
        }
        out.segments.push(Segment {
            start,
            end: sample.time,
            state: sample.state,
            log_growth: log - log_norm,
            extremes,
        });
        (start, state, log_norm) = (sample.time, sample.state, log);
    }
    if let Some(f) = failure {
        out.termination = Termination::Failed(f);
    }
    out
}

/// Two-sided 97.5 % quantiles of Student's t for 1…30 degrees of freedom.
const T975: [f64; 30] = [
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
    2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
    2.052, 2.048, 2.045, 2.042,
];

/// λ₁ from the segments of a run ending at `end`, measured after the transient
/// fraction of `end`; `None` with fewer segments in the window than blocks.
pub fn estimate<const N: usize>(
    segments: &[Segment<N>],
    end: f64,
    settings: &LyapunovSettings,
) -> Option<LyapunovEstimate> {
    let from = settings.transient_fraction.clamp(0.0, 0.95) * end;
    let window: Vec<&Segment<N>> = segments
        .iter()
        .filter(|s| s.start >= from - 1e-12 * end)
        .collect();
    let blocks = settings.blocks.max(2);
    if window.len() < blocks {
        return None;
    }
    let exponent_of = |ss: &[&Segment<N>]| {
        let growth: f64 = ss.iter().map(|s| s.log_growth).sum();
        let time: f64 = ss.iter().map(|s| s.end - s.start).sum();
        growth / time
    };
    let exponent = exponent_of(&window);
    let per_block = window.len() / blocks;
    // Leading segments beyond a whole number of blocks are dropped from the blocks
    // (not from the estimate).
    let skip = window.len() - per_block * blocks;
    let values: Vec<f64> = window[skip..].chunks(per_block).map(exponent_of).collect();
    let mean = values.iter().sum::<f64>() / blocks as f64;
    let var = values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (blocks - 1) as f64;
    let t = T975[(blocks - 2).min(T975.len() - 1)];
    Some(LyapunovEstimate {
        exponent,
        half_width: t * (var / blocks as f64).sqrt(),
        window: (window[0].start, window[window.len() - 1].end),
        segments: window.len(),
    })
}

/// λ₁ of `system` from y(0) = `y0` over [0, `end`] with segments of length
/// `segment` (see the module documentation), with the tangent run it comes from;
/// `None` when the run failed or has fewer segments in its window than blocks.
pub fn largest_exponent<S: Linearised<N>, const N: usize>(
    system: &S,
    y0: [f64; N],
    end: f64,
    segment: f64,
    settings: &LyapunovSettings,
) -> Result<(Option<LyapunovEstimate>, TangentRun<N>)> {
    let run = tangent_run(system, y0, end, segment, &settings.solver)?;
    let reached = run.segments.last().map_or(0.0, |s| s.end);
    let est = match run.termination {
        Termination::Completed => estimate(&run.segments, reached, settings),
        Termination::Failed(_) => None,
    };
    Ok((est, run))
}
