//! Ordinary-differential-equation solvers for fixed-size states `[f64; N]`.
//!
//! Three explicit Runge–Kutta methods integrate y′ = f(t, y) from t = 0:
//!
//! - [`Method::Rk4`]: the classical fourth-order method with a fixed step Δt, the
//!   paper's solver (Section 2.2.1). Its global error is O(Δt⁴).
//! - [`Method::Dopri5`]: Dormand–Prince 5(4) with error control, Hairer's step-size
//!   controller (with Lund stabilisation) and Shampine's 4th-order dense output.
//! - [`Method::Dop853`]: Dormand–Prince 8(5,3) with its 7th-order dense output
//!   (Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed., §II.10; the DOP853 code).
//!
//! The adaptive methods accept a step when the scaled error
//! ‖err/(atol + rtol·max(|y₀|, |y₁|))‖₂/√N ≤ 1 and interpolate the solution onto a
//! uniform output grid. A system that knows the rounding of its right-hand side
//! ([`OdeSystem::rhs_rounding`]) floors each component's scale at the noise that
//! rounding puts into the estimate (a tolerance below it cannot be checked, and
//! chasing it only costs steps). All three never step across a non-smooth point of the
//! right-hand side ([`OdeSystem::next_breakpoint`]): they step exactly onto it and
//! restart the derivative there. A trial step whose stages leave the system's domain
//! ([`OdeSystem::check`], e.g. λ ≤ 0 or NaN) is rejected and retried with a step four
//! times smaller; if the step size then underflows, the run ends with the reason that
//! caused the rejections. These step rules — and the initial step and the error-based
//! step laws — are one module's, `control`, shared by every adaptive driver (the
//! pairs' and the Nyström pairs'). Everything is sequential and allocation-free per
//! step, so equal inputs give bit-identical outputs.
//!
//! Each evaluation of a DEA right-hand side waits on the one before (a ln, then exps,
//! then a division), so one run leaves most of the processor idle.
//! [`solve_marked_pair`] advances two independent DOP853 runs in lockstep, stage by
//! stage, and the processor overlaps their chains, with each run's arithmetic — and so
//! its bits — exactly those of the run alone. The studies keep four runs going per
//! thread this way, a lane taking the next case as soon as its own ends
//! ([`crate::run::simulate::simulate_each`]): 1.45× the throughput of one at a time on the
//! benchmark report's studies (`crates/deasim/benches/README.md`).
//!
//! [`nystrom`] adds Runge–Kutta–Nyström pairs (DPRKN6, DPRKN8, DPRKN12) for special
//! second-order systems q″ = f(t, q) whose acceleration does not depend on the velocity
//! — a library capability, not for the DEA models in λ (their accelerations all do);
//! the undamped elastic model becomes such a system in its constant-mass coordinate
//! ([`crate::physics::constant_mass`]).

// Index loops over stages and state components mirror the method tableaux.
#![allow(clippy::needless_range_loop, clippy::too_many_arguments)]

mod adaptive;
mod control;
mod dop853;
mod dopri5;
pub mod nystrom;
mod rk4;

use crate::base::error::{require_positive, Error, Result};
use crate::base::math;
use std::fmt;
use std::str::FromStr;

/// A system y′ = f(t, y) with a fixed-size state.
pub trait OdeSystem<const N: usize> {
    /// Identifies the smooth piece of a piecewise-smooth right-hand side.
    type Piece: Copy + PartialEq;

    /// The piece that the time `t` lies on (called with a time strictly inside a step).
    fn piece(&self, t: f64) -> Self::Piece;

    /// The first time after `t` at which f is not smooth in t, or +∞.
    fn next_breakpoint(&self, t: f64) -> f64;

    /// f(t, y), using the smooth formula of `piece`.
    fn rhs(&self, t: f64, y: &[f64; N], piece: Self::Piece) -> [f64; N];

    /// The part of f that depends on t alone (for the DEA models: the normalised
    /// drive w(t)), on `piece`. The adaptive solvers compute it for all stages of a
    /// step before the first stage, so that it runs alongside the chain of dependent
    /// stage evaluations instead of lengthening each of them. Default: 0 (unused).
    #[inline(always)]
    fn forcing(&self, _t: f64, _piece: Self::Piece) -> f64 {
        0.0
    }

