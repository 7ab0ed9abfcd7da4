//! Runge–Kutta–Nyström solvers for special second-order systems q″ = f(t, q).
//!
//! The acceleration may depend on time and position but **not on the velocity**. For
//! such systems an s-stage RKN pair advances (q₀, q₀′) at t₀ by a step h with
//!
//! - kᵢ = f(t₀ + cᵢh, q₀ + cᵢh q₀′ + h² Σⱼ aᵢⱼ kⱼ), i = 1…s (explicit: j < i),
//! - q₁ = q₀ + h q₀′ + h² Σᵢ bᵢ kᵢ,
//! - q₁′ = q₀′ + h Σᵢ b′ᵢ kᵢ,
//!
//! and a second, embedded set of weights (b̂, b̂′) of lower order gives the error
//! estimate eq = h² Σ (bᵢ − b̂ᵢ) kᵢ, ev = h Σ (b′ᵢ − b̂′ᵢ) kᵢ. Three pairs of Dormand,
//! El-Mikkawy and Prince are implemented ([`NystromMethod`]):
//!
//! | method | orders | stages | evaluations a step | dense output |
//! | --- | --- | --- | --- | --- |
//! | DPRKN6 = RKN6(4)6FD (Comput. Math. Appl. 13 (1987) 937) | 6 (4) | 6, FSAL | 5 | its own: q order 6, q′ order 5 |
//! | DPRKN8 = RKN8(6)9FM (IMA J. Numer. Anal. 7 (1987) 423; corr. 11 (1991) 297) | 8 (6) | 9, FSAL | 8 | quintic Hermite |
//! | DPRKN12 = RKN12(10)17M (same paper) | 12 (10) | 17 | 17 | quintic Hermite |
//!
//! The coefficients are generated (`tableaux.rs`) from exact rationals that a script
//! checks against every order condition (`crates/deasim/tests/data/nystrom/`): DPRKN6
//! and DPRKN8 satisfy them exactly, DPRKN12's published rationals to within 2·10⁻⁵³.
//!
//! **Step-size control.** A step is accepted when the scaled RMS norm over the 2N
//! components of (eq, ev), each divided by atol + rtol·max(|y₀|, |y₁|) (y = q or q′),
//! is at most 1 — the norm of the first-order solvers — with one floor: a system that
//! knows the rounding error δf of one evaluation of its acceleration
//! ([`SecondOrderSystem::acceleration_rounding`]) never has its components' scales
//! taken below the noise that rounding puts into the estimates themselves,
//! κ·h²·Σ|bᵢ − b̂ᵢ|·δf for q and κ·h·Σ|b′ᵢ − b̂′ᵢ|·δf for q′ (κ = [`super::ROUNDING_MARGIN`]).
//! Below that floor an estimate measures rounding, not the step's truncation error,
//! and asking it to be smaller only shrinks the step until h·δf falls below atol: the
//! cost goes as 1/atol and the extra steps add rounding of their own. The next step is
//! h·clamp(0.9·err^(−1/(p̂+1)), 0.2, 5) with p̂ the embedded order; after a rejection the
//! step may not grow. A stage outside the system's domain
//! ([`SecondOrderSystem::check`], or NaN) rejects the step and retries it four times
//! smaller; a step size that underflows ends the run with that reason. The initial
//! step is Hairer's guess for the equivalent first-order system. A fixed-step mode
//! ([`NystromSettings::fixed_step`]) takes ⌈end/Δt⌉ equal steps.
//!
//! **Dense output** onto the [`OutputGrid`] ([`DenseOutput`]): DPRKN6 uses its continuous
//! extension q(t₀ + θh) = q₀ + θh (q₀′ + θh Σ bᵢ(θ) kᵢ) (local error O(h⁷)) and its
//! derivative (O(h⁶)). DPRKN8 and DPRKN12 have no published extension: by default each
//! output time inside a step gets a fresh step of the method from the step's start
//! (full order, s − 1 evaluations a point); the free alternative, the quintic Hermite
//! interpolant of (q, q′, q″) at both ends of the step, is only O(h⁶) in q and O(h⁵) in
//! q′ locally — at DPRKN12's large steps (h ≈ 0.7 for the unit oscillator at rtol
//! 1e-10) its error is ~1e-4 where the steps' ends are good to 1e-13. A system that
//! knows q‴ and q⁗ ([`SecondOrderSystem::jerk_and_snap`]) gets the free degree-9 Hermite
//! interpolant of (q, q′, q″, q‴, q⁗) at both ends ([`DenseOutput::Hermite`]): local error
//! O(h¹⁰) in q, O(h⁹) in q′ (observed 9.7 and 8.7 on the oscillator), 1.7e-8 at four
//! DPRKN12 steps per period where the quintic one is off by 2e-4. With the end
//! conditions scaled to θ ∈ [0, 1] (dₖ = hᵏq⁽ᵏ⁾), its coefficients are c₀…c₄ = d₀ₖ/k!
//! and c₅…c₉ = M⁻¹r, Mₖⱼ = (j + 5)!/(j + 5 − k)!, r the end conditions at θ = 1 less
//! what c₀…c₄ contribute.
//!
//! **Not for the DEA models in λ.** An RKN method applied to an acceleration that
//! depends on q′ is simply wrong (the stages never see the velocity). Every DEA model of
//! this crate has such a term in λ: Eq. (19)'s (3/2)λ̇²/(λ(1 + 2Aλ³)) from the
//! stretch-dependent mass, and damping and viscoelasticity add more. The undamped
//! elastic model has none in its constant-mass coordinate ξ = λₚ − ½∫√(λ⁻³ + 2A) dλ
//! ([`crate::physics::constant_mass`]), where DPRKN12 needs 0.34–0.47 of DOP853's evaluations at
//! equal error (tested); these solvers are otherwise a library capability for special
//! systems (celestial mechanics, undamped oscillators, wave equations after
//! discretisation in space), not a replacement for [`crate::numerics::solver::solve`].
//!
//! Everything is sequential and allocation-free per step (outputs aside); the library
//! never prints.

#[rustfmt::skip]
mod tableaux;

use super::adaptive::abs_sum;
use super::control::{self, Controller, StepLaw};
use super::{
    Failure, FailureKind, Observation, OutputGrid, SolverStats, Termination, MAX_RTOL,
    ROUNDING_MARGIN,
};
use crate::base::error::{require_positive, Error, Result};
use std::fmt;
use std::str::FromStr;

