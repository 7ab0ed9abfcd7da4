//! One simulation: a [`Case`] in, trajectory, indicators and spectrum out.
//!
//! [`simulate`] builds the dynamic model of the case ([`crate::run::dynamics::dispatch`]:
//! [`crate::physics::model::DeaModel`], its viscoelastic or its biaxial variant), integrates
//! it from the pre-stretched state (λₚ^(−2), 0) over [0, duration] on the output grid tₖ = k·Δt_out, and
//! evaluates the indicators and the spectrum of λ − mean over the whole run (like the
//! paper's figures) or from `spectrum_start` on; the spectrum uses the samples of the
//! half-open range [start, duration), so its resolution is 1/(duration − start). A run that fails
//! numerically is not an error: its [`RunStatus`] says why and when, the trajectory
//! is the one up to that time, and no indicators or dominant frequency are reported
//! (they would describe a truncated record). A fixed-step failure whose step does
//! not resolve the ring (Δt > 1/(20 fₙ)) is [`FailureKind::Unstable`], not a collapse.
//!
//! The indicators' extremes (λmax, λmin, and those of the first and last drive
//! periods behind As and Mp) come from the solver: the turning points λ̇ = 0 it
//! locates inside every step and λ at the window bounds, on its own interpolant
//! ([`crate::numerics::solver::solve_marked`]), so they do not depend on the output step.
//! Refused before any work: fewer than [`MIN_SAMPLES_PER_PERIOD`](crate::run::case::MIN_SAMPLES_PER_PERIOD) output samples
//! per drive period, more than [`crate::numerics::solver::MAX_OUTPUT_POINTS`] output points,
//! a pre-stretch whose initial state is outside the model's domain. Marked
//! ([`Simulation::warnings`]): an RK4 step above 1/(20 fₙ), an output grid with
//! fewer than [`MIN_SAMPLES_PER_RING`] samples per period of the film's motion.

use crate::base::error::{Error, Result};
use crate::numerics::solver::{self, FailureKind, Method, OutputGrid, SolverStats, Termination};
use crate::numerics::spectrum::{amplitude_spectrum, Peak, Spectrum};
use crate::physics::envelope::{LimitReport, Response};
use crate::run::case::{Case, ModelKind};
use crate::run::dynamics::{self, DesignQuantities, DynamicModel, ModelVisitor};
use crate::run::indicators::{self, Indicators};
use crate::run::regime::{self, LyapunovMode, Regime, RegimeAnalysis, RegimeSettings};

/// The sampled response.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    /// t, s.
    pub time: Vec<f64>,
    /// λ (thickness stretch).
    pub lambda: Vec<f64>,
    /// dλ/dt, 1/s.
    pub dlambda_dt: Vec<f64>,
    /// V(t) = V₀ w(t), V (one-eighth-model convention).
    pub voltage: Vec<f64>,
    /// In-plane stretches (λ₁, λ₂) of a general biaxial run; `None` when equi-biaxial.
    pub in_plane: Option<[Vec<f64>; 2]>,
    /// The film voltage Φ (one-eighth convention, V) and the source current (whole
    /// film, A) of a run through a source resistance ([`crate::physics::circuit`]); `None`
    /// for an ideal source (Φ = `voltage`).
    pub electrical: Option<[Vec<f64>; 2]>,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RunStatus {
    /// The full duration was simulated.
    Ok,
    /// The run stopped early.
    Failed {
        /// Why.
        kind: FailureKind,
        /// Last admissible time, s.
        time: f64,
        /// λ there.
        lambda: f64,
        /// dλ/dt there.
        dlambda_dt: f64,
    },
}

impl RunStatus {
    /// `ok` or the failure's name (`collapsed`, `diverged`, …).
    pub fn name(&self) -> &'static str {
        match self {
            RunStatus::Ok => "ok",
            RunStatus::Failed { kind, .. } => kind.name(),
        }
    }

    /// Whether the run completed.
    pub fn is_ok(&self) -> bool {
        matches!(self, RunStatus::Ok)
    }

    /// A sentence for people, `None` when ok.
    pub fn describe(&self) -> Option<String> {
        match *self {
            RunStatus::Ok => None,
            RunStatus::Failed {
                kind,
                time,
                lambda,
                dlambda_dt,
            } => {
                let what = match kind {
                    FailureKind::Collapsed => {
                        "the film collapsed (λ reached 0: electromechanical pull-in)"
                    }
                    FailureKind::Diverged => "the response diverged (λ ran away)",
                    FailureKind::NonFinite => "the state became non-finite",
                    FailureKind::StepUnderflow => {
                        "the step size underflowed (the solution is too stiff or singular here)"
                    }
                    FailureKind::TooManySteps => "the step budget was used up",
                    FailureKind::Unstable => {
                        "the fixed-step solver went numerically unstable (its step does not resolve the film's ring; this is not a pull-in)"
                    }
                    FailureKind::Interrupted => "the run was interrupted",
                };
                Some(format!(
                    "{what} after t = {time:.6e} s (last state λ = {lambda:.6e}, dλ/dt = {dlambda_dt:.6e} /s); outputs end there"
                ))
            }
        }
    }
}