    /// f(t, y) given `w` = [`OdeSystem::forcing`]`(t, piece)`; must equal
    /// [`OdeSystem::rhs`] bit for bit. Default: `rhs` (ignoring `w`).
    #[inline(always)]
    fn rhs_forced(&self, t: f64, y: &[f64; N], piece: Self::Piece, _w: f64) -> [f64; N] {
        self.rhs(t, y, piece)
    }

    /// `Some(reason)` when `y` is outside the domain where the system is defined.
    fn check(&self, y: &[f64; N]) -> Option<FailureKind>;

    /// The reason to report when the adaptive step size underflows at state `y`
    /// (a system may recognise the approach to a singularity of its own).
    fn underflow_reason(&self, _y: &[f64; N]) -> FailureKind {
        FailureKind::StepUnderflow
    }

    /// The observed scalar x(y) whose turning points (ẋ = 0) the solvers locate in
    /// every step (for the DEA models: the thickness stretch λ). Default: y₀.
    fn observed(&self, y: &[f64; N]) -> f64 {
        y[0]
    }

    /// ẋ at the state `y` whose derivative is `dy` = y′. Default: y′₀.
    fn observed_rate(&self, _y: &[f64; N], dy: &[f64; N]) -> f64 {
        dy[0]
    }

    /// δfᵢ ≥ 0: the size of the rounding error of one evaluation of each component of
    /// f at a state that is itself rounded (a lower bound is Σⱼ|∂fᵢ/∂yⱼ|·ε·|yⱼ|). The
    /// adaptive pairs never take a component's scale below the noise that rounding
    /// puts into its error estimate, κ·|h|·Σ|eₛ|·δfᵢ (κ = [`ROUNDING_MARGIN`], eₛ the
    /// pair's error weights): an estimate below that floor measures rounding, and
    /// asking it to be smaller only shrinks the step (the cost then goes as 1/atol).
    /// Default 0: the tolerances are taken as given.
    fn rhs_rounding(&self) -> [f64; N] {
        [0.0; N]
    }
}

/// A value of the observed quantity x ([`OdeSystem::observed`]) at a time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// t, s.
    pub time: f64,
    /// x(t).
    pub value: f64,
}

/// Why a run ended before its final time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum FailureKind {
    /// The state reached the lower edge of its domain (for the DEA: λ ≤ 0, the film
    /// collapsed through zero thickness, typically electromechanical pull-in).
    Collapsed,
    /// The state ran away past the upper edge of its domain.
    Diverged,
    /// The state became NaN or infinite.
    NonFinite,
    /// The adaptive step size fell below the resolution of the time variable.
    StepUnderflow,
    /// The step budget ([`SolverSettings::max_steps`]) was used up.
    TooManySteps,
    /// A fixed-step run became numerically unstable: its step does not resolve the
    /// fastest motion of the system (set by the caller, which knows the system's
    /// frequencies; the solver itself reports the domain edge it crossed).
    Unstable,
    /// The run was stopped from outside ([`crate::base::interrupt::request`]); what it
    /// computed is no result, and [`crate::run::simulate::simulate`] reports
    /// [`crate::Error::Interrupted`] instead.
    Interrupted,
}

impl FailureKind {
    /// The status word written to files (`collapsed`, `diverged`, …).
    pub fn name(self) -> &'static str {
        match self {
            FailureKind::Collapsed => "collapsed",
            FailureKind::Diverged => "diverged",
            FailureKind::NonFinite => "non_finite",
            FailureKind::StepUnderflow => "step_underflow",
            FailureKind::TooManySteps => "too_many_steps",
            FailureKind::Unstable => "unstable",
            FailureKind::Interrupted => "interrupted",
        }
    }
}