/// A special second-order system q″ = f(t, q) with a fixed-size position.
pub trait SecondOrderSystem<const N: usize> {
    /// The leading components of q that the solver controls (default: all N). The
    /// others are *passengers* carried along the same steps, such as the separation
    /// of a variational equation: the error estimate, the initial step and the checks
    /// for non-finite values see only the controlled components, so a passenger never
    /// changes a step (a run with passengers takes the steps of the run without them
    /// and gives its controlled components to the bit, if the system computes them
    /// alike). Passengers are interpolated as without [`DenseOutput::Hermite`] unless
    /// [`SecondOrderSystem::jerk_and_snap`] gives them finite values; use probes
    /// ([`solve_second_order_probed`]) for their values at the method's full order.
    /// Passengers must be a linear equation's (a separation): the solver rescales them
    /// together by exact powers of two to keep them in range
    /// ([`SecondOrderSolution::passenger_log2_scale`]).
    const CONTROLLED: usize = N;

    /// The acceleration f(t, q) (it may not depend on the velocity).
    fn acceleration(&self, t: f64, q: &[f64; N]) -> [f64; N];

    /// `Some(reason)` when the position `q` is outside the domain where the system is
    /// defined. Default: every finite position is admissible (non-finite stage values
    /// are caught by the solver itself).
    fn check(&self, _q: &[f64; N]) -> Option<FailureKind> {
        None
    }

    /// q‴ and q⁗ along the motion through (t, q, q′) with q″ = `a` = f(t, q): the total
    /// time derivatives f_t + f_q·q′ and f_tt + 2f_tq·q′ + f_qq·q′² + f_q·a, on the
    /// smooth piece of the step whose midpoint is `mid` (see
    /// [`SecondOrderSystem::acceleration_on`]), for the degree-9 Hermite interpolant
    /// ([`DenseOutput::Hermite`]). Default `None`: that output then uses the quintic
    /// interpolant (so does a component whose q‴ or q⁗ is NaN: it takes the
    /// interpolant the step would have without [`DenseOutput::Hermite`]).
    fn jerk_and_snap(
        &self,
        _t: f64,
        _q: &[f64; N],
        _v: &[f64; N],
        _a: &[f64; N],
        _mid: f64,
    ) -> Option<([f64; N], [f64; N])> {
        None
    }

    /// The first time after `t` at which f stops being smooth in t (a drive's jump or
    /// kink), or +∞ (the default). Adaptive steps end exactly there, and the next step
    /// starts with f on the next piece.
    fn next_breakpoint(&self, _t: f64) -> f64 {
        f64::INFINITY
    }

    /// f(t, q) with the formula of the smooth piece that contains `mid`, the midpoint
    /// of the step being taken: a step that ends at a breakpoint sees f from before it
    /// at its last stage. Default: [`SecondOrderSystem::acceleration`].
    fn acceleration_on(&self, t: f64, q: &[f64; N], _mid: f64) -> [f64; N] {
        self.acceleration(t, q)
    }

    /// Why a step size underflowed at position `q` (default
    /// [`FailureKind::StepUnderflow`]; a model may call it a collapse).
    fn underflow_reason(&self, _q: &[f64; N]) -> FailureKind {
        FailureKind::StepUnderflow
    }

    /// δf: the size of the rounding error of one evaluation of the acceleration at a
    /// position that is itself rounded, ≥ 0; one value for every controlled component
    /// (unlike the per-component [`crate::numerics::solver::OdeSystem::rhs_rounding`]). A lower bound
    /// is |∂f/∂q|·ε·|q| (the stage's position is known to ε·|q|); for an oscillator of
    /// angular frequency ω about a position of size |q| that is ω²·ε·|q|, which the
    /// cancellation of large forces near an equilibrium makes the actual rounding.
    /// The error control then never asks an estimate to resolve less than the noise
    /// it carries (module docs). Default 0: the tolerances are taken as given.
    fn acceleration_rounding(&self) -> f64 {
        0.0
    }
}

/// The Runge–Kutta–Nyström pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum NystromMethod {
    /// Dormand & Prince RKN6(4)6FD, FSAL, with its 6th-order continuous extension.
    Dprkn6,
    /// Dormand, El-Mikkawy & Prince RKN8(6)9FM, FSAL.
    Dprkn8,
    /// Dormand, El-Mikkawy & Prince RKN12(10)17M.
    Dprkn12,
}

impl NystromMethod {
    /// All methods.
    pub const ALL: [NystromMethod; 3] = [
        NystromMethod::Dprkn6,
        NystromMethod::Dprkn8,
        NystromMethod::Dprkn12,
    ];

    /// The name used in files and on command lines (`dprkn6`, …).
    pub fn name(self) -> &'static str {
        match self {
            NystromMethod::Dprkn6 => "dprkn6",
            NystromMethod::Dprkn8 => "dprkn8",
            NystromMethod::Dprkn12 => "dprkn12",
        }
    }

    /// The order of the propagated solution (q and q′).
    pub fn order(self) -> u32 {
        match self {
            NystromMethod::Dprkn6 => tableaux::DPRKN6.order,
            NystromMethod::Dprkn8 => tableaux::DPRKN8.order,
            NystromMethod::Dprkn12 => tableaux::DPRKN12.order,
        }
    }

    /// The order of the embedded solution behind the error estimate.
    pub fn embedded_order(self) -> u32 {
        match self {
            NystromMethod::Dprkn6 => tableaux::DPRKN6.embedded_order,
            NystromMethod::Dprkn8 => tableaux::DPRKN8.embedded_order,
            NystromMethod::Dprkn12 => tableaux::DPRKN12.embedded_order,
        }
    }

    /// Acceleration evaluations per accepted step (FSAL pairs reuse their last stage).
    pub fn evaluations_per_step(self) -> u32 {
        match self {
            NystromMethod::Dprkn6 => 5,
            NystromMethod::Dprkn8 => 8,
            NystromMethod::Dprkn12 => 17,
        }
    }
}

impl fmt::Display for NystromMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for NystromMethod {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        let lower = s.trim().to_ascii_lowercase();
        NystromMethod::ALL
            .into_iter()
            .find(|m| m.name() == lower)
            .ok_or_else(|| {
                Error::invalid(
                    "nystrom method",
                    s,
                    "expected one of dprkn6, dprkn8, dprkn12",
                )
            })
    }
}

/// Method and settings of [`solve_second_order`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NystromSettings {
    /// The pair.
    pub method: NystromMethod,
    /// Relative tolerance (adaptive mode).
    pub rtol: f64,
    /// Absolute tolerance (adaptive mode), in the units of q and of q′ alike.
    pub atol: f64,
    /// Largest number of steps (accepted and rejected) before giving up.
    pub max_steps: u64,
    /// `Some(Δt)`: no error control, ⌈end/Δt⌉ equal steps of end/⌈end/Δt⌉ ≤ Δt
    /// (rtol and atol are then ignored). `None`: adaptive steps.
    pub fixed_step: Option<f64>,
    /// How output times inside a step are filled in.
    pub dense: DenseOutput,
}