impl Simulation {
    /// The status in words, naming the electromechanical limit when the drive
    /// exceeds it (`None` for a completed run within the limit).
    pub fn status_detail(&self, drive_amplitude: f64) -> Option<String> {
        let limit = self.critical_voltage_v.filter(|_| self.exceeds_critical_voltage).map(|vc| {
            format!(
                "electromechanical instability: |V0| = {:.4e} V exceeds the static pull-in voltage Vc = {vc:.4e} V of this design (2Vc across the film)",
                drive_amplitude.abs()
            )
        });
        let advice = match self.status {
            RunStatus::Failed {
                kind: FailureKind::Unstable,
                ..
            } if self.natural_frequency_hz > 0.0 => Some(format!(
                "use dt ≤ 1/(20 fₙ) = {:.3e} s (fₙ = {:.2} Hz, the linearised ring) or an adaptive solver (dop853)",
                1.0 / (RK4_STEPS_PER_RING * self.natural_frequency_hz),
                self.natural_frequency_hz
            )),
            _ => None,
        };
        let described = match (self.status.describe(), advice) {
            (Some(s), Some(a)) => Some(format!("{s}; {a}")),
            (s, _) => s,
        };
        match (described, limit) {
            (Some(s), Some(l)) => Some(format!("{l}; {s}")),
            (s, l) => s.or(l),
        }
    }
}

/// Everything a run produces.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// The response on the output grid (up to the failure, if any).
    pub trajectory: Trajectory,
    /// What the run means for the whole film in SI units: stroke, strain,
    /// capacitance, current, power, blocked force ([`crate::run::physical`]); `None` for a
    /// biaxial run or one without indicators.
    pub physical: Option<crate::run::physical::Physical>,
    /// How the run ended.
    pub status: RunStatus,
    /// Indicators (`None` if the run failed before three output samples).
    pub indicators: Option<Indicators>,
    /// Amplitude spectrum of λ (`None` if fewer than two samples in its range).
    pub spectrum: Option<Spectrum>,
    /// The spectrum's dominant peak.
    pub dominant: Option<Peak>,
    /// s(λₚ), Pa.
    pub prestress_pa: f64,
    /// Dead load q used by the model, Pa (0 when released).
    pub dead_load_pa: f64,
    /// Linearised natural frequency about the zero-voltage rest state, Hz.
    pub natural_frequency_hz: f64,
    /// Static pull-in voltage of the design (one-eighth model), V; `None` when the
    /// static curve has no peak (see [`crate::physics::statics`]).
    pub critical_voltage_v: Option<f64>,
    /// Whether |V₀| exceeds the static pull-in voltage.
    pub exceeds_critical_voltage: bool,
    /// Dynamic pull-in voltage of a step from the pre-stretched state, V (the
    /// energy method, [`crate::physics::envelope::dynamic_pull_in`]); `None` without one.
    pub dynamic_pull_in_voltage_v: Option<f64>,
    /// The failure limits along the run: margins to breakdown, rupture, loss of
    /// tension and pull-in, and the limits crossed ([`crate::physics::envelope::assess`]).
    pub limits: LimitReport,
    /// Linearised natural frequency about the static equilibrium under a constant
    /// V₀ (the DC bias of a `dc` drive, the peak of a periodic one), Hz; `None` past
    /// pull-in.
    pub natural_frequency_at_v0_hz: Option<f64>,
    /// Solver work.
    pub stats: SolverStats,
    /// Energy dissipated by the Maxwell branches and viscous damping over the run, J
    /// (whole film), and by the circuit's resistance and leakage; `None` for
    /// an elastic material driven by an ideal source.
    pub dissipated_energy_j: Option<f64>,
    /// The circuit's time constant, work and losses ([`crate::physics::circuit`]); `None` for
    /// an ideal source.
    pub circuit: Option<crate::physics::circuit::CircuitReport>,
    /// What makes a completed run's outputs less than trustworthy, in words (a
    /// fixed step that does not resolve the ring, an output grid that aliases it,
    /// a chaotic response).
    pub warnings: Vec<String>,
    /// The dynamic regime, λ₁ and the attractor's statistics ([`crate::run::regime`]);
    /// `None` for a failed run or with `lyapunov = off`.
    pub regime: Option<RegimeAnalysis>,
}

/// Fewest output samples per period of the fastest motion (the ring or the
/// dominant response) before trajectory.csv and the spectrum alias it.
pub const MIN_SAMPLES_PER_RING: f64 = 4.0;