impl fmt::Display for FailureKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A run that stopped early: why, and the last admissible time and state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Failure<const N: usize> {
    /// The reason.
    pub kind: FailureKind,
    /// The last time at which the state was admissible, s.
    pub time: f64,
    /// The last admissible state.
    pub state: [f64; N],
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Termination<const N: usize> {
    /// The final time was reached.
    Completed,
    /// The run stopped early; outputs up to `time` are kept.
    Failed(Failure<N>),
}

/// The integration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Method {
    /// Classical fixed-step RK4 (the paper's solver).
    Rk4,
    /// Adaptive Dormand–Prince 5(4).
    Dopri5,
    /// Adaptive Dormand–Prince 8(5,3).
    Dop853,
    /// Adaptive Runge–Kutta–Nyström 12(10) of Dormand, El-Mikkawy & Prince
    /// ([`nystrom`]), for the undamped elastic equi-biaxial film only, integrated in
    /// its constant-mass coordinate ξ ([`crate::physics::constant_mass`]), where the
    /// acceleration does not depend on the velocity; rtol then applies to ξ
    /// (≈ λ^(−1/2)) and ξ̇, and atol, which is λ's and λ̇'s, is carried over to them
    /// ([`crate::physics::constant_mass::NystromForm::absolute_tolerance_scale`]).
    /// [`solve_marked`] refuses it (a general system is not special);
    /// [`crate::run::simulate`] runs it.
    Dprkn12,
    /// The method chosen for the problem: for a case ([`crate::run::case::Case::method`])
    /// [`Method::Dprkn12`] where the case allows it (an undamped elastic equi-biaxial
    /// film behind an ideal source) and [`Method::Dop853`] otherwise; for a general
    /// first-order system ([`solve_marked`]) [`Method::Dop853`]. The tolerances are
    /// applied as given to whichever method runs (DPRKN12 is the more accurate at
    /// the same rtol; the benchmark report, `crates/deasim/benches/README.md`).
    Auto,
}

impl Method {
    /// The methods for any first-order system ([`solve_marked`]); [`Method::Dprkn12`]
    /// is not among them.
    pub const ALL: [Method; 3] = [Method::Rk4, Method::Dopri5, Method::Dop853];

    /// The name used on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            Method::Rk4 => "rk4",
            Method::Dopri5 => "dopri5",
            Method::Dop853 => "dop853",
            Method::Dprkn12 => "dprkn12",
            Method::Auto => "auto",
        }
    }

    /// The method that runs for a general first-order system ([`solve_marked`]):
    /// [`Method::Auto`] is [`Method::Dop853`], any other method itself.
    pub fn for_first_order(self) -> Method {
        match self {
            Method::Auto => Method::Dop853,
            m => m,
        }
    }

    /// Whether the method controls its error (and uses rtol/atol, not dt).
    pub fn is_adaptive(self) -> bool {
        self != Method::Rk4
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        let lower = s.trim().to_ascii_lowercase();
        if lower == "dprkn12" {
            return Ok(Method::Dprkn12);
        }
        if lower == "auto" {
            return Ok(Method::Auto);
        }
        if lower.starts_with("dprkn") {
            return Err(Error::invalid(
                "solver",
                s,
                "use dprkn12: it is the Runge–Kutta–Nyström pair offered for the DEA model (in the film's constant-mass coordinate; in λ every deasim model's acceleration depends on λ̇); dprkn6 and dprkn8 are library solvers (deasim::numerics::solver::nystrom)",
            ));
        }
        Method::ALL
            .into_iter()
            .find(|m| m.name() == lower)
            .ok_or_else(|| {
                Error::invalid(
                    "solver",
                    s,
                    "expected one of auto, rk4, dopri5, dop853, dprkn12",
                )
            })
    }
}

/// κ: how many times the rounding noise an error estimate carries is the floor of its
/// scale ([`OdeSystem::rhs_rounding`],
/// [`nystrom::SecondOrderSystem::acceleration_rounding`]). Measured on a noise-bound
/// run (a 4.4 kHz ring driven at 0.2 Hz, DPRKN12 at atol 1e-12): the estimates of q′ were
/// 0.10, 0.70 and 2.0 times h·Σ|b′ᵢ − b̂′ᵢ|·δf at their median, 99th and 99.9th
/// percentiles, so with κ = 4 fewer than one step in a thousand is rejected by noise
/// (the other rejections are the truncation error's). DOPRI5 and DOP853 take the same
/// margin over their own Σ|eₛ|.
pub const ROUNDING_MARGIN: f64 = 4.0;

