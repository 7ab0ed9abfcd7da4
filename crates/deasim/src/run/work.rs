//! How much work a run will be, known before it starts, and the refusal of a run
//! that would only exhaust its step budget.
//!
//! An adaptive solver takes a roughly fixed number of steps per period of the
//! fastest motion it must resolve. For the film that is its ring at the thinnest
//! state the drive can push it to, f* = [`crate::physics::model::DeaModel::stiffest_frequency_hz`]
//! (a thin film under a large field is squeezed to small λ, where a stiffening law
//! rings thousands of times faster than about its rest state). So
//!
//! N ≈ T · max(f*, f_drive) · k
//!
//! steps for a run of duration T, with k = [`STEPS_PER_RING`]. That bound is cheap
//! and pessimistic (the film spends little of each period at its thinnest); above
//! [`MEASURE_ABOVE`] steps the rate is measured instead: a probe run of the same case
//! over its first period (of the drive, or 200 of the ring), cut at
//! [`PROBE_STEPS`] steps, gives steps per simulated second, and N is that rate times
//! T. The probe is a separate run: nothing of the run itself changes.
//!
//! This module holds the estimate's parts; [`crate::run::simulate::check_work`] joins
//! them (it runs the probe) and refuses a case whose estimate exceeds its step budget
//! `max_steps` ([`crate::numerics::solver::SolverSettings::max_steps`], 1e8 unless raised):
//! such a run would end as `too_many_steps` after about an hour. A fixed-step RK4
//! run's count is exact (T/Δt) and checked by [`crate::run::case::Case::validate`].

use crate::base::error::{number, Error, Result};
use crate::numerics::solver::{FailureKind, Method};
use crate::run::case::Case;
use crate::run::regime::LyapunovMode;

/// Steps per period of the stiffest ring, an upper end of what the adaptive solvers
/// take at the default tolerances (measured on the paper's films: DPRKN12 0.7-23,
/// DOP853 19-57 steps per period of f*).
pub const STEPS_PER_RING: f64 = 60.0;
/// Above this many estimated steps the rate is measured by a probe run.
pub const MEASURE_ABOVE: f64 = 2e6;
/// The probe's step budget: at most about half a second of work.
pub const PROBE_STEPS: u64 = 50_000;
/// Seconds of one solver step on one thread where no probe measured it (about 15
/// right-hand-side evaluations of 60-130 ns); a probe times its own steps (up to
/// 10 µs a step for a film squeezed far outside its law's table).
pub const SECONDS_PER_STEP: f64 = 2e-6;
/// Runs estimated to take longer than this on one thread, s, are announced before
/// they start, with the estimate.
pub const ANNOUNCE_SECONDS: f64 = 30.0;

/// A run's estimated work.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkEstimate {
    /// Solver steps (accepted and rejected), estimated.
    pub steps: f64,
    /// The fastest ring the drive can make, Hz (f* above).
    pub ring_hz: f64,
    /// Whether `steps` was measured by a probe run (else the bound T·f*·k).
    pub measured: bool,
    /// Seconds of one step on one thread: the probe's own (wall clock), else
    /// [`SECONDS_PER_STEP`]. Only the wall-time estimate depends on it.
    pub seconds_per_step: f64,
}

impl WorkEstimate {
    /// The estimated wall time on one thread, s.
    pub fn seconds(&self) -> f64 {
        self.steps * self.seconds_per_step
    }

    /// Whether the run is long enough to be announced before it starts (above
    /// [`ANNOUNCE_SECONDS`] on one thread).
    pub fn worth_announcing(&self) -> bool {
        self.seconds() > ANNOUNCE_SECONDS
    }

    /// "about 2.1e8 solver steps (about 3.5 min on one thread)".
    pub fn describe(&self) -> String {
        format!(
            "about {:.1e} solver steps ({} on one thread)",
            self.steps,
            wall_time(self.seconds())
        )
    }
}

/// "40 s", "12 min", "3.1 h", "about 2 days".
pub fn wall_time(seconds: f64) -> String {
    if seconds < 120.0 {
        format!("about {seconds:.0} s")
    } else if seconds < 7200.0 {
        format!("about {:.0} min", seconds / 60.0)
    } else if seconds < 172_800.0 {
        format!("about {:.1} h", seconds / 3600.0)
    } else {
        format!("about {:.0} days", seconds / 86_400.0)
    }
}