/// The warnings of a completed run.
fn run_warnings(
    case: &Case,
    natural_frequency_hz: f64,
    ring_frequency_hz: f64,
    dominant: Option<f64>,
) -> Vec<String> {
    let mut w = Vec::new();
    let fnat = natural_frequency_hz;
    // The fastest of the local ring (the stiffest state passed through) and the
    // dominant response.
    let ring = ring_frequency_hz.max(dominant.unwrap_or(0.0));
    if case.solver.method == Method::Rk4 && case.solver.dt * ring * RK4_STEPS_PER_RING > 1.0 {
        w.push(format!(
            "the fixed step dt = {} s does not resolve the film's ring (up to {ring:.1} Hz where the film is stiffest, dt·f = {:.3}): RK4's numerical damping and phase error distort the response; use dt ≤ 1/(20 f) = {:.3e} s or an adaptive solver",
            crate::base::error::number(case.solver.dt),
            case.solver.dt * ring,
            1.0 / (RK4_STEPS_PER_RING * ring)
        ));
    }
    if let Some(p) = case.drive.period().filter(|p| *p > case.duration) {
        w.push(format!(
            "the run ({} s) is shorter than one drive period ({} s): the indicators are those of a step response (DC definitions), not of a periodic steady state",
            crate::base::error::number(case.duration),
            crate::base::error::number(p)
        ));
    }
    let fastest = fnat.max(dominant.unwrap_or(0.0));
    if fastest * case.output_step * MIN_SAMPLES_PER_RING > 1.0 {
        w.push(format!(
            "the output grid ({} s) has fewer than {MIN_SAMPLES_PER_RING} samples per period of the film's {fastest:.1} Hz motion: trajectory.csv and the spectrum alias it (the indicators come from the solver and are unaffected); use output_step ≤ {:.3e} s",
            crate::base::error::number(case.output_step),
            1.0 / (2.0 * MIN_SAMPLES_PER_RING * fastest)
        ));
    }
    w
}

/// Runs one case.
///
/// ```
/// use deasim::run::case::Case;
/// use deasim::run::simulate::simulate;
/// let mut case = Case::paper_baseline();
/// case.duration = 0.05;
/// let sim = simulate(&case).unwrap();
/// assert!(sim.status.is_ok());
/// assert!(sim.indicators.unwrap().lambda_min < 1.0 / 2.56);
/// ```
pub fn simulate(case: &Case) -> Result<Simulation> {
    case.validate()?;
    check_work(case)?;
    simulate_unchecked(case)
}

/// [`simulate`] of a valid case without the work check (the probe of
/// [`estimate_work`] itself).
fn simulate_unchecked(case: &Case) -> Result<Simulation> {
    dynamics::dispatch(case, Simulator)
}

/// The estimated work of a valid `case` before it runs ([`crate::run::work`]: the bound
/// T·f*·k, or above [`crate::run::work::MEASURE_ABOVE`] steps the rate of a probe run).
/// Errors: those of the case and of its probe.
pub fn estimate_work(case: &Case) -> Result<crate::run::work::WorkEstimate> {
    let ring_hz = match crate::run::work::bound(case)? {
        Ok(w) => return Ok(w),
        Err(ring_hz) => ring_hz,
    };
    if ring_hz.is_infinite() {
        // No turning point to bound the ring ([`check_work`] refuses such a case).
        return Ok(crate::run::work::WorkEstimate {
            steps: f64::INFINITY,
            ring_hz,
            measured: false,
            seconds_per_step: crate::run::work::SECONDS_PER_STEP,
        });
    }
    let probe = crate::run::work::probe_case(case, ring_hz);
    probe.validate()?;
    let started = std::time::Instant::now();
    let sim = simulate_unchecked(&probe)?;
    let ended = match sim.status {
        RunStatus::Ok => None,
        RunStatus::Failed { kind, time, .. } => Some((kind, time)),
    };
    Ok(crate::run::work::from_probe(
        case,
        &probe,
        ring_hz,
        sim.stats.accepted_steps + sim.stats.rejected_steps,
        ended,
        started.elapsed().as_secs_f64(),
    ))
}

/// Refuses a case whose estimated work exceeds its step budget `max_steps`
/// ([`crate::run::work::within_budget`]): such a run could only end as `too_many_steps`,
/// after an hour or more. Cheap for every case within budget: the bound T·f*·k
/// decides, and only a case whose bound is over the budget is measured by a probe
/// (so the refusal is never the bound's pessimism alone). [`simulate`] and
/// [`analyse_regime`] check this before they start; [`estimate_work`] gives the
/// estimate to announce.
pub fn check_work(case: &Case) -> Result<()> {
    let bound = crate::run::work::bound(case)?;
    if bound.as_ref().is_err_and(|ring| ring.is_infinite()) {
        return Err(Error::invalid(
            "voltage",
            &format!("{} V", crate::base::error::number(case.drive.amplitude())),
            &format!(
                "a step to this voltage (a nominal field of {:.1e} V/m, far past any breakdown field) squeezes the film below 1/1000 of its thickness without a turning point: no solver can follow its ring; lower the voltage or thicken the film",
                case.drive.amplitude().abs() / case.geometry.half_thickness()
            ),
        ));
    }
    let over = match bound {
        Ok(w) => w.steps > case.solver.max_steps as f64,
        Err(ring) => {
            case.duration * ring * crate::run::work::STEPS_PER_RING > case.solver.max_steps as f64
        }
    };
    if over {
        crate::run::work::within_budget(case, &estimate_work(case)?)?;
    }
    Ok(())
}