/// Largest accepted relative tolerance.
pub const MAX_RTOL: f64 = 1e-2;
/// Largest accepted absolute tolerance.
pub const MAX_ATOL: f64 = 1e-3;
/// Most output points of one run (2·10⁷ ≈ 1.3 GB of trajectory.csv).
pub const MAX_OUTPUT_POINTS: f64 = 2e7;

/// Solver choice and settings.
///
/// The default is DOP853 with rtol = 1e-11, atol = 1e-13: over 0.5 s it keeps
/// |λ − λ_ref| below 1e-6 for every case tested, including the `released` film whose
/// |dλ/dt| reaches ~2,500 /s (fixed-step RK4 at Δt = 1e-5 s is only ~6e-4 accurate
/// there).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings {
    /// The method.
    pub method: Method,
    /// Fixed step Δt of RK4, s (ignored by the adaptive methods).
    pub dt: f64,
    /// Relative tolerance of the adaptive methods.
    pub rtol: f64,
    /// Absolute tolerance of the adaptive methods.
    pub atol: f64,
    /// Largest number of steps (accepted and rejected) before giving up.
    pub max_steps: u64,
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings {
            method: Method::Dop853,
            dt: 1e-5,
            rtol: 1e-11,
            atol: 1e-13,
            max_steps: 100_000_000,
        }
    }
}

impl SolverSettings {
    /// The paper's solver: RK4 with Δt = 1e-5 s.
    pub fn paper_rk4() -> Self {
        SolverSettings {
            method: Method::Rk4,
            ..Default::default()
        }
    }

    /// Checks dt > 0, 0 < rtol ≤ [`MAX_RTOL`], 0 < atol ≤ [`MAX_ATOL`]: looser
    /// tolerances do not control the error of a state of order 0.1–2 at all.
    pub fn validate(&self) -> Result<()> {
        require_positive("dt", self.dt)?;
        require_positive("atol", self.atol)?;
        if self.atol > MAX_ATOL {
            return Err(Error::out_of_range(
                "atol",
                self.atol,
                &format!("must be in (0, {MAX_ATOL:e}]: a larger absolute tolerance leaves λ (of order 0.1–2) uncontrolled"),
            ));
        }
        if !(self.rtol.is_finite() && self.rtol > 0.0 && self.rtol <= MAX_RTOL) {
            return Err(Error::out_of_range(
                "rtol",
                self.rtol,
                &format!("must be in (0, {MAX_RTOL:e}]"),
            ));
        }
        if self.method.is_adaptive() && self.rtol < 10.0 * f64::EPSILON {
            return Err(Error::out_of_range(
                "rtol",
                self.rtol,
                "must be at least 1e-14 (ten times machine epsilon)",
            ));
        }
        if self.max_steps == 0 {
            return Err(Error::out_of_range("max_steps", 0.0, "must be at least 1"));
        }
        Ok(())
    }
}

/// `x` > 0 rounded up to `digits` significant digits (1.00000005e-4 → 1.01e-4).
fn round_up(x: f64, digits: i32) -> f64 {
    let unit = 10f64.powi(math::log10(x).floor() as i32 - digits + 1);
    let up = (x / unit).ceil() * unit;
    // The product can round below x: one unit more then.
    if up < x {
        up + unit
    } else {
        up
    }
}

/// A uniform output grid tₖ = k·step, k = 0, 1, …, len − 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputGrid {
    /// Spacing, s.
    pub step: f64,
    /// Number of points (≥ 1).
    pub len: usize,
}

impl OutputGrid {
    /// The grid of all k·step ≤ `end` (with a relative slack of 1e-9 step for
    /// rounding).
    pub fn covering(end: f64, step: f64) -> Result<Self> {
        require_positive("output_step", step)?;
        require_positive("duration", end)?;
        let n = (end / step + 1e-9).floor();
        if n + 1.0 > MAX_OUTPUT_POINTS {
            return Err(Error::out_of_range(
                "output_step",
                step,
                &format!(
                    "gives {:.3e} output points over {} s, more than the limit {MAX_OUTPUT_POINTS:e} (about 230 bytes each in trajectory.csv): use a larger output_step (≥ {:.3e} s) or a shorter duration",
                    n + 1.0,
                    crate::base::error::number(end),
                    // Rounded up (3 digits), so that the step suggested is one that
                    // passes, never the one refused.
                    round_up(end / (MAX_OUTPUT_POINTS - 1.0), 3)
                ),
            ));
        }
        Ok(OutputGrid {
            step,
            len: n as usize + 1,
        })
    }

