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
//! uniform output grid. All three never step across a non-smooth point of the
//! right-hand side ([`OdeSystem::next_breakpoint`]): they step exactly onto it and
//! restart the derivative there. A trial step whose stages leave the system's domain
//! ([`OdeSystem::check`], e.g. λ ≤ 0 or NaN) is rejected and retried with a step four
//! times smaller; if the step size then underflows, the run ends with the reason that
//! caused the rejections. Everything is sequential and allocation-free per step, so
//! equal inputs give bit-identical outputs.

// Index loops over stages and state components mirror the method tableaux.
#![allow(clippy::needless_range_loop, clippy::too_many_arguments)]

mod adaptive;
mod dop853;
mod dopri5;
mod rk4;

use crate::error::{require_positive, Error, Result};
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

    /// `Some(reason)` when `y` is outside the domain where the system is defined.
    fn check(&self, y: &[f64; N]) -> Option<FailureKind>;

    /// The reason to report when the adaptive step size underflows at state `y`
    /// (a system may recognise the approach to a singularity of its own).
    fn underflow_reason(&self, _y: &[f64; N]) -> FailureKind {
        FailureKind::StepUnderflow
    }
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
}

impl Method {
    /// All methods.
    pub const ALL: [Method; 3] = [Method::Rk4, Method::Dopri5, Method::Dop853];

    /// The name used on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            Method::Rk4 => "rk4",
            Method::Dopri5 => "dopri5",
            Method::Dop853 => "dop853",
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
        Method::ALL
            .into_iter()
            .find(|m| m.name() == lower)
            .ok_or_else(|| Error::invalid("solver", s, "expected one of rk4, dopri5, dop853"))
    }
}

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

    /// Checks dt > 0 and 0 < rtol < 1, atol > 0.
    pub fn validate(&self) -> Result<()> {
        require_positive("dt", self.dt)?;
        require_positive("atol", self.atol)?;
        if !(self.rtol.is_finite() && self.rtol > 0.0 && self.rtol < 1.0) {
            return Err(Error::out_of_range("rtol", self.rtol, "must be in (0, 1)"));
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
        if n > 1e9 {
            return Err(Error::out_of_range(
                "output_step",
                step,
                "too small for the duration: more than 1e9 output points",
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
    settings.validate()?;
    require_positive("duration", end)?;
    Ok(match settings.method {
        Method::Rk4 => rk4::integrate(system, y0, end, grid, settings)?,
        Method::Dopri5 => {
            adaptive::integrate::<dopri5::Dopri5<N>, S, N>(system, y0, end, grid, settings)
        }
        Method::Dop853 => {
            adaptive::integrate::<dop853::Dop853<N>, S, N>(system, y0, end, grid, settings)
        }
    })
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

    pub(crate) fn finish(self, termination: Termination<N>, stats: SolverStats) -> Solution<N> {
        Solution {
            times: self.times,
            states: self.states,
            termination,
            stats,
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

#[cfg(test)]
pub(crate) mod test_systems;