/// [`simulate`] for the model of a case, whatever its type and state size.
struct Simulator;

impl ModelVisitor for Simulator {
    type Output = Simulation;

    fn visit<M: DynamicModel<N>, const N: usize>(
        self,
        case: &Case,
        model: M,
    ) -> Result<Simulation> {
        let start = Start::new(&model, case)?;
        let settings = case.solver_settings();
        if let Some((plan, design)) = carried_plan(&model, case) {
            let (sol, tangent) =
                solve_carried(&model, case, (start.y0, start.grid, &start.marks), &plan)?;
            let run = sampled(&model, case, sol);
            let regime = run
                .status
                .is_ok()
                .then(|| regime::classify(&model, &tangent, &plan, &regime_settings(case)));
            return finish(case, run, design, design.natural_frequency_hz, regime);
        }
        let sol = match settings.method {
            Method::Dprkn12 => model
                .solve_nystrom(case.duration, start.grid, &settings, &start.marks)
                .unwrap_or_else(|| Err(crate::run::case::dprkn12_refusal("a model without one")))?,
            _ => solver::solve_marked(
                &model,
                start.y0,
                case.duration,
                start.grid,
                &settings,
                &start.marks,
            )?,
        };
        conclude(&model, case, sampled(&model, case, sol))
    }
}

/// Runs two cases, as [`simulate`] does each, but faster when both are elastic
/// equi-biaxial films solved by DOP853 (damped films, or a forced `solver = dop853`;
/// `auto` runs the undamped ones by DPRKN12, one at a time): their
/// integrations then advance in lockstep on one thread
/// ([`solver::solve_marked_pair`]), which overlaps the two chains of dependent
/// evaluations. The results are bit for bit those of two [`simulate`] calls.
pub fn simulate_pair(a: &Case, b: &Case) -> [Result<Simulation>; 2] {
    let prepare = |c: &Case| -> Result<(crate::physics::model::DeaModel, Start<2>)> {
        c.validate()?;
        check_work(c)?;
        let model =
            <crate::physics::model::DeaModel as crate::run::dynamics::DynamicModel<2>>::from_case(
                c,
            )?;
        let start = Start::new(&model, c)?;
        Ok((model, start))
    };
    if !(lockstep_able(a) && lockstep_able(b)) {
        return [simulate(a), simulate(b)];
    }
    match (prepare(a), prepare(b)) {
        (Ok((ma, sa)), Ok((mb, sb))) => {
            let [ra, rb] = solver::solve_marked_pair(
                (&ma, sa.y0, a.duration, sa.grid, &a.solver, &sa.marks),
                (&mb, sb.y0, b.duration, sb.grid, &b.solver, &sb.marks),
            );
            [
                ra.and_then(|sol| conclude(&ma, a, sampled(&ma, a, sol))),
                rb.and_then(|sol| conclude(&mb, b, sampled(&mb, b, sol))),
            ]
        }
        // The same errors as alone.
        _ => [simulate(a), simulate(b)],
    }
}

/// Whether a case's integrations can run in lockstep with others: an elastic
/// equi-biaxial film solved by DOP853 ([`Case::method`]).
fn lockstep_able(c: &Case) -> bool {
    c.method() == Method::Dop853 && c.model_kind() == ModelKind::Elastic
}