/// The estimate of `case` without running anything: exact for RK4 (T/Δt), the
/// bound T·f*·k for an adaptive solver when it is at most [`MEASURE_ABOVE`] steps;
/// `Err(ring_hz)` when the bound is larger and a probe must measure the rate
/// ([`probe_case`], [`from_probe`]). Errors: those of the case's model.
pub fn bound(case: &Case) -> Result<std::result::Result<WorkEstimate, f64>> {
    let model = case.model()?;
    let drive_hz = if case.drive.period().is_some() {
        case.drive.frequency()
    } else {
        0.0
    };
    let ring_hz = model
        .stiffest_frequency_hz(case.drive.amplitude())
        .max(drive_hz);
    if case.solver.method == Method::Rk4 {
        return Ok(Ok(WorkEstimate {
            steps: (case.duration / case.solver.dt).ceil(),
            ring_hz,
            measured: false,
            seconds_per_step: SECONDS_PER_STEP / 4.0,
        }));
    }
    let steps = case.duration * ring_hz * STEPS_PER_RING;
    if steps > MEASURE_ABOVE {
        return Ok(Err(ring_hz));
    }
    Ok(Ok(WorkEstimate {
        steps,
        ring_hz,
        measured: false,
        seconds_per_step: SECONDS_PER_STEP,
    }))
}

/// The probe of `case`: the same case over its first period (of the drive, or 200
/// of the ring `ring_hz` for a DC drive), without the regime analysis, with a few
/// output samples and a step budget of [`PROBE_STEPS`].
pub fn probe_case(case: &Case, ring_hz: f64) -> Case {
    let window = match case.drive.period() {
        Some(p) => p,
        None => 200.0 / ring_hz,
    }
    .min(case.duration);
    let mut p = case.clone();
    p.duration = window;
    // A few samples: the probe counts steps, it keeps no trajectory.
    p.output_step = window / 16.0;
    p.lyapunov = LyapunovMode::Off;
    p.solver.max_steps = PROBE_STEPS;
    p
}

/// The estimate of `case` from its probe's run: `steps` taken (accepted and
/// rejected), how it ended (`None` when it reached its end; else the failure and the
/// time it reached) and its wall time `elapsed`, s. A probe cut by its budget gives
/// the rate steps / time reached, times the duration; one that failed otherwise
/// (a collapse) gives its own steps, since the run ends there too.
pub fn from_probe(
    case: &Case,
    probe: &Case,
    ring_hz: f64,
    steps: u64,
    ended: Option<(FailureKind, f64)>,
    elapsed: f64,
) -> WorkEstimate {
    let taken = steps as f64;
    let steps = match ended {
        None => taken / probe.duration * case.duration,
        Some((FailureKind::TooManySteps, reached)) if reached > 0.0 => {
            taken / reached * case.duration
        }
        // Not even a step's worth of time within the probe's budget.
        Some((FailureKind::TooManySteps, _)) => f64::INFINITY,
        Some(_) => taken,
    };
    WorkEstimate {
        steps,
        ring_hz,
        measured: true,
        seconds_per_step: (elapsed / taken.max(1.0)).max(SECONDS_PER_STEP / 4.0),
    }
}

/// Refuses `case` when its estimate `w` exceeds its step budget `max_steps`
/// ([`Error::InvalidValue`] naming `duration`, the estimate, the ring and how to
/// raise the budget): such a run could only end as `too_many_steps`. The message
/// depends on the steps only (no wall time), so records that keep it are the same
/// bits on every run.
pub fn within_budget(case: &Case, w: &WorkEstimate) -> Result<()> {
    if w.steps > case.solver.max_steps as f64 {
        return Err(Error::invalid(
            "duration",
            &format!("{} s", number(case.duration)),
            &format!(
                "this run needs about {:.1e} solver steps (the film rings at up to {:.3e} Hz at the thinnest state the drive pushes it to), more than the step budget max_steps = {}: it would only stop as too_many_steps, after an hour or more; shorten the duration, lower the voltage or thicken the film, or raise max_steps (--max-steps) if you mean it",
                w.steps,
                w.ring_hz,
                case.solver.max_steps,
            ),
        ));
    }
    Ok(())
}