    /// Time of point k.
    #[inline]
    pub fn time(&self, k: usize) -> f64 {
        k as f64 * self.step
    }
}

/// Work counters of a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SolverStats {
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Accepted steps.
    pub accepted_steps: u64,
    /// Rejected steps (error too large or state outside the domain).
    pub rejected_steps: u64,
}

/// The result of [`solve`]: the solution on the output grid, up to where it ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution<const N: usize> {
    /// Output times, s (a prefix of the grid when the run failed).
    pub times: Vec<f64>,
    /// States at `times`.
    pub states: Vec<[f64; N]>,
    /// How the run ended.
    pub termination: Termination<N>,
    /// Work counters.
    pub stats: SolverStats,
    /// Every turning point (ẋ = 0) of the observed quantity x in (0, end of run],
    /// located on the method's own interpolant (DOP853: 7th order, DOPRI5: 4th,
    /// RK4: cubic Hermite of each step), in time order. They do not depend on the
    /// output grid.
    pub turning_points: Vec<Observation>,
    /// x at the requested mark times ([`solve_marked`]) reached by the run, in
    /// time order, from the same interpolant.
    pub marks: Vec<Observation>,
}

/// Integrates `system` from y(0) = `y0` to t = `end`, reporting on `grid`.
///
/// For [`Method::Rk4`] the grid step must be a whole multiple of Δt (checked here).
pub fn solve<S: OdeSystem<N>, const N: usize>(
    system: &S,
    y0: [f64; N],
    end: f64,
    grid: OutputGrid,
    settings: &SolverSettings,
) -> Result<Solution<N>> {
    solve_marked(system, y0, end, grid, settings, &[])
}

/// [`solve`], also recording the observed x at the `marks` (times in [0, end], in
/// any order) from the method's interpolant, for quantities that must not depend
/// on the output grid (the bounds of the indicators' windows).
pub fn solve_marked<S: OdeSystem<N>, const N: usize>(
    system: &S,
    y0: [f64; N],
    end: f64,
    grid: OutputGrid,
    settings: &SolverSettings,
    marks: &[f64],
) -> Result<Solution<N>> {
    settings.validate()?;
    require_positive("duration", end)?;
    let marks = Marks::new(sorted_marks(marks, end));
    finished(match settings.method {
        Method::Rk4 => rk4::integrate(system, y0, end, grid, settings, marks)?,
        Method::Dopri5 => {
            adaptive::integrate::<dopri5::Dopri5<N>, S, N>(system, y0, end, grid, settings, marks)
        }
        Method::Dop853 | Method::Auto => {
            adaptive::integrate::<dop853::Dop853<N>, S, N>(system, y0, end, grid, settings, marks)
        }
        Method::Dprkn12 => {
            return Err(Error::invalid(
                "solver",
                "dprkn12",
                "integrates only the undamped elastic film, in its constant-mass coordinate (deasim::physics::constant_mass, which deasim::run::simulate uses); a general first-order system needs rk4, dopri5 or dop853",
            ))
        }
    })
}