/// Runs `cases[i]` for every i of `order` (in that order: costliest first finishes
/// soonest) on all threads of the current rayon pool, and calls `done(i, result)` from
/// the worker thread as each case ends. The cases DOP853 runs (damped films, or a
/// forced `solver = dop853`) go four at a time in lockstep on each thread (their trial
/// steps interleaved stage by stage, as in [`solver::solve_marked_pair`] for two; a
/// lane takes the next case as soon as its own ends); the others (the DPRKN12 runs of
/// `solver = auto` on undamped films, whose steps gain nothing from lanes, and other
/// models and methods) run one at a time between them. Each result is bit for bit
/// that of [`simulate`]`(cases[i])`.
/// Once `stop` is set no new case starts; the running ones finish and are reported,
/// and `done` is never called for the cases that did not start. `order` may leave
/// cases out; any order gives the same results (the study engine puts the costliest
/// first, by ring periods × duration, so that the last to finish are short).
///
/// An index of `order` outside `cases`, or one given twice, is refused before any
/// work ([`Error::InvalidValue`]).
pub fn simulate_each(
    cases: &[&Case],
    order: &[usize],
    stop: &std::sync::atomic::AtomicBool,
    done: &(dyn Fn(usize, Result<Simulation>) + Sync),
) -> Result<()> {
    use rayon::prelude::*;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let mut seen = vec![false; cases.len()];
    for &i in order {
        match seen.get_mut(i) {
            Some(s) if !*s => *s = true,
            Some(_) => {
                return Err(Error::invalid(
                    "order",
                    &i.to_string(),
                    "names this case twice",
                ))
            }
            None => {
                return Err(Error::invalid(
                    "order",
                    &i.to_string(),
                    &format!("is not a case index (there are {} cases)", cases.len()),
                ))
            }
        }
    }
    // Models and starts up front (cheap), so that the lanes can borrow them.
    let prepared: Vec<Option<(crate::physics::model::DeaModel, Start<2>)>> = cases
        .par_iter()
        .map(|c| {
            lockstep_able(c)
                .then(|| -> Result<_> {
                    c.validate()?;
                    check_work(c)?;
                    let model =
                        <crate::physics::model::DeaModel as crate::run::dynamics::DynamicModel<
                            2,
                        >>::from_case(c)?;
                    let start = Start::new(&model, c)?;
                    Ok((model, start))
                })
                .and_then(Result::ok)
        })
        .collect();
    let cursor = AtomicUsize::new(0);
    rayon::broadcast(|_| {
        solver::solve_stream(
            || loop {
                if stop.load(Ordering::SeqCst) || crate::base::interrupt::requested() {
                    return None;
                }
                let i = *order.get(cursor.fetch_add(1, Ordering::SeqCst))?;
                match &prepared[i] {
                    Some((model, start)) => {
                        let c = cases[i];
                        return Some((
                            i,
                            model,
                            start.y0,
                            c.duration,
                            start.grid,
                            &c.solver,
                            &start.marks[..],
                        ));
                    }
                    // Another model or method, or an error: alone, as simulate does it.
                    None => done(i, simulate(cases[i])),
                }
            },
            |i, sol| {
                let (model, _) = prepared[i].as_ref().expect("a lane runs a prepared case");
                done(
                    i,
                    sol.and_then(|s| conclude(model, cases[i], sampled(model, cases[i], s))),
                );
            },
        );
    });
    Ok(())
}

/// The segments of the regime analysis when it is carried along the run itself: a
/// case solved by DPRKN12 with the analysis on (its separation then rides along
/// the run's steps as a passenger, [`crate::physics::constant_mass`], at the run's own
/// tolerances); `None` otherwise (a second run, [`crate::run::regime::analyse`]).
/// With the plan, the model's design quantities (its fₙ sets the segments).
fn carried_plan<M: DynamicModel<N>, const N: usize>(
    model: &M,
    case: &Case,
) -> Option<(regime::SegmentPlan, DesignQuantities)> {
    (case.method() == Method::Dprkn12 && case.lyapunov != LyapunovMode::Off).then(|| {
        let design = model.design_quantities(case.drive.amplitude());
        let plan = regime::SegmentPlan::new(
            case.duration,
            case.drive.period(),
            design.natural_frequency_hz,
        );
        (plan, design)
    })
}

/// The run of a case with its separation carried along ([`carried_plan`]), and the
/// tangent run it gives. The output `grid` and the indicators' `marks` do not change
/// a step, so the regime alone may leave them out.
fn solve_carried<M: DynamicModel<N>, const N: usize>(
    model: &M,
    case: &Case,
    (y0, grid, marks): ([f64; N], OutputGrid, &[f64]),
    plan: &regime::SegmentPlan,
) -> Result<(
    solver::Solution<N>,
    crate::numerics::lyapunov::TangentRun<N>,
)> {
    let probes = plan.ends()?;
    let (sol, samples, probe_evaluations) = model
        .solve_nystrom_separated(case.duration, grid, &case.solver_settings(), marks, &probes)
        .unwrap_or_else(|| Err(crate::run::case::dprkn12_refusal("a model without one")))?;
    let failure = match sol.termination {
        Termination::Completed => None,
        Termination::Failed(f) => Some(f),
    };
    // The run's steps (the resolution counts them), and the evaluations added.
    let stats = SolverStats {
        rhs_evaluations: probe_evaluations,
        ..sol.stats
    };
    let tangent = crate::numerics::lyapunov::carried_run(
        model,
        y0,
        &samples,
        &sol.turning_points,
        failure,
        stats,
    );
    Ok((sol, tangent))
}

/// The outputs of a run of `model` over `case` from its solution.
fn conclude<M: DynamicModel<N>, const N: usize>(
    model: &M,
    case: &Case,
    run: SampledRun,
) -> Result<Simulation> {
    let design = model.design_quantities(case.drive.amplitude());
    let regime = (run.status.is_ok() && case.lyapunov != LyapunovMode::Off)
        .then(|| {
            regime::analyse(
                model,
                model.initial_state(),
                case.duration,
                case.drive.period(),
                design.natural_frequency_hz,
                &regime_settings(case),
            )
        })
        .transpose()?;
    // What a fixed step must resolve: the stiffest state the film passes through.
    let ring_frequency_hz = if case.solver.method == Method::Rk4 {
        run.trajectory
            .lambda
            .iter()
            .map(|&l| model.local_frequency_hz(l))
            .fold(design.natural_frequency_hz, f64::max)
    } else {
        design.natural_frequency_hz
    };
    finish(case, run, design, ring_frequency_hz, regime)
}