/// How [`solve_second_order`] fills in output times that fall inside a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum DenseOutput {
    /// DPRKN6: its continuous extension; DPRKN8 and DPRKN12: [`DenseOutput::Restep`].
    #[default]
    Auto,
    /// The step's interpolant, free of evaluations: DPRKN6's continuous extension
    /// (local error O(h⁷) in q, O(h⁶) in q′), for DPRKN8 and DPRKN12 the quintic
    /// Hermite interpolant of (q, q′, q″) at both ends (O(h⁶) and O(h⁵): far below the
    /// methods' own accuracy at their large steps — for plots, not for measurements).
    Interpolant,
    /// A fresh step of the method from the step's start to each output time: the
    /// method's full order, at s − 1 evaluations per output point inside a step.
    Restep,
    /// The degree-9 Hermite interpolant of (q, q′, q″, q‴, q⁗) at both ends of the step,
    /// free of evaluations, where the system gives q‴ and q⁗
    /// ([`SecondOrderSystem::jerk_and_snap`]; else the quintic one): local error O(h¹⁰)
    /// in q, O(h⁹) in q′.
    Hermite,
}

impl Default for NystromSettings {
    /// DPRKN12, adaptive, rtol = 1e-11, atol = 1e-13 (the first-order solvers' default
    /// tolerances), [`DenseOutput::Auto`].
    fn default() -> Self {
        NystromSettings {
            method: NystromMethod::Dprkn12,
            rtol: 1e-11,
            atol: 1e-13,
            max_steps: 100_000_000,
            fixed_step: None,
            dense: DenseOutput::Auto,
        }
    }
}

impl NystromSettings {
    /// Adaptive stepping with `method` at the given tolerances.
    pub fn adaptive(method: NystromMethod, rtol: f64, atol: f64) -> Self {
        NystromSettings {
            method,
            rtol,
            atol,
            ..Default::default()
        }
    }

    /// Fixed steps of at most `dt` with `method`.
    pub fn fixed(method: NystromMethod, dt: f64) -> Self {
        NystromSettings {
            method,
            fixed_step: Some(dt),
            ..Default::default()
        }
    }

    /// Checks 10ε ≤ rtol ≤ [`MAX_RTOL`], atol finite and > 0 (adaptive mode), Δt finite
    /// and > 0 (fixed mode), and max_steps ≥ 1.
    pub fn validate(&self) -> Result<()> {
        match self.fixed_step {
            Some(dt) => {
                require_positive("fixed_step", dt)?;
            }
            None => {
                require_positive("atol", self.atol)?;
                if !(self.rtol.is_finite()
                    && self.rtol >= 10.0 * f64::EPSILON
                    && self.rtol <= MAX_RTOL)
                {
                    return Err(Error::out_of_range(
                        "rtol",
                        self.rtol,
                        &format!("must be in [2.2e-15, {MAX_RTOL:e}] (at least ten times machine epsilon)"),
                    ));
                }
            }
        }
        if self.max_steps == 0 {
            return Err(Error::out_of_range("max_steps", 0.0, "must be at least 1"));
        }
        Ok(())
    }
}

/// Time, position and velocity together.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseState<const N: usize> {
    /// t.
    pub time: f64,
    /// q(t).
    pub position: [f64; N],
    /// q′(t).
    pub velocity: [f64; N],
}

/// The result of [`solve_second_order`].
#[derive(Debug, Clone, PartialEq)]
pub struct SecondOrderSolution<const N: usize> {
    /// Output times (a prefix of the grid when the run failed).
    pub times: Vec<f64>,
    /// q at `times`.
    pub positions: Vec<[f64; N]>,
    /// q′ at `times`.
    pub velocities: Vec<[f64; N]>,
    /// How the run ended; a [`Failure`]'s `state` is the last admissible *position*
    /// (its velocity is in [`SecondOrderSolution::last`]).
    pub termination: Termination<N>,
    /// The state where the run ended: at the final time (a step end, so at the method's
    /// full accuracy), or the last admissible state of a failed run.
    pub last: PhaseState<N>,
    /// Work counters (`rhs_evaluations` counts acceleration evaluations).
    pub stats: SolverStats,
    /// Every turning point (q₀′ = 0) of the first component in (0, end of run], on
    /// each step's interpolant ([`solve_second_order_marked`]; empty from
    /// [`solve_second_order`]), in time order.
    pub turning_points: Vec<Observation>,
    /// q₀ at the requested mark times reached by the run, in time order, from the same
    /// interpolant.
    pub marks: Vec<Observation>,
    /// The whole state at the requested probe times reached by the run, in time order,
    /// each from a fresh step of the method from its step's start (full order), with
    /// the passengers as scaled then ([`SecondOrderSolution::passenger_log2_scale`]).
    pub probes: Vec<Probe<N>>,
    /// Acceleration evaluations spent on the probes (not in `stats`, so that a run
    /// with probes reports the work of the run without them).
    pub probe_evaluations: u64,
    /// The passengers' true values are their reported ones times 2^this, at the end of
    /// the run (0 without passengers, or while they stay within 2^±[`PASSENGER_RANGE`]).
    pub passenger_log2_scale: i32,
}

/// The state at a probe time ([`solve_second_order_probed`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Probe<const N: usize> {
    /// The time, position and velocity (passengers as scaled at that time).
    pub state: PhaseState<N>,
    /// The passengers' true values are these times 2^`log2_scale`.
    pub log2_scale: i32,
}

/// The passengers are rescaled by 2^∓this when their largest magnitude leaves
/// [2^−this, 2^this] at the end of a step (exact in binary floating point).
pub const PASSENGER_RANGE: i32 = 400;

/// Integrates q″ = f(t, q) from q(0) = `q0`, q′(0) = `v0` to t = `end`, reporting q and
/// q′ on `grid` (see the module docs for the method and its limits).
///
/// Errors (typed, before any step): invalid settings, `end` not finite and > 0, a
/// non-finite initial state, or a grid reaching beyond `end`. A run that starts and
/// then leaves the system's domain or exhausts its step budget is not an error: it
/// ends with [`Termination::Failed`].
pub fn solve_second_order<S: SecondOrderSystem<N>, const N: usize>(
    system: &S,
    q0: [f64; N],
    v0: [f64; N],
    end: f64,
    grid: OutputGrid,
    settings: &NystromSettings,
) -> Result<SecondOrderSolution<N>> {
    solve(system, q0, v0, end, grid, settings, None, &[])
}