/// [`solve_marked`] for two independent runs of one system type on one thread: with
/// [`Method::Dop853`] in both, their trial steps advance in lockstep, stage by stage,
/// so that the processor overlaps the two chains of dependent evaluations (each
/// evaluation waits on the previous one's ln and exp; two independent chains fill
/// the pipeline). Each run's arithmetic is exactly that of [`solve_marked`]: the
/// results are bit for bit the same as two separate calls, only sooner.
pub fn solve_marked_pair<S: OdeSystem<N>, const N: usize>(
    a: (&S, [f64; N], f64, OutputGrid, &SolverSettings, &[f64]),
    b: (&S, [f64; N], f64, OutputGrid, &SolverSettings, &[f64]),
) -> [Result<Solution<N>>; 2] {
    let both_dop853 = a.4.method.for_first_order() == Method::Dop853
        && b.4.method.for_first_order() == Method::Dop853;
    let prepare = |p: &(&S, [f64; N], f64, OutputGrid, &SolverSettings, &[f64])| -> Result<Marks> {
        p.4.validate()?;
        require_positive("duration", p.2)?;
        Ok(Marks::new(sorted_marks(p.5, p.2)))
    };
    match (both_dop853, prepare(&a), prepare(&b)) {
        (true, Ok(ma), Ok(mb)) => {
            let mut problems = [
                Some((0usize, a.0, a.1, a.2, a.3, a.4, ma)),
                Some((1, b.0, b.1, b.2, b.3, b.4, mb)),
            ]
            .into_iter()
            .flatten();
            let mut out = [None, None];
            adaptive::integrate_stream::<dop853::Dop853<N>, S, usize, N>(
                || problems.next(),
                |k, sol| out[k] = Some(sol),
            );
            out.map(|s| finished(s.expect("both runs end")))
        }
        _ => [
            solve_marked(a.0, a.1, a.2, a.3, a.4, a.5),
            solve_marked(b.0, b.1, b.2, b.3, b.4, b.5),
        ],
    }
}

/// A run for [`solve_stream`]: the arguments of [`solve_marked`] with a caller's tag.
pub(crate) type StreamProblem<'a, S, T, const N: usize> = (
    T,
    &'a S,
    [f64; N],
    f64,
    OutputGrid,
    &'a SolverSettings,
    &'a [f64],
);

/// [`solve_marked`] for every run `next` hands out, four at a time in lockstep on this
/// thread with DOP853 (a lane takes the next run as soon as its own ends); runs with
/// another method run alone. `done` receives each result with its tag.
pub(crate) fn solve_stream<'a, S: OdeSystem<N> + 'a, T, const N: usize>(
    mut next: impl FnMut() -> Option<StreamProblem<'a, S, T, N>>,
    done: impl Fn(T, Result<Solution<N>>),
) {
    adaptive::integrate_stream::<dop853::Dop853<N>, S, T, N>(
        || loop {
            let (tag, sys, y0, end, grid, settings, marks) = next()?;
            let checked = if settings.method.for_first_order() == Method::Dop853 {
                settings
                    .validate()
                    .and_then(|_| require_positive("duration", end))
            } else {
                Err(Error::invalid(
                    "solver",
                    settings.method.name(),
                    "not dop853",
                ))
            };
            match checked {
                Ok(_) => {
                    let marks = Marks::new(sorted_marks(marks, end));
                    return Some((tag, sys, y0, end, grid, settings, marks));
                }
                // Alone, with solve_marked's own result (its error, or another method).
                Err(_) => done(tag, solve_marked(sys, y0, end, grid, settings, marks)),
            }
        },
        |tag, sol| done(tag, finished(sol)),
    );
}

/// A run's solution, or [`Error::Interrupted`] when it was stopped from outside
/// ([`crate::base::interrupt`]): an interrupted run is no result, so no caller can mistake
/// it for a failure of the system.
pub(crate) fn finished<const N: usize>(sol: Solution<N>) -> Result<Solution<N>> {
    if sol.termination.is_interrupted() {
        Err(Error::Interrupted)
    } else {
        Ok(sol)
    }
}

impl<const N: usize> Termination<N> {
    /// Whether the run was stopped from outside ([`FailureKind::Interrupted`]).
    pub fn is_interrupted(&self) -> bool {
        matches!(self, Termination::Failed(f) if f.kind == FailureKind::Interrupted)
    }
}

/// The mark times in [0, end], sorted, without repeats.
fn sorted_marks(marks: &[f64], end: f64) -> Vec<f64> {
    let mut marks: Vec<f64> = marks
        .iter()
        .copied()
        .filter(|m| m.is_finite() && (0.0..=end).contains(m))
        .collect();
    marks.sort_by(f64::total_cmp);
    marks.dedup();
    marks
}