/// The regime of `case` alone ([`crate::run::regime::analyse`] with
/// [`regime_settings`]), without the run that [`simulate`] makes for the
/// indicators: what a bifurcation diagram or a regime map needs of each point (its
/// stroboscopic samples, λ₁ and the attractor's statistics). `lyapunov = off` is
/// refused ([`Error::InvalidValue`]): it asks for no analysis.
pub fn analyse_regime(case: &Case) -> Result<RegimeAnalysis> {
    case.validate()?;
    if case.lyapunov == LyapunovMode::Off {
        return Err(Error::invalid(
            "lyapunov",
            "off",
            "the regime analysis was asked for with lyapunov = off: use estimate or precise",
        ));
    }
    check_work(case)?;
    dynamics::dispatch(case, RegimeOnly)
}

/// [`analyse_regime`] for the model of a case.
struct RegimeOnly;

impl ModelVisitor for RegimeOnly {
    type Output = RegimeAnalysis;

    fn visit<M: DynamicModel<N>, const N: usize>(
        self,
        case: &Case,
        model: M,
    ) -> Result<RegimeAnalysis> {
        let start = Start::new(&model, case)?;
        if let Some((plan, _)) = carried_plan(&model, case) {
            // Only the run's ends on the output grid, and no indicator marks.
            let grid = OutputGrid {
                step: case.duration,
                len: 2,
            };
            let (_, tangent) = solve_carried(&model, case, (start.y0, grid, &[]), &plan)?;
            return Ok(regime::classify(
                &model,
                &tangent,
                &plan,
                &regime_settings(case),
            ));
        }
        regime::analyse(
            &model,
            start.y0,
            case.duration,
            case.drive.period(),
            model
                .design_quantities(case.drive.amplitude())
                .natural_frequency_hz,
            &regime_settings(case),
        )
    }
}

/// The classification settings of a case's `lyapunov` mode: the estimate, or the
/// case's own adaptive solver (DOP853 at the default tolerances for an RK4 case).
/// A case solved by DPRKN12 carries its separation along the run itself, so in
/// either mode its analysis is at the run's own solver and tolerances.
pub fn regime_settings(case: &Case) -> RegimeSettings {
    if case.method() == Method::Dprkn12 {
        // Carried along the run itself, at its tolerances, whatever the mode.
        return RegimeSettings::with_solver(case.solver_settings());
    }
    match case.lyapunov {
        LyapunovMode::Precise => RegimeSettings::with_solver(if case.solver.method.is_adaptive() {
            case.solver_settings()
        } else {
            solver::SolverSettings {
                max_steps: case.solver.max_steps,
                ..solver::SolverSettings::default()
            }
        }),
        _ => RegimeSettings::estimate(),
    }
}