/// [`solve_second_order`], also locating every turning point of the first component
/// (q₀′ = 0) inside each step and recording q₀ at the `marks` (times in [0, end], in
/// any order), both on the step's interpolant (the degree-9 Hermite one with
/// [`DenseOutput::Hermite`] and a system that gives q‴ and q⁗: use that for
/// measurements). Turning points are bracketed by the signs of q₀′ at nine points of
/// each step and refined by the Illinois method.
pub fn solve_second_order_marked<S: SecondOrderSystem<N>, const N: usize>(
    system: &S,
    q0: [f64; N],
    v0: [f64; N],
    end: f64,
    grid: OutputGrid,
    settings: &NystromSettings,
    marks: &[f64],
) -> Result<SecondOrderSolution<N>> {
    solve_second_order_probed(system, q0, v0, end, grid, settings, marks, &[])
}

/// [`solve_second_order_marked`], also reporting the whole state (passengers
/// included) at the `probes` (times in (0, end], in any order), each from a fresh step
/// of the method from the start of the step that contains it (s − 1 evaluations a
/// probe inside a step, none at a step's end): what a separation needs at the end of
/// each of Benettin's segments, at the method's full order.
#[allow(clippy::too_many_arguments)]
pub fn solve_second_order_probed<S: SecondOrderSystem<N>, const N: usize>(
    system: &S,
    q0: [f64; N],
    v0: [f64; N],
    end: f64,
    grid: OutputGrid,
    settings: &NystromSettings,
    marks: &[f64],
    probes: &[f64],
) -> Result<SecondOrderSolution<N>> {
    let sorted = |x: &[f64]| {
        let mut v: Vec<f64> = x.iter().copied().filter(|m| m.is_finite()).collect();
        v.sort_by(f64::total_cmp);
        v
    };
    let (marks, probes) = (sorted(marks), sorted(probes));
    solve(system, q0, v0, end, grid, settings, Some(&marks), &probes)
}

#[allow(clippy::too_many_arguments)]
fn solve<S: SecondOrderSystem<N>, const N: usize>(
    system: &S,
    q0: [f64; N],
    v0: [f64; N],
    end: f64,
    grid: OutputGrid,
    settings: &NystromSettings,
    marks: Option<&[f64]>,
    probes: &[f64],
) -> Result<SecondOrderSolution<N>> {
    settings.validate()?;
    require_positive("duration", end)?;
    require_positive("output_step", grid.step)?;
    if grid.len == 0 {
        return Err(Error::out_of_range(
            "output points",
            0.0,
            "must be at least 1",
        ));
    }
    let last_output = grid.time(grid.len - 1);
    if last_output > end + 1e-9 * grid.step {
        return Err(Error::out_of_range(
            "output grid",
            last_output,
            &format!(
                "must end at or before the final time {}",
                crate::base::error::number(end)
            ),
        ));
    }
    for (name, x) in [("initial position", &q0), ("initial velocity", &v0)] {
        if let Some(bad) = x.iter().find(|v| !v.is_finite()) {
            return Err(Error::out_of_range(name, *bad, "must be finite"));
        }
    }
    if S::CONTROLLED == 0 || S::CONTROLLED > N {
        return Err(Error::invalid(
            "controlled components",
            &S::CONTROLLED.to_string(),
            &format!("must be 1 to the position's {N}"),
        ));
    }
    let run = Run {
        sys: system,
        end,
        grid,
        settings,
        marks,
        probes,
        rounding: ROUNDING_MARGIN * system.acceleration_rounding(),
    };
    let sol = match settings.method {
        NystromMethod::Dprkn6 => run.integrate(
            &tableaux::DPRKN6,
            Some((&tableaux::DPRKN6_DENSE_B, &tableaux::DPRKN6_DENSE_BP)),
            q0,
            v0,
        ),
        NystromMethod::Dprkn8 => run.integrate(&tableaux::DPRKN8, None, q0, v0),
        NystromMethod::Dprkn12 => run.integrate(&tableaux::DPRKN12, None, q0, v0),
    };
    // An interrupted run is no result (as for the first-order solvers).
    if sol.termination.is_interrupted() {
        return Err(Error::Interrupted);
    }
    Ok(sol)
}

/// An explicit RKN pair with s stages (generated in `tableaux.rs`).
struct Tableau<const S: usize> {
    order: u32,
    embedded_order: u32,
    /// The last stage is f(t₀ + h, q₁) (so it is the next step's first).
    fsal: bool,
    c: [f64; S],
    a: [[f64; S]; S],
    b: [f64; S],
    bp: [f64; S],
    /// b − b̂ (computed exactly, then rounded).
    e: [f64; S],
    /// b′ − b̂′.
    ep: [f64; S],
}

/// A continuous extension: the θ⁰…θ⁴ coefficients of bᵢ(θ) and b′ᵢ(θ), one row a stage.
type Dense = (&'static [[f64; 5]], &'static [[f64; 5]]);

/// An accepted step of length h and what its interpolant needs.
struct Step<const N: usize, const S: usize> {
    h: f64,
    q0: [f64; N],
    v0: [f64; N],
    a0: [f64; N],
    q1: [f64; N],
    v1: [f64; N],
    a1: [f64; N],
    /// The degree-9 Hermite interpolant's coefficients in θ, one set a component, from
    /// (q‴, q⁗) at both ends ([`DenseOutput::Hermite`]).
    hermite: Option<[[f64; 10]; N]>,
}

/// The inverse of Mₖⱼ = (j + 5)!/(j + 5 − k)!, k, j = 0…4: the top five coefficients of
/// the degree-9 two-point Hermite interpolant from its end conditions at θ = 1.
const HERMITE9_INVERSE: [[f64; 5]; 5] = [
    [126.0, -56.0, 10.5, -1.0, 1.0 / 24.0],
    [-420.0, 196.0, -38.5, 23.0 / 6.0, -1.0 / 6.0],
    [540.0, -260.0, 53.0, -5.5, 0.25],
    [-315.0, 155.0, -32.5, 3.5, -1.0 / 6.0],
    [70.0, -35.0, 7.5, -5.0 / 6.0, 1.0 / 24.0],
];

/// The monomial coefficients c₀…c₉ of the degree-9 polynomial with p⁽ᵏ⁾(0) =
/// `d0`[k], p⁽ᵏ⁾(1) = `d1`[k], k = 0…4 (once per step; [`hermite9`] evaluates it).
fn hermite9_coefficients(d0: [f64; 5], d1: [f64; 5]) -> [f64; 10] {
    const FACTORIAL: [f64; 5] = [1.0, 1.0, 2.0, 6.0, 24.0];
    let mut c = [0.0; 10];
    for k in 0..5 {
        c[k] = d0[k] / FACTORIAL[k];
    }
    // What the low coefficients leave of each end condition: r_k = d1_k − Σᵢ cᵢ·i!/(i−k)!.
    let mut r = [0.0; 5];
    for k in 0..5 {
        let mut low = 0.0;
        for i in k..5 {
            low += c[i] * FACTORIAL[i] / FACTORIAL[i - k];
        }
        r[k] = d1[k] - low;
    }
    for j in 0..5 {
        let mut x = 0.0;
        for k in 0..5 {
            x += HERMITE9_INVERSE[j][k] * r[k];
        }
        c[5 + j] = x;
    }
    c
}