/// The mark times still to be recorded, and the observations made.
pub(crate) struct Marks {
    times: Vec<f64>,
    next: usize,
    seen: Vec<Observation>,
}

impl Marks {
    fn new(times: Vec<f64>) -> Self {
        Marks {
            times,
            next: 0,
            seen: Vec::new(),
        }
    }

    /// Records every mark in [t, t_end] of a step from t of length h with `x(θ)`,
    /// θ = (τ − t)/h clamped to [0, 1].
    pub(crate) fn record(&mut self, t: f64, t_end: f64, h: f64, mut x: impl FnMut(f64) -> f64) {
        while let Some(&tm) = self.times.get(self.next) {
            if tm > t_end {
                break;
            }
            let theta = ((tm - t) / h).clamp(0.0, 1.0);
            self.seen.push(Observation {
                time: tm,
                value: x(theta),
            });
            self.next += 1;
        }
    }

    /// Whether a mark falls at or before `t_end` and needs recording.
    pub(crate) fn pending_until(&self, t_end: f64) -> bool {
        self.times.get(self.next).is_some_and(|&tm| tm <= t_end)
    }
}

/// The probes θ ∈ [0, 1] that bracket the turning points of x in a step, as
/// predicted by the cubic Hermite p of x through (x₀, m₀ = hẋ₀) and (x₁, m₁ = hẋ₁):
/// 0, the midpoints between consecutive roots of p′ in (0, 1), and 1. Empty when
/// p′ has no root inside and ẋ keeps its sign (no turning point in the step).
pub(crate) fn turning_probes(x0: f64, m0: f64, x1: f64, m1: f64) -> ([f64; 5], usize) {
    let mut out = [0.0; 5];
    // p′(θ) = m₀ + 2Bθ + 3Cθ².
    let b = 3.0 * (x1 - x0) - 2.0 * m0 - m1;
    let c = 2.0 * (x0 - x1) + m0 + m1;
    let (qa, qb, qc) = (3.0 * c, 2.0 * b, m0);
    let mut roots = [f64::NAN; 2];
    if qa.abs() <= 1e-14 * (qb.abs() + qc.abs()) {
        if qb != 0.0 {
            roots[0] = -qc / qb;
        }
    } else {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc >= 0.0 {
            let q = -0.5 * (qb + qb.signum() * disc.sqrt());
            roots[0] = q / qa;
            if q != 0.0 {
                roots[1] = qc / q;
            }
        }
    }
    // The roots inside (0, 1), ascending, without allocating (this runs every step).
    let mut inside = [f64::NAN; 2];
    let mut count = 0;
    for r in roots {
        if r > 0.0 && r < 1.0 {
            inside[count] = r;
            count += 1;
        }
    }
    if count == 2 && inside[1] < inside[0] {
        inside.swap(0, 1);
    }
    let sign_change = m0 * m1 < 0.0;
    if count == 0 && !sign_change {
        return (out, 0);
    }
    let mut n = 0;
    out[n] = 0.0;
    n += 1;
    let mut prev = 0.0;
    for r in inside[..count].iter().copied().chain(std::iter::once(1.0)) {
        out[n] = 0.5 * (prev + r);
        n += 1;
        prev = r;
    }
    out[n] = 1.0;
    (out, n + 1)
}

/// Locates the turning points of x in the step [t, t + h] between the `probes`
/// (from [`turning_probes`]) on the interpolant (`state(θ)`, `rate(θ)` = dy/dt),
/// by the Illinois method on ẋ(θ) = 0 in every bracket where ẋ changes sign, and
/// appends them to `out`. Returns the reason when the interpolant leaves the
/// system's domain at a turning point (e.g. λ ≤ 0 between two admissible steps).
pub(crate) fn locate_turning_points<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    t: f64,
    h: f64,
    probes: &[f64],
    (v0, v1): (f64, f64),
    state: impl Fn(f64) -> [f64; N],
    rate: impl Fn(f64) -> [f64; N],
    out: &mut Vec<Observation>,
) -> Option<FailureKind> {
    let g = |th: f64| sys.observed_rate(&state(th), &rate(th));
    let last = probes.len() - 1;
    let mut ga = v0;
    for k in 0..last {
        let (a, b) = (probes[k], probes[k + 1]);
        let gb = if k + 1 == last { v1 } else { g(b) };
        if ga * gb < 0.0 {
            let th = illinois(&g, a, b, ga, gb);
            let y = state(th);
            if let Some(kind) = sys.check(&y) {
                return Some(kind);
            }
            out.push(Observation {
                time: t + th * h,
                value: sys.observed(&y),
            });
        } else if gb == 0.0 && k + 1 < last {
            let y = state(b);
            if let Some(kind) = sys.check(&y) {
                return Some(kind);
            }
            out.push(Observation {
                time: t + b * h,
                value: sys.observed(&y),
            });
        }
        ga = gb;
    }
    None
}