/// Indicators and spectrum of a sampled response, and the run's report;
/// `ring_frequency_hz` is the fastest local ring over the run (RK4 runs; else fₙ),
/// what a fixed step must resolve.
fn finish(
    case: &Case,
    run: SampledRun,
    design: DesignQuantities,
    ring_frequency_hz: f64,
    regime: Option<RegimeAnalysis>,
) -> Result<Simulation> {
    if let RunStatus::Failed {
        kind: FailureKind::Interrupted,
        ..
    } = run.status
    {
        return Err(Error::Interrupted);
    }
    let trajectory = run.trajectory;
    // A failure is classified by the ring about the rest state: near a genuine
    // pull-in the elastic stiffness at λ → 0 is large, but the film is collapsing.
    let status = classify(case, run.status, design.natural_frequency_hz);
    // A run that stopped early has no steady state: its numbers would describe a
    // truncated record, so none are reported (the status says why and when).
    let indicators = (status.is_ok() && trajectory.time.len() >= 3)
        .then(|| {
            indicators::compute_exact(
                &trajectory.time,
                &trajectory.lambda,
                &trajectory.dlambda_dt,
                case.drive.period(),
                &case.indicator_settings,
                &indicators::Extremes {
                    turning_points: &run.turning_points,
                    marks: &run.marks,
                    end: case.duration,
                },
            )
        })
        .transpose()?;
    // λ ≤ 0 is a collapsed film, never a result (the solvers reject such steps; this
    // guards the contract).
    if let Some(ind) = indicators.as_ref().filter(|i| i.lambda_min <= 0.0) {
        return Err(Error::invalid(
            "simulation",
            &format!("λmin = {}", ind.lambda_min),
            "internal: a completed run reached λ ≤ 0; please report this case",
        ));
    }
    // Half-open range [start, end): N·Δt is then the range's length, so a run of
    // whole drive periods puts the drive harmonics exactly on bins.
    let first = trajectory
        .time
        .partition_point(|&t| t < case.spectrum_start - 1e-9 * case.output_step);
    let last = trajectory.lambda.len().saturating_sub(1);
    let spectrum = (last >= first + 2)
        .then(|| {
            amplitude_spectrum(
                &trajectory.lambda[first..last],
                case.output_step,
                case.spectrum_window,
            )
        })
        .transpose()?;
    let dominant = spectrum
        .as_ref()
        .filter(|_| status.is_ok())
        .and_then(Spectrum::dominant);
    let critical = design.critical_voltage_v;
    // The field is the film's: behind a resistance, its voltage Φ (linear between
    // output samples at the turning points); else the drive's.
    let film_voltage = trajectory
        .electrical
        .as_ref()
        .map(|[phi, _]| phi.as_slice());
    let voltage_at = |t: f64| match film_voltage {
        Some(phi) => sampled_at(&trajectory.time, phi, t),
        None => case.drive.voltage(t),
    };
    let in_plane_max: Option<Vec<f64>> = trajectory
        .in_plane
        .as_ref()
        .map(|[a, b]| a.iter().zip(b).map(|(x, y)| x.max(*y)).collect());
    let limits = crate::physics::envelope::assess(
        &case.material,
        case.geometry.half_thickness(),
        &Response {
            time: &trajectory.time,
            lambda: &trajectory.lambda,
            voltage: film_voltage.unwrap_or(&trajectory.voltage),
            in_plane_max: in_plane_max.as_deref(),
            turning_points: &run.turning_points,
            voltage_at: &voltage_at,
            collapsed_at: match status {
                RunStatus::Failed {
                    kind: FailureKind::Collapsed,
                    time,
                    ..
                } => Some(time),
                _ => None,
            },
        },
        trajectory.in_plane.is_none() && case.material.maxwell().is_empty(),
        case.drive.amplitude().abs(),
        critical,
        design.dynamic_pull_in_voltage_v,
    );
    let physical = match &trajectory.in_plane {
        Some(_) => None,
        None => crate::run::physical::physical(
            case,
            &crate::run::physical::Series {
                time: &trajectory.time,
                lambda: &trajectory.lambda,
                dlambda_dt: &trajectory.dlambda_dt,
                voltage: &trajectory.voltage,
                electrical: trajectory
                    .electrical
                    .as_ref()
                    .map(|[phi, i]| (phi.as_slice(), i.as_slice())),
            },
            indicators.as_ref(),
        ),
    };
    Ok(Simulation {
        trajectory,
        physical,
        status,
        indicators,
        dominant,
        spectrum,
        prestress_pa: design.prestress_pa,
        dead_load_pa: design.dead_load_pa,
        natural_frequency_hz: design.natural_frequency_hz,
        critical_voltage_v: critical,
        natural_frequency_at_v0_hz: design.natural_frequency_at_v0_hz,
        exceeds_critical_voltage: critical.is_some_and(|vc| case.drive.amplitude().abs() > vc),
        dynamic_pull_in_voltage_v: design.dynamic_pull_in_voltage_v,
        dissipated_energy_j: run.dissipated,
        circuit: run.circuit,
        stats: run.stats,
        warnings: if status.is_ok() {
            let mut w = run_warnings(
                case,
                design.natural_frequency_hz,
                ring_frequency_hz,
                dominant.map(|d| d.frequency_hz),
            );
            w.extend(regime.as_ref().and_then(chaos_warning));
            w.extend(limit_warnings(&limits));
            w
        } else {
            Vec::new()
        },
        regime,
        limits,
    })
}

/// The warnings of a completed run that crossed a failure limit: its response past
/// that time is that of a film that has already failed.
fn limit_warnings(limits: &LimitReport) -> Vec<String> {
    limits
        .crossings
        .iter()
        .filter(|c| c.limit != crate::physics::envelope::Limit::PullIn)
        .map(|c| {
            format!(
                "{} at t = {:.6e} s ({}): the response after that time is of a film that has failed",
                c.limit.describe(),
                c.time,
                c.limit.name()
            )
        })
        .collect()
}

/// The warning of a chaotic run: its one-period indicators are one draw from the
/// attractor.
fn chaos_warning(r: &RegimeAnalysis) -> Option<String> {
    let l = r.lyapunov.filter(|_| r.regime == Regime::Chaotic)?;
    let spread = r
        .attractor
        .map(|a| {
            format!(
                "; over its last {} periods As ranges {:.4}–{:.4} (mean {:.4})",
                a.periods, a.steady_amplitude.min, a.steady_amplitude.max, a.steady_amplitude.mean
            )
        })
        .unwrap_or_default();
    Some(format!(
        "the response is chaotic (largest Lyapunov exponent {:.3} ± {:.3} /s: a 1e-10 difference grows to O(1) in about {:.2} s), so As, Mp, Ts, λmax and λmin of this run depend on the solver tolerance and are not reproducible{spread}",
        l.exponent,
        l.half_width,
        23.0 / l.exponent
    ))
}

/// Steps per period of the natural frequency below which a fixed-step RK4 run does
/// not resolve the film's ring: dt ≤ 1/(20 fₙ) keeps RK4's phase error per period
/// near 1e-5; its stability limit is dt·fₙ ≈ 0.45.
pub const RK4_STEPS_PER_RING: f64 = 20.0;