/// (p(θ), p′(θ)) of the polynomial with coefficients `c` ([`hermite9_coefficients`]).
fn hermite9(c: &[f64; 10], theta: f64) -> (f64, f64) {
    let (mut p, mut dp) = (c[9], 9.0 * c[9]);
    for i in (1..9).rev() {
        p = p * theta + c[i];
        dp = dp * theta + i as f64 * c[i];
    }
    (p * theta + c[0], dp)
}

impl<const N: usize, const S: usize> Step<N, S> {
    /// (q, q′) at θ ∈ [0, 1].
    fn dense(&self, theta: f64, k: &[[f64; N]; S], ext: Option<Dense>) -> ([f64; N], [f64; N]) {
        self.dense_upto(theta, k, ext, N)
    }

    /// (q₀, q₀′) at θ ∈ [0, 1]: what turning points and marks need.
    #[inline]
    fn dense_first(&self, theta: f64, k: &[[f64; N]; S], ext: Option<Dense>) -> (f64, f64) {
        if let Some(c) = self.hermite.as_ref().filter(|c| !c[0][9].is_nan()) {
            let (p, dp) = hermite9(&c[0], theta);
            return (p, dp / self.h);
        }
        let (q, v) = self.dense_upto(theta, k, ext, 1);
        (q[0], v[0])
    }

    /// (q, q′) at θ ∈ [0, 1] in the first `n` components (the others 0).
    fn dense_upto(
        &self,
        theta: f64,
        k: &[[f64; N]; S],
        ext: Option<Dense>,
        n: usize,
    ) -> ([f64; N], [f64; N]) {
        let h = self.h;
        let mut q = [0.0; N];
        let mut v = [0.0; N];
        // Components without the degree-9 data (NaN) take the interpolant below.
        let mut quintic = [false; N];
        quintic[..n].fill(true);
        if let Some(coefficients) = &self.hermite {
            for d in 0..n {
                if coefficients[d][9].is_nan() {
                    continue;
                }
                let (p, dp) = hermite9(&coefficients[d], theta);
                q[d] = p;
                v[d] = dp / h;
                quintic[d] = false;
            }
            if !quintic.contains(&true) {
                return (q, v);
            }
        }
        match ext {
            Some((bq, bv)) => {
                let poly = |c: &[f64; 5]| {
                    (((c[4] * theta + c[3]) * theta + c[2]) * theta + c[1]) * theta + c[0]
                };
                let th = theta * h;
                for d in (0..N).filter(|&d| quintic[d]) {
                    let (mut sq, mut sv) = (0.0, 0.0);
                    for i in 0..S {
                        sq += poly(&bq[i]) * k[i][d];
                        sv += poly(&bv[i]) * k[i][d];
                    }
                    q[d] = self.q0[d] + th * (self.v0[d] + th * sq);
                    v[d] = self.v0[d] + th * sv;
                }
            }
            None => {
                // Quintic Hermite basis on [0, 1] for (q₀, hq₀′, h²q₀″, q₁, hq₁′, h²q₁″).
                let t = theta;
                let (t2, t3) = (t * t, t * t * t);
                let (t4, t5) = (t3 * t, t3 * t2);
                let w = [
                    1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5,
                    t - 6.0 * t3 + 8.0 * t4 - 3.0 * t5,
                    0.5 * (t2 - 3.0 * t3 + 3.0 * t4 - t5),
                    10.0 * t3 - 15.0 * t4 + 6.0 * t5,
                    -4.0 * t3 + 7.0 * t4 - 3.0 * t5,
                    0.5 * (t3 - 2.0 * t4 + t5),
                ];
                // d/dθ of the basis.
                let dw = [
                    -30.0 * t2 + 60.0 * t3 - 30.0 * t4,
                    1.0 - 18.0 * t2 + 32.0 * t3 - 15.0 * t4,
                    0.5 * (2.0 * t - 9.0 * t2 + 12.0 * t3 - 5.0 * t4),
                    30.0 * t2 - 60.0 * t3 + 30.0 * t4,
                    -12.0 * t2 + 28.0 * t3 - 15.0 * t4,
                    0.5 * (3.0 * t2 - 8.0 * t3 + 5.0 * t4),
                ];
                let hh = h * h;
                for d in (0..N).filter(|&d| quintic[d]) {
                    let data = [
                        self.q0[d],
                        h * self.v0[d],
                        hh * self.a0[d],
                        self.q1[d],
                        h * self.v1[d],
                        hh * self.a1[d],
                    ];
                    let (mut sq, mut sv) = (0.0, 0.0);
                    for j in 0..6 {
                        sq += w[j] * data[j];
                        sv += dw[j] * data[j];
                    }
                    q[d] = sq;
                    v[d] = sv / h;
                }
            }
        }
        (q, v)
    }
}

/// Σ|bᵢ − b̂ᵢ| and Σ|b′ᵢ − b̂′ᵢ| of a tableau: the rounding noise its error estimates
/// carry per unit h²·δf and h·δf (summed once per run, not per step).
#[derive(Clone, Copy)]
struct ErrorWeights {
    se: f64,
    sep: f64,
}

struct Run<'a, Sys, const N: usize> {
    sys: &'a Sys,
    end: f64,
    grid: OutputGrid,
    settings: &'a NystromSettings,
    /// `Some(sorted marks)`: locate turning points and record the marks.
    marks: Option<&'a [f64]>,
    /// Sorted probe times.
    probes: &'a [f64],
    /// κ·δf ([`SecondOrderSystem::acceleration_rounding`]), once per run.
    rounding: f64,
}

/// Outputs collected so far.
struct Outputs<const N: usize> {
    next: usize,
    times: Vec<f64>,
    positions: Vec<[f64; N]>,
    velocities: Vec<[f64; N]>,
}

impl<const N: usize> Outputs<N> {
    fn push(&mut self, t: f64, q: [f64; N], v: [f64; N]) {
        self.times.push(t);
        self.positions.push(q);
        self.velocities.push(v);
        self.next += 1;
    }
}