/// A root of g in [a, b] with g(a) = ga, g(b) = gb of opposite signs, by the
/// Illinois variant of regula falsi (the end kept twice in a row has its value
/// halved), until the estimate moves by at most 2ε or the bracket is that small.
pub(crate) fn illinois(
    g: &impl Fn(f64) -> f64,
    mut a: f64,
    mut b: f64,
    mut ga: f64,
    mut gb: f64,
) -> f64 {
    let mut kept = 0i8; // −1: a was kept by the last iteration, +1: b
    let mut best = if ga.abs() < gb.abs() { a } else { b };
    let mut previous = f64::NAN;
    for _ in 0..100 {
        let mut c = (a * gb - b * ga) / (gb - ga);
        if !(c > a && c < b) {
            c = 0.5 * (a + b);
        }
        let gc = g(c);
        best = c;
        if gc == 0.0 || (c - previous).abs() <= 2.0 * f64::EPSILON || b - a <= 4.0 * f64::EPSILON {
            break;
        }
        previous = c;
        if gc * ga < 0.0 {
            b = c;
            gb = gc;
            if kept == -1 {
                ga *= 0.5;
            }
            kept = -1;
        } else {
            a = c;
            ga = gc;
            if kept == 1 {
                gb *= 0.5;
            }
            kept = 1;
        }
    }
    best
}

/// Collects outputs and knows the next grid time.
pub(crate) struct Recorder<const N: usize> {
    grid: OutputGrid,
    next: usize,
    times: Vec<f64>,
    states: Vec<[f64; N]>,
}

impl<const N: usize> Recorder<N> {
    pub(crate) fn new(grid: OutputGrid) -> Self {
        Recorder {
            grid,
            next: 0,
            times: Vec::with_capacity(grid.len),
            states: Vec::with_capacity(grid.len),
        }
    }

    /// The next grid time not yet recorded, if any.
    #[inline]
    pub(crate) fn pending(&self) -> Option<f64> {
        (self.next < self.grid.len).then(|| self.grid.time(self.next))
    }

    /// Tolerance under which a grid time counts as equal to a step end.
    #[inline]
    pub(crate) fn slack(&self) -> f64 {
        1e-9 * self.grid.step
    }

    #[inline]
    pub(crate) fn push(&mut self, y: [f64; N]) {
        self.times.push(self.grid.time(self.next));
        self.states.push(y);
        self.next += 1;
    }

    pub(crate) fn finish(
        self,
        termination: Termination<N>,
        stats: SolverStats,
        turning_points: Vec<Observation>,
        marks: Marks,
    ) -> Solution<N> {
        Solution {
            times: self.times,
            states: self.states,
            termination,
            stats,
            turning_points,
            marks: marks.seen,
        }
    }
}

/// y + h·Σ aⱼkⱼ over the first `stages` stages (zero coefficients skipped).
#[inline(always)]
pub(crate) fn combine<const N: usize, const S: usize>(
    y: &[f64; N],
    h: f64,
    a: &[f64],
    k: &[[f64; N]; S],
) -> [f64; N] {
    let mut out = *y;
    for (j, &aj) in a.iter().enumerate() {
        if aj != 0.0 {
            for i in 0..N {
                out[i] += h * aj * k[j][i];
            }
        }
    }
    out
}

#[cfg(any(test, feature = "test-utils"))]
pub mod test_systems;