/// Names a fixed-step failure for what it is: when RK4's step does not resolve the
/// ring (dt > 1/(20 fₙ)) and a stage left the domain (λ ≤ 0, λ → ∞, NaN), the run
/// went numerically unstable — not a pull-in.
fn classify(case: &Case, status: RunStatus, natural_frequency_hz: f64) -> RunStatus {
    match status {
        RunStatus::Failed {
            kind: FailureKind::Collapsed | FailureKind::Diverged | FailureKind::NonFinite,
            time,
            lambda,
            dlambda_dt,
        } if case.solver.method == Method::Rk4
            && case.solver.dt * natural_frequency_hz * RK4_STEPS_PER_RING > 1.0 =>
        {
            RunStatus::Failed {
                kind: FailureKind::Unstable,
                time,
                lambda,
                dlambda_dt,
            }
        }
        s => s,
    }
}

/// `values` (sampled at the ascending `times`) at `t`, linear between samples and
/// held beyond them.
fn sampled_at(times: &[f64], values: &[f64], t: f64) -> f64 {
    let n = times.len().min(values.len());
    if n == 0 {
        return 0.0;
    }
    let i = times[..n].partition_point(|&x| x <= t);
    if i == 0 {
        values[0]
    } else if i >= n {
        values[n - 1]
    } else {
        let (t0, t1) = (times[i - 1], times[i]);
        let f = (t - t0) / (t1 - t0);
        values[i - 1] + f * (values[i] - values[i - 1])
    }
}

/// What [`simulate`] keeps of a solution of any state size.
struct SampledRun {
    trajectory: Trajectory,
    dissipated: Option<f64>,
    circuit: Option<crate::physics::circuit::CircuitReport>,
    status: RunStatus,
    stats: SolverStats,
    turning_points: Vec<solver::Observation>,
    marks: Vec<solver::Observation>,
}

/// What a run of a model over a case starts from: the output grid, the initial
/// state and the times at which the indicators read λ from the interpolant.
struct Start<const N: usize> {
    grid: OutputGrid,
    y0: [f64; N],
    marks: Vec<f64>,
}

impl<const N: usize> Start<N> {
    /// Checks that the initial state is inside the model's domain.
    fn new<M: DynamicModel<N>>(model: &M, case: &Case) -> Result<Self> {
        let grid = OutputGrid::covering(case.duration, case.output_step)?;
        let y0 = model.initial_state();
        if let Some(kind) = model.check(&y0) {
            return Err(Error::out_of_range(
                "prestretch",
                case.prestretch,
                &format!(
                    "gives an initial state outside the model's domain ({kind}: thickness stretch λ = {:e}); the pre-stretch must leave a film of finite, positive thickness",
                    model.observed(&y0)
                ),
            ));
        }
        let marks =
            indicators::window_marks(case.duration, case.drive.period(), &case.indicator_settings);
        Ok(Start { grid, y0, marks })
    }
}

/// Samples the response of a solution (λ and λ̇ read by
/// [`DynamicModel::thickness_stretch`]).
fn sampled<M: DynamicModel<N>, const N: usize>(
    model: &M,
    case: &Case,
    sol: solver::Solution<N>,
) -> SampledRun {
    let status = match sol.termination {
        Termination::Completed => RunStatus::Ok,
        Termination::Failed(f) => {
            let (lambda, dlambda_dt) = model.thickness_stretch(&f.state);
            RunStatus::Failed {
                kind: f.kind,
                time: f.time,
                lambda,
                dlambda_dt,
            }
        }
    };
    let (lambda, dlambda_dt) = sol
        .states
        .iter()
        .map(|y| model.thickness_stretch(y))
        .unzip();
    let trajectory = Trajectory {
        voltage: sol.times.iter().map(|&t| case.drive.voltage(t)).collect(),
        lambda,
        dlambda_dt,
        in_plane: M::GENERAL_BIAXIAL.then(|| {
            let (l1, l2) = sol
                .states
                .iter()
                .map(|y| model.in_plane_stretches(y))
                .unzip();
            [l1, l2]
        }),
        electrical: sol
            .states
            .first()
            .and_then(|y| model.electrical(y, 0.0))
            .map(|_| {
                let (phi, current) = sol
                    .states
                    .iter()
                    .zip(&sol.times)
                    .map(|(y, &t)| {
                        model
                            .electrical(y, case.drive.shape(t))
                            .expect("a model with a circuit reports it at every state")
                    })
                    .unzip();
                [phi, current]
            }),
        time: sol.times,
    };
    SampledRun {
        trajectory,
        dissipated: sol
            .states
            .last()
            .and_then(|y| model.dissipated_energy(y))
            .map(|d| crate::physics::model::BLOCKS_IN_FILM * d),
        circuit: sol.states.last().and_then(|y| model.circuit_report(y)),
        status,
        stats: sol.stats,
        turning_points: sol.turning_points,
        marks: sol.marks,
    }
}