impl<Sys: SecondOrderSystem<N>, const N: usize> Run<'_, Sys, N> {
    /// Whether the controlled components of `x` are finite (passengers may overflow
    /// without ending the run).
    #[inline]
    fn finite(x: &[f64; N]) -> bool {
        x[..Sys::CONTROLLED].iter().all(|v| v.is_finite())
    }

    /// f(t, q), or the reason the position is inadmissible.
    fn accel(
        &self,
        t: f64,
        q: &[f64; N],
        mid: f64,
        evals: &mut u64,
    ) -> std::result::Result<[f64; N], FailureKind> {
        if !Self::finite(q) {
            return Err(FailureKind::NonFinite);
        }
        if let Some(kind) = self.sys.check(q) {
            return Err(kind);
        }
        *evals += 1;
        let a = self.sys.acceleration_on(t, q, mid);
        if Self::finite(&a) {
            Ok(a)
        } else {
            Err(FailureKind::NonFinite)
        }
    }

    /// One trial step: the stages into `k` (k[0] = a0 given), q₁, q₁′, and the scaled
    /// error norm (NaN in fixed mode), or the reason a stage was inadmissible.
    #[allow(clippy::type_complexity)]
    fn attempt<const S: usize>(
        &self,
        tab: &Tableau<S>,
        t: f64,
        h: f64,
        q: &[f64; N],
        v: &[f64; N],
        k: &mut [[f64; N]; S],
        evals: &mut u64,
        weights: ErrorWeights,
    ) -> std::result::Result<([f64; N], [f64; N], f64), FailureKind> {
        let hh = h * h;
        // The sums run over the stages in order for every component alike (the
        // components innermost, so that several of them share each coefficient).
        for i in 1..S {
            let mut s = [0.0; N];
            for j in 0..i {
                let a = tab.a[i][j];
                for d in 0..N {
                    s[d] += a * k[j][d];
                }
            }
            let mut y = [0.0; N];
            for d in 0..N {
                y[d] = q[d] + tab.c[i] * h * v[d] + hh * s[d];
            }
            k[i] = self.accel(t + tab.c[i] * h, &y, t + 0.5 * h, evals)?;
        }
        let (mut sb, mut sbp) = ([0.0; N], [0.0; N]);
        for i in 0..S {
            for d in 0..N {
                sb[d] += tab.b[i] * k[i][d];
                sbp[d] += tab.bp[i] * k[i][d];
            }
        }
        // The error estimate, of the controlled components only.
        let (mut se, mut sep) = ([0.0; N], [0.0; N]);
        for i in 0..S {
            for d in 0..Sys::CONTROLLED {
                se[d] += tab.e[i] * k[i][d];
                sep[d] += tab.ep[i] * k[i][d];
            }
        }
        let mut q1 = [0.0; N];
        let mut v1 = [0.0; N];
        let (mut eq, mut ev) = ([0.0; N], [0.0; N]);
        for d in 0..N {
            q1[d] = q[d] + h * v[d] + hh * sb[d];
            v1[d] = v[d] + h * sbp[d];
            eq[d] = hh * se[d];
            ev[d] = h * sep[d];
        }
        if !(Self::finite(&q1) && Self::finite(&v1)) {
            return Err(FailureKind::NonFinite);
        }
        if let Some(kind) = self.sys.check(&q1) {
            return Err(kind);
        }
        let err = if self.settings.fixed_step.is_some() {
            f64::NAN
        } else {
            let (rtol, atol) = (self.settings.rtol, self.settings.atol);
            // The floors of the scales: the noise rounding puts into eq and ev.
            let rounding = self.rounding;
            let (floor_q, floor_v) = if rounding > 0.0 {
                let ErrorWeights { se, sep } = weights;
                (hh * se * rounding, h * sep * rounding)
            } else {
                (0.0, 0.0)
            };
            let mut sum = 0.0;
            for d in 0..Sys::CONTROLLED {
                let sq = (atol + rtol * q[d].abs().max(q1[d].abs())).max(floor_q);
                let sv = (atol + rtol * v[d].abs().max(v1[d].abs())).max(floor_v);
                sum += (eq[d] / sq).powi(2) + (ev[d] / sv).powi(2);
            }
            (sum / (2 * Sys::CONTROLLED) as f64).sqrt()
        };
        Ok((q1, v1, err))
    }

    /// Hairer's initial step for the first-order system y = (q, q′), y′ = (q′, f).
    fn initial_step(
        &self,
        order: u32,
        q: &[f64; N],
        v: &[f64; N],
        a: &[f64; N],
        evals: &mut u64,
    ) -> f64 {
        let (rtol, atol) = (self.settings.rtol, self.settings.atol);
        let (mut dny, mut dnf) = (0.0, 0.0);
        for d in 0..Sys::CONTROLLED {
            let (sq, sv) = (atol + rtol * q[d].abs(), atol + rtol * v[d].abs());
            dny += (q[d] / sq).powi(2) + (v[d] / sv).powi(2);
            dnf += (v[d] / sq).powi(2) + (a[d] / sv).powi(2);
        }
        let h = control::first_guess(dnf, dny, self.end);
        let mut q1 = *q;
        for d in 0..N {
            q1[d] = q[d] + h * v[d];
        }
        let Ok(a1) = self.accel(h, &q1, 0.5 * h, evals) else {
            return (1e-6f64).min(self.end);
        };
        // y′(h) − y′(0) for the Euler step: (h·a, a₁ − a).
        let mut der2 = 0.0;
        for d in 0..Sys::CONTROLLED {
            let (sq, sv) = (atol + rtol * q[d].abs(), atol + rtol * v[d].abs());
            der2 += (h * a[d] / sq).powi(2) + ((a1[d] - a[d]) / sv).powi(2);
        }
        control::refined_guess(
            h,
            der2.sqrt() / h,
            dnf,
            1.0 / (order as f64 + 1.0),
            self.end,
        )
    }

    fn integrate<const S: usize>(
        &self,
        tab: &Tableau<S>,
        ext: Option<Dense>,
        q0: [f64; N],
        v0: [f64; N],
    ) -> SecondOrderSolution<N> {
        let end = self.end;
        let slack = 1e-9 * self.grid.step;
        let weights = ErrorWeights {
            se: abs_sum(&tab.e),
            sep: abs_sum(&tab.ep),
        };
        let mut out = Outputs {
            next: 0,
            times: Vec::with_capacity(self.grid.len),
            positions: Vec::with_capacity(self.grid.len),
            velocities: Vec::with_capacity(self.grid.len),
        };
        let mut stats = SolverStats::default();
        let mut evals = 0u64;
        let (mut t, mut q, mut v) = (0.0f64, q0, v0);
        let mut turning_points: Vec<Observation> = Vec::new();
        let mut marked: Vec<Observation> = Vec::new();
        let mut next_mark = 0usize;
        let mut probes: Vec<Probe<N>> = Vec::with_capacity(self.probes.len());
        let mut next_probe = 0usize;
        let mut probe_evaluations = 0u64;
        let mut log2_scale = 0i32;
        let observe = self.marks.is_some();
        let marks = self.marks.unwrap_or(&[]);
        // The midpoint of a step from t that the breakpoints allow (its piece).
        let piece_mid = |t: f64| 0.5 * (t + self.sys.next_breakpoint(t).min(end));
        macro_rules! finish {
            ($termination:expr) => {{
                stats.rhs_evaluations = evals;
                return SecondOrderSolution {
                    times: out.times,
                    positions: out.positions,
                    velocities: out.velocities,
                    termination: $termination,
                    last: PhaseState {
                        time: t,
                        position: q,
                        velocity: v,
                    },
                    stats,
                    turning_points,
                    marks: marked,
                    probes,
                    probe_evaluations,
                    passenger_log2_scale: log2_scale,
                };
            }};
        }
        macro_rules! fail {
            ($kind:expr) => {{
                let failure = Failure {
                    kind: $kind,
                    time: t,
                    state: q,
                };
                finish!(Termination::Failed(failure))
            }};
        }
        let mut a = match self.accel(0.0, &q, piece_mid(0.0), &mut evals) {
            Ok(a) => a,
            Err(kind) => fail!(kind),
        };
        out.push(0.0, q, v);
        while next_probe < self.probes.len() && self.probes[next_probe] <= 0.0 {
            probes.push(Probe {
                state: PhaseState {
                    time: self.probes[next_probe],
                    position: q,
                    velocity: v,
                },
                log2_scale,
            });
            next_probe += 1;
        }
        while next_mark < marks.len() && marks[next_mark] <= 0.0 {
            marked.push(Observation {
                time: marks[next_mark],
                value: q[0],
            });
            next_mark += 1;
        }

        let fixed = self.settings.fixed_step.map(|dt| {
            let n = (end / dt - 1e-9).ceil().max(1.0);
            (n as u64, end / n)
        });
        let p_hat = tab.embedded_order as f64;
        let restep = match self.settings.dense {
            DenseOutput::Auto => ext.is_none(),
            DenseOutput::Interpolant | DenseOutput::Hermite => false,
            DenseOutput::Restep => true,
        };
        let hermite = self.settings.dense == DenseOutput::Hermite;
        // (q‴, q⁗) at the current step's start, when the last step computed them.
        let mut higher_start: Option<([f64; N], [f64; N])> = None;
        let mut h = match fixed {
            Some((_, h)) => h,
            None => self.initial_step(tab.order, &q, &v, &a, &mut evals),
        };
        let mut k = [[0.0; N]; S];
        let mut steps: u64 = 0;
        let mut accepted: u64 = 0;
        // The elementary controller: the pairs' error estimates are of order p̂ + 1.
        let mut law = StepLaw::new(Controller::Integral, p_hat + 1.0, 0.2, 5.0);
        let mut last_bad: Option<FailureKind> = None;
        loop {
            if steps >= self.settings.max_steps {
                fail!(FailureKind::TooManySteps);
            }
            if crate::base::interrupt::requested() {
                fail!(FailureKind::Interrupted);
            }
            let (h_try, t_new, last_step) = match fixed {
                Some((n, hf)) => {
                    let last = accepted + 1 == n;
                    (
                        hf,
                        if last {
                            end
                        } else {
                            (accepted + 1) as f64 * hf
                        },
                        last,
                    )
                }
                None => {
                    // The run's end or the next breakpoint, whichever comes first.
                    let stop = self.sys.next_breakpoint(t).min(end);
                    let Some((h_try, reach)) = control::trial_step(t, h, stop, end) else {
                        fail!(last_bad.unwrap_or_else(|| self.sys.underflow_reason(&q)))
                    };
                    (
                        h_try,
                        if reach { stop } else { t + h_try },
                        reach && stop >= end,
                    )
                }
            };
            // The stage times use t + cᵢh; the step's end is t_new exactly.
            let h_try = if fixed.is_some() { t_new - t } else { h_try };
            steps += 1;
            k[0] = a;
            // A stage outside the domain: a fixed step fails, an adaptive one retries
            // four times smaller.
            macro_rules! outside {
                ($kind:expr) => {{
                    if fixed.is_some() {
                        fail!($kind);
                    }
                    last_bad = Some($kind);
                    stats.rejected_steps += 1;
                    h = law.inadmissible(h_try);
                    continue;
                }};
            }
            let (q1, v1, err) =
                match self.attempt(tab, t, h_try, &q, &v, &mut k, &mut evals, weights) {
                    Ok(r) => r,
                    Err(kind) => outside!(kind),
                };
            if fixed.is_none() && (err > 1.0 || err.is_nan()) {
                stats.rejected_steps += 1;
                h = law.rejected(err, h_try);
                continue;
            }
            // f at the step's end: the FSAL stage, or one evaluation (the next step's k₁).
            let mid = t + 0.5 * h_try;
            let a1 = if tab.fsal {
                k[S - 1]
            } else {
                match self.accel(t_new, &q1, mid, &mut evals) {
                    Ok(a1) => a1,
                    Err(kind) => outside!(kind),
                }
            };
            // At a breakpoint the next step starts with f on the next piece.
            let at_breakpoint =
                fixed.is_none() && !last_step && t_new == self.sys.next_breakpoint(t);
            let a_next = if at_breakpoint {
                match self.accel(t_new, &q1, piece_mid(t_new), &mut evals) {
                    Ok(a) => a,
                    Err(kind) => outside!(kind),
                }
            } else {
                a1
            };
            stats.accepted_steps += 1;
            accepted += 1;
            last_bad = None;
            // The degree-9 interpolant's data, only for a step with output inside it.
            let inside = out.next < self.grid.len && self.grid.time(out.next) < t_new - slack;
            let higher = if hermite && (inside || observe) {
                let start = higher_start.or_else(|| self.sys.jerk_and_snap(t, &q, &v, &a, mid));
                let end_values = self.sys.jerk_and_snap(t_new, &q1, &v1, &a1, mid);
                // Across a breakpoint the next step's derivatives are another piece's.
                higher_start = if at_breakpoint { None } else { end_values };
                start.zip(end_values)
            } else {
                higher_start = None;
                None
            };
            let coefficients = higher.map(|((j0, s0), (j1, s1))| {
                let (h2, h3) = (h_try * h_try, h_try * h_try * h_try);
                let h4 = h2 * h2;
                std::array::from_fn(|d| {
                    if [j0[d], s0[d], j1[d], s1[d]].iter().any(|x| x.is_nan()) {
                        return [f64::NAN; 10];
                    }
                    hermite9_coefficients(
                        [q[d], h_try * v[d], h2 * a[d], h3 * j0[d], h4 * s0[d]],
                        [q1[d], h_try * v1[d], h2 * a1[d], h3 * j1[d], h4 * s1[d]],
                    )
                })
            });
            let step: Step<N, S> = Step {
                h: h_try,
                q0: q,
                v0: v,
                a0: a,
                q1,
                v1,
                a1,
                hermite: coefficients,
            };
            while out.next < self.grid.len {
                let tk = self.grid.time(out.next);
                if tk > t_new + slack {
                    break;
                }
                if tk >= t_new - slack {
                    out.push(tk, q1, v1);
                } else {
                    let theta = ((tk - t) / h_try).clamp(0.0, 1.0);
                    let interpolated = || step.dense(theta, &k, ext);
                    let (qk, vk) = if restep {
                        let mut ks = [[0.0; N]; S];
                        ks[0] = step.a0;
                        match self.attempt(
                            tab,
                            t,
                            tk - t,
                            &step.q0,
                            &step.v0,
                            &mut ks,
                            &mut evals,
                            weights,
                        ) {
                            Ok((qk, vk, _)) => (qk, vk),
                            Err(_) => interpolated(),
                        }
                    } else {
                        interpolated()
                    };
                    out.push(tk, qk, vk);
                }
            }
            // Probes: the step's end, or a fresh step of the method to the probe.
            while next_probe < self.probes.len() && self.probes[next_probe] <= t_new {
                let tp = self.probes[next_probe];
                let (qp, vp) = if tp >= t_new - 4.0 * f64::EPSILON * t_new.abs() {
                    (q1, v1)
                } else {
                    let mut ks = [[0.0; N]; S];
                    ks[0] = step.a0;
                    match self.attempt(
                        tab,
                        t,
                        tp - t,
                        &q,
                        &v,
                        &mut ks,
                        &mut probe_evaluations,
                        weights,
                    ) {
                        Ok((qp, vp, _)) => (qp, vp),
                        Err(_) => step.dense(((tp - t) / h_try).clamp(0.0, 1.0), &k, ext),
                    }
                };
                probes.push(Probe {
                    state: PhaseState {
                        time: tp,
                        position: qp,
                        velocity: vp,
                    },
                    log2_scale,
                });
                next_probe += 1;
            }
            if observe {
                // Turning points of q₀ between nine probes of q₀′, then the marks.
                let rate = |th: f64| step.dense_first(th, &k, ext).1;
                const PROBES: usize = 8;
                let mut ga = v[0];
                for j in 1..=PROBES {
                    let b = j as f64 / PROBES as f64;
                    let gb = if j == PROBES { v1[0] } else { rate(b) };
                    let a_th = (j - 1) as f64 / PROBES as f64;
                    if ga * gb < 0.0 {
                        let th = super::illinois(&rate, a_th, b, ga, gb);
                        turning_points.push(Observation {
                            time: t + th * h_try,
                            value: step.dense_first(th, &k, ext).0,
                        });
                    } else if gb == 0.0 && j < PROBES {
                        turning_points.push(Observation {
                            time: t + b * h_try,
                            value: step.dense_first(b, &k, ext).0,
                        });
                    }
                    ga = gb;
                }
                while next_mark < marks.len() && marks[next_mark] <= t_new {
                    let tm = marks[next_mark];
                    let value = if tm >= t_new {
                        q1[0]
                    } else {
                        step.dense_first(((tm - t) / h_try).clamp(0.0, 1.0), &k, ext)
                            .0
                    };
                    marked.push(Observation { time: tm, value });
                    next_mark += 1;
                }
            }
            if fixed.is_none() {
                h = law.accepted(err, h_try);
            }
            let (mut q1, mut v1, mut a_next) = (q1, v1, a_next);
            if Sys::CONTROLLED < N {
                // Keep the passengers in range by an exact power of two.
                let largest = (Sys::CONTROLLED..N)
                    .map(|d| q1[d].abs().max(v1[d].abs()))
                    .fold(0.0f64, f64::max);
                let shift = if largest > 2f64.powi(PASSENGER_RANGE) {
                    PASSENGER_RANGE
                } else if largest > 0.0 && largest < 2f64.powi(-PASSENGER_RANGE) {
                    -PASSENGER_RANGE
                } else {
                    0
                };
                if shift != 0 {
                    let factor = 2f64.powi(-shift);
                    log2_scale += shift;
                    for d in Sys::CONTROLLED..N {
                        q1[d] *= factor;
                        v1[d] *= factor;
                        a_next[d] *= factor;
                        if let Some((j, s)) = higher_start.as_mut() {
                            j[d] *= factor;
                            s[d] *= factor;
                        }
                    }
                }
            }
            t = t_new;
            q = q1;
            v = v1;
            a = a_next;
            if last_step {
                finish!(Termination::Completed);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::base::math;

    struct Harmonic;
    impl SecondOrderSystem<1> for Harmonic {
        fn acceleration(&self, _t: f64, q: &[f64; 1]) -> [f64; 1] {
            [-q[0]]
        }
    }

    #[test]
    fn the_tables_are_consistent() {
        fn rows<const S: usize>(t: &Tableau<S>) {
            for i in 0..S {
                let sum: f64 = t.a[i].iter().sum();
                assert!((sum - 0.5 * t.c[i] * t.c[i]).abs() < 1e-14, "row {i}");
                for j in i..S {
                    assert_eq!(t.a[i][j], 0.0);
                }
            }
            assert!((t.bp.iter().sum::<f64>() - 1.0).abs() < 1e-14);
            assert!((t.b.iter().sum::<f64>() - 0.5).abs() < 1e-14);
            if t.fsal {
                assert_eq!(t.a[S - 1], t.b);
                assert_eq!(t.c[S - 1], 1.0);
            }
        }
        rows(&tableaux::DPRKN6);
        rows(&tableaux::DPRKN8);
        rows(&tableaux::DPRKN12);
    }

    #[test]
    fn names_parse_back() {
        for m in NystromMethod::ALL {
            assert_eq!(m.name().parse::<NystromMethod>().unwrap(), m);
            assert_eq!(m.to_string(), m.name());
        }
        assert!(" DPRKN8 ".parse::<NystromMethod>().is_ok());
        assert!("dop853".parse::<NystromMethod>().is_err());
    }

    #[test]
    fn one_period_of_the_oscillator() {
        let end = 2.0 * std::f64::consts::PI;
        let grid = OutputGrid::covering(end, end / 8.0).unwrap();
        for m in NystromMethod::ALL {
            let s = NystromSettings::adaptive(m, 1e-10, 1e-12);
            let sol = solve_second_order(&Harmonic, [1.0], [0.0], end, grid, &s).unwrap();
            assert_eq!(sol.termination, Termination::Completed);
            assert_eq!(sol.times.len(), 9);
            for (t, (q, v)) in sol
                .times
                .iter()
                .zip(sol.positions.iter().zip(&sol.velocities))
            {
                assert!((q[0] - math::cos(*t)).abs() < 1e-9, "{m} q at {t}");
                assert!((v[0] + math::sin(*t)).abs() < 1e-9, "{m} v at {t}");
            }
            assert!((sol.last.position[0] - 1.0).abs() < 1e-9, "{m}");
            assert_eq!(sol.last.time, end);
        }
    }
}
