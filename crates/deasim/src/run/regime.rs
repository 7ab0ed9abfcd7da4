//! The dynamic regime of a run — steady, periodic, quasi-periodic or chaotic — and
//! statistics of its attractor.
//!
//! # Method
//! The separation δy of the variational equations ([`crate::numerics::lyapunov`]) is followed
//! over segments that end on the stroboscopic times t_j = jT of a drive of period T
//! (a segment may be a fraction T/m of a period, so that each spans at most
//! [`MAX_RINGS_PER_SEGMENT`] ring periods 1/fₙ; [`SegmentPlan`]), in one of two ways:
//!
//! - **carried along the run** ([`classify`] of [`crate::numerics::lyapunov::carried_run`]) for
//!   a case solved by DPRKN12 (the undamped film, [`crate::physics::constant_mass`]): the
//!   separation δξ rides along the run's own steps as a passenger, never changing
//!   them, and is sampled at the segment ends at the method's full order. The
//!   analysis is then at the run's tolerances in either mode, and costs a fraction
//!   of the run (the passenger's arithmetic), not a second run;
//! - **a second integration** ([`analyse`]) otherwise: the case and its separation
//!   by DOP853, segment by segment, at the estimate's or the case's tolerances.
//!
//! Either gives:
//!
//! - the largest Lyapunov exponent λ₁ with a 95 % confidence half-width h over the
//!   window after the transient ([`crate::numerics::lyapunov::LyapunovSettings::transient_fraction`]);
//! - the stroboscopic (Poincaré) samples (λ(t_j), λ̇(t_j)) of the drive's period;
//! - the extremes of λ in every period, hence the attractor's statistics.
//!
//! # Classification (in this order)
//! 1. **chaotic**: λ₁ − h > 0, λ₁ · (window length) ≥ [`RegimeSettings::min_e_folds`]
//!    — the separation grew exponentially, by more than e^6 ≈ 400 over the window,
//!    which the polynomial growth of a ring or a torus never does (a linear shear
//!    gives ln 4 ≈ 1.4 over the window [T/4, T]) — and λ₁ − h above the
//!    resolution of the tangent run, [`DRIFT_FACTOR`] · rtol · (steps per second):
//!    a non-symplectic solver's own error makes a separation drift exponentially
//!    too, at a rate that grows with the steps taken. Growth above the first two
//!    thresholds but below the resolution is **undetermined**, with the advice to
//!    re-run at the case's own tolerance (`lyapunov = precise`).
//! 2. Periodic drive: **periodic** (with multiple k, a k-cycle of the stroboscopic
//!    map, k ≤ [`RegimeSettings::max_cycle`]) when every stroboscopic sample of the
//!    last half of the run returns after k drive periods to within
//!    [`RegimeSettings::cycle_tolerance`] of the motion's amplitude A (both λ and
//!    λ̇T/(2π) measured in units of A = half the range of λ over the window);
//!    else **transient** when λ₁ + h < 0 and the separation shrank by at least
//!    [`RegimeSettings::min_contraction_e_folds`] e-foldings over the window
//!    (attracted to a locked response it has not reached within the run); else **quasi-periodic** (λ₁ ≈ 0: the undamped
//!    film's free ring beside the forced response, two incommensurate frequencies).
//!    With fewer than 2·2 periods in the last half of the run no cycle can be
//!    tested: **undetermined** unless chaotic. A positive λ₁ − h that grew by fewer
//!    e-folds than [`RegimeSettings::min_e_folds`] leaves the regime regular (a ring
//!    or torus may grow that much polynomially), with a note to run longer from
//!    [`NOTED_E_FOLDS`] on.
//! 3. Aperiodic drive (DC, or a period longer than the run): **steady** when
//!    attracted as above (to an equilibrium); else **periodic** for a film of one
//!    degree of freedom (a bounded, non-chaotic orbit of a 2-D autonomous system is
//!    a closed ring: Poincaré–Bendixson) and **quasi-periodic** for the 2-DOF model.
//!
//! # Attractor statistics
//! Over the drive periods of the window (aperiodic drives: its segments),
//! As_j = (max λ − min λ)/2, λmax_j and λmin_j of each; their minimum, mean and
//! maximum. For a chaotic run these, not the last period's As, describe the
//! response: the last period is one draw from the attractor, and which one depends
//! on the tolerance.

use crate::base::error::Result;
use crate::numerics::lyapunov::{self, Linearised, LyapunovEstimate, LyapunovSettings, Segment};
use crate::numerics::solver::{SolverSettings, SolverStats, Termination};
use std::fmt;

/// How a run's regime is analysed (the case key `lyapunov`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LyapunovMode {
    /// A second run with the separation at rtol 1e-6 / atol 1e-8
    /// ([`RegimeSettings::estimate`]): classifies and estimates λ₁ to a few
    /// per cent. A case solved by DPRKN12 carries its separation along the run
    /// itself instead, at the run's tolerances (module docs).
    Estimate,
    /// The second run at the case's own solver tolerances (carried along the run,
    /// as for [`LyapunovMode::Estimate`], for a case solved by DPRKN12).
    Precise,
    /// No analysis: the regime is not reported.
    Off,
}

impl LyapunovMode {
    /// All modes.
    pub const ALL: [LyapunovMode; 3] = [
        LyapunovMode::Estimate,
        LyapunovMode::Precise,
        LyapunovMode::Off,
    ];

    /// The name in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            LyapunovMode::Estimate => "estimate",
            LyapunovMode::Precise => "precise",
            LyapunovMode::Off => "off",
        }
    }
}

impl std::str::FromStr for LyapunovMode {
    type Err = crate::base::error::Error;
    fn from_str(s: &str) -> Result<Self> {
        let lower = s.trim().to_ascii_lowercase();
        LyapunovMode::ALL
            .into_iter()
            .find(|m| m.name() == lower)
            .ok_or_else(|| {
                crate::base::error::Error::invalid(
                    "lyapunov",
                    s,
                    "expected one of estimate, precise, off",
                )
            })
    }
}

/// E-folds of growth (short of [`RegimeSettings::min_e_folds`]) from which a
/// regular run carries a note to run longer: beyond the ln 4 ≈ 1.4 a linear shear
/// gives over the window.
pub const NOTED_E_FOLDS: f64 = 2.0;

/// Most ring periods 1/fₙ a segment of the tangent run spans (the separation is
/// renormalised at least this often).
pub const MAX_RINGS_PER_SEGMENT: f64 = 20.0;

/// Fewest segments of a tangent run (for the confidence interval's blocks).
pub const MIN_SEGMENTS: f64 = 64.0;

/// The regime of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Regime {
    /// Attracted to an equilibrium (aperiodic drive, λ₁ < 0).
    Steady,
    /// Periodic: locked to the drive with a cycle of `multiple` drive periods, or
    /// (aperiodic drive) a free ring of a one-degree-of-freedom film.
    Periodic {
        /// k of the k-cycle of the stroboscopic map (1 for an aperiodic drive).
        multiple: usize,
    },
    /// Regular but not periodic (λ₁ ≈ 0): the free ring beside the forced response.
    QuasiPeriodic,
    /// λ₁ > 0 with confidence: the indicators of one period are one draw from the
    /// attractor; read its statistics instead.
    Chaotic,
    /// Attracted (λ₁ < 0) to a periodic response that the run ends before reaching.
    Transient,
    /// Too few drive periods to test for a cycle, and not chaotic.
    Undetermined,
}

impl Regime {
    /// The word written to files (`periodic`, `quasi_periodic`, …).
    pub fn name(self) -> &'static str {
        match self {
            Regime::Steady => "steady",
            Regime::Periodic { .. } => "periodic",
            Regime::QuasiPeriodic => "quasi_periodic",
            Regime::Chaotic => "chaotic",
            Regime::Transient => "transient",
            Regime::Undetermined => "undetermined",
        }
    }

    /// k of a periodic regime's k-cycle, else `None`.
    pub fn multiple(self) -> Option<usize> {
        match self {
            Regime::Periodic { multiple } => Some(multiple),
            _ => None,
        }
    }
}

impl fmt::Display for Regime {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Regime::Periodic { multiple } if *multiple > 1 => write!(f, "periodic ({multiple}T)"),
            r => f.write_str(&r.name().replace('_', "-")),
        }
    }
}

/// Tunable parts of the classification.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegimeSettings {
    /// The Lyapunov exponent's solver, transient and blocks.
    pub lyapunov: LyapunovSettings,
    /// Largest k of a k-cycle looked for. Default 16.
    pub max_cycle: usize,
    /// Largest return distance of a cycle, in units of the motion's amplitude.
    /// Default 1e-3.
    pub cycle_tolerance: f64,
    /// Fewest e-foldings of the separation over the window for chaos. Default 6.
    pub min_e_folds: f64,
    /// Fewest e-foldings the separation must shrink by over the window for a run
    /// to count as attracted (steady, or transient towards a locked response).
    /// Default 1: an undamped film's exponent cannot be negative (its flow keeps
    /// phase-space volume), and a nearly isochronous ring's estimate can come out
    /// at −1e-5 /s with an even narrower interval.
    pub min_contraction_e_folds: f64,
}

impl Default for RegimeSettings {
    /// [`RegimeSettings::estimate`].
    fn default() -> Self {
        RegimeSettings::estimate()
    }
}

impl RegimeSettings {
    /// The estimate of [`LyapunovMode::Estimate`]: DOP853 at rtol 1e-6,
    /// atol 1e-8. Over the manual's cases it gives the same regime as rtol 1e-10
    /// and λ₁ of the chaotic corner within its confidence interval (tested).
    pub fn estimate() -> Self {
        RegimeSettings::with_solver(SolverSettings {
            rtol: 1e-6,
            atol: 1e-8,
            ..SolverSettings::default()
        })
    }

    /// The classification with the tangent run solved by `solver`.
    pub fn with_solver(solver: SolverSettings) -> Self {
        RegimeSettings {
            lyapunov: LyapunovSettings {
                solver,
                ..LyapunovSettings::default()
            },
            max_cycle: 16,
            cycle_tolerance: 1e-3,
            min_e_folds: 6.0,
            min_contraction_e_folds: 1.0,
        }
    }
}

/// Minimum, mean and maximum of a quantity over the attractor's periods.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    /// Smallest value.
    pub min: f64,
    /// Mean.
    pub mean: f64,
    /// Largest value.
    pub max: f64,
}

impl Spread {
    fn of(values: impl Iterator<Item = f64>) -> Option<Spread> {
        let (mut n, mut sum, mut min, mut max) = (0usize, 0.0, f64::INFINITY, f64::NEG_INFINITY);
        for v in values {
            n += 1;
            sum += v;
            min = min.min(v);
            max = max.max(v);
        }
        (n > 0).then(|| Spread {
            min,
            mean: sum / n as f64,
            max,
        })
    }
}

/// Statistics of the response over the periods of the measurement window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttractorStatistics {
    /// Periods (drive periods, or segments of an aperiodic drive) measured.
    pub periods: usize,
    /// Their length, s.
    pub period: f64,
    /// The half-range As_j of λ in each period.
    pub steady_amplitude: Spread,
    /// The largest λ of each period.
    pub lambda_max: Spread,
    /// The smallest λ of each period.
    pub lambda_min: Spread,
}

/// A stroboscopic (Poincaré) sample: the state's observed λ and its rate at t = jT.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Strobe {
    /// t_j, s.
    pub time: f64,
    /// λ(t_j).
    pub lambda: f64,
    /// λ̇(t_j), 1/s.
    pub rate: f64,
}

/// The regime of a run and what it was decided from.
#[derive(Debug, Clone, PartialEq)]
pub struct RegimeAnalysis {
    /// The regime.
    pub regime: Regime,
    /// λ₁ (`None` when the tangent run failed or was too short).
    pub lyapunov: Option<LyapunovEstimate>,
    /// Statistics of the attractor (`None` without a measured period).
    pub attractor: Option<AttractorStatistics>,
    /// The stroboscopic samples at every drive period of the run (empty for an
    /// aperiodic drive).
    pub strobes: Vec<Strobe>,
    /// The largest return distance of the cycle found (or of the 1-cycle), in
    /// units of the amplitude; `None` without a cycle test.
    pub cycle_error: Option<f64>,
    /// Why the regime is undetermined or the tangent run ended early.
    pub note: Option<String>,
    /// The smallest λ₁ this analysis tells from the drift its solver's own errors
    /// add to the separation's growth, 1/s ([`DRIFT_FACTOR`] · rtol · accepted
    /// steps per second).
    pub resolution: f64,
    /// Work of the tangent run. Carried along the run ([`RegimeAnalysis::carried`]):
    /// the run's own steps, and only the evaluations the analysis added (those of its
    /// probes; the run's are the run's).
    pub stats: SolverStats,
    /// Whether the separation rode along the run itself ([`classify`] of
    /// [`lyapunov::carried_run`]) rather than a second run.
    pub carried: bool,
}

/// The drift of the separation's growth rate that a non-symplectic solver's own
/// error adds, per unit of rtol·(accepted steps per second), with a margin:
/// measured up to 35 on a 1.3 kHz ring followed over 20,000 periods (L₀ = 5 mm,
/// H₀ = 0.2 mm, 10 kV square at 0.2 Hz, VHB4910, λₚ = 1.2, whose estimate is
/// 0.59 /s at rtol 1e-6 and 0.124 /s — the ln 4 / window of a linear shear — at
/// rtol 1e-7 to 1e-9).
///
/// A separation carried along a DPRKN12 run in ξ drifts less: on the same ring over
/// 15 s its estimate is the shear's 0.12 /s at rtol 1e-8 to 1e-11 and within its
/// half-width of that at 1e-6 and 1e-7 (−0.03 ± 0.50, 0.17 ± 0.15 /s), so the same
/// factor is a conservative bound there.
pub const DRIFT_FACTOR: f64 = 100.0;

/// The regime of `system` from y(0) = `y0` over [0, `end`] under a drive of period
/// `period` (`None`: aperiodic), with `ring_hz` the film's ring frequency (for the
/// segment length).
pub fn analyse<S: Linearised<N>, const N: usize>(
    system: &S,
    y0: [f64; N],
    end: f64,
    period: Option<f64>,
    ring_hz: f64,
    settings: &RegimeSettings,
) -> Result<RegimeAnalysis> {
    let plan = SegmentPlan::new(end, period, ring_hz);
    let run = lyapunov::tangent_run(system, y0, end, plan.segment, &settings.lyapunov.solver)?;
    Ok(classify(system, &run, &plan, settings))
}

/// How a run of length `end` is cut into Benettin's segments (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentPlan {
    /// The run's length, s.
    pub end: f64,
    /// The drive's period, if it fits in the run, s.
    pub period: Option<f64>,
    /// A segment's length τ (T/m for a periodic drive), s.
    pub segment: f64,
    /// Segments m per drive period (1 for an aperiodic drive).
    pub per_period: usize,
}

impl SegmentPlan {
    /// The segments of a run of length `end` under a drive of period `period`
    /// (`None`: aperiodic) for a film ringing at `ring_hz`: each spans at most
    /// [`MAX_RINGS_PER_SEGMENT`] ring periods, there are at least [`MIN_SEGMENTS`],
    /// and a periodic drive's period is a whole number of them.
    pub fn new(end: f64, period: Option<f64>, ring_hz: f64) -> Self {
        let period = period.filter(|p| *p <= end * (1.0 + 1e-9));
        let ring = if ring_hz.is_finite() && ring_hz > 0.0 {
            1.0 / ring_hz
        } else {
            end
        };
        let longest = (MAX_RINGS_PER_SEGMENT * ring).min(end / MIN_SEGMENTS);
        let (segment, per_period) = match period {
            Some(p) => {
                let m = (p / longest).ceil().max(1.0);
                (p / m, m as usize)
            }
            None => (longest, 1),
        };
        SegmentPlan {
            end,
            period,
            segment,
            per_period,
        }
    }

    /// The segments' ends ([`lyapunov::segment_ends`]).
    ///
    /// Errors: those of [`lyapunov::segment_ends`].
    pub fn ends(&self) -> Result<Vec<f64>> {
        lyapunov::segment_ends(self.end, self.segment)
    }
}

/// The regime from a tangent run over the segments of `plan` (from
/// [`lyapunov::tangent_run`], or from a separation carried along the run itself,
/// [`lyapunov::carried_run`]), whose solver `settings.lyapunov.solver` names.
pub fn classify<S: Linearised<N>, const N: usize>(
    system: &S,
    run: &lyapunov::TangentRun<N>,
    plan: &SegmentPlan,
    settings: &RegimeSettings,
) -> RegimeAnalysis {
    let (end, period, segment, per_period) = (plan.end, plan.period, plan.segment, plan.per_period);
    let mut out = RegimeAnalysis {
        regime: Regime::Undetermined,
        lyapunov: None,
        attractor: None,
        strobes: Vec::new(),
        cycle_error: None,
        note: None,
        resolution: DRIFT_FACTOR * settings.lyapunov.solver.rtol * run.stats.accepted_steps as f64
            / end,
        stats: run.stats,
        carried: run.carried,
    };
    if let Termination::Failed(f) = run.termination {
        out.note = Some(format!(
            "the tangent run ({} at rtol {:e}) ended at t = {} s: {}",
            settings.lyapunov.solver.method,
            settings.lyapunov.solver.rtol,
            crate::base::error::number(f.time),
            f.kind
        ));
        return out;
    }
    out.lyapunov = lyapunov::estimate(&run.segments, end, &settings.lyapunov);
    // Periods: groups of `per_period` segments.
    let from = settings.lyapunov.transient_fraction.clamp(0.0, 0.95) * end;
    let periods: Vec<&[Segment<N>]> = run.segments.chunks_exact(per_period).collect();
    let window: Vec<(f64, f64)> = periods
        .iter()
        .filter(|p| p[0].start >= from - 1e-12 * end)
        .map(|p| {
            p.iter()
                .fold((f64::NEG_INFINITY, f64::INFINITY), |(hi, lo), s| {
                    (hi.max(s.extremes.0), lo.min(s.extremes.1))
                })
        })
        .collect();
    out.attractor = (!window.is_empty()).then(|| AttractorStatistics {
        periods: window.len(),
        period: period.unwrap_or(segment),
        steady_amplitude: Spread::of(window.iter().map(|(hi, lo)| 0.5 * (hi - lo))).unwrap(),
        lambda_max: Spread::of(window.iter().map(|w| w.0)).unwrap(),
        lambda_min: Spread::of(window.iter().map(|w| w.1)).unwrap(),
    });
    let growing = out
        .lyapunov
        .is_some_and(|l| l.exponent - l.half_width > 0.0 && l.e_folds() >= settings.min_e_folds);
    let chaotic = growing
        && out
            .lyapunov
            .is_some_and(|l| l.exponent - l.half_width > out.resolution);
    // Growth that the solver's own drift could explain: not a verdict.
    let unresolved = growing && !chaotic;
    // Growth beyond a shear's ln 4 but too short to call: said, not hidden.
    let short_growth = out.lyapunov.filter(|l| {
        l.exponent - l.half_width > 0.0
            && l.e_folds() >= NOTED_E_FOLDS
            && l.e_folds() < settings.min_e_folds
    });
    let attracted = out.lyapunov.is_some_and(|l| {
        l.exponent + l.half_width < 0.0 && l.e_folds() <= -settings.min_contraction_e_folds
    });
    if let Some(p) = period {
        let strobe = |s: &Segment<N>| {
            let dy = system.rhs(s.end, &s.state, system.piece(s.end));
            Strobe {
                time: s.end,
                lambda: system.observed(&s.state),
                rate: system.observed_rate(&s.state, &dy),
            }
        };
        out.strobes = periods.iter().map(|p| strobe(&p[per_period - 1])).collect();
        let amplitude = out
            .attractor
            .map_or(0.0, |a| 0.5 * (a.lambda_max.max - a.lambda_min.min));
        let last_half: Vec<Strobe> = out
            .strobes
            .iter()
            .copied()
            .filter(|s| s.time >= 0.5 * end - 1e-9 * end)
            .collect();
        out.regime = if chaotic {
            Regime::Chaotic
        } else if unresolved {
            out.note = Some(unresolved_note(&out, settings));
            Regime::Undetermined
        } else if last_half.len() < 4 {
            out.note = Some(format!(
                "{} drive periods in the last half of the run: too few to test for a cycle (run longer)",
                last_half.len()
            ));
            Regime::Undetermined
        } else {
            let (k, err) = cycle(
                &last_half,
                amplitude,
                p,
                settings.max_cycle,
                settings.cycle_tolerance,
            );
            out.cycle_error = Some(err);
            if err <= settings.cycle_tolerance {
                Regime::Periodic { multiple: k }
            } else if attracted {
                Regime::Transient
            } else {
                Regime::QuasiPeriodic
            }
        };
    } else {
        out.regime = if chaotic {
            Regime::Chaotic
        } else if unresolved {
            out.note = Some(unresolved_note(&out, settings));
            Regime::Undetermined
        } else if out.lyapunov.is_none() {
            out.note = Some("too few segments after the transient for an exponent".into());
            Regime::Undetermined
        } else if attracted {
            Regime::Steady
        } else if N == 2 {
            Regime::Periodic { multiple: 1 }
        } else {
            Regime::QuasiPeriodic
        };
    }
    if let (Some(l), None) = (short_growth, &out.note) {
        out.note = Some(format!(
            "the separation grew at {:.3} ± {:.3} /s, but by only {:.1} e-folds over the window ({} are needed to call it chaotic): a ring or torus grows polynomially, chaos exponentially; run longer to tell",
            l.exponent,
            l.half_width,
            l.e_folds(),
            settings.min_e_folds
        ));
    }
    out
}

/// Why a growing separation is no verdict.
fn unresolved_note(out: &RegimeAnalysis, settings: &RegimeSettings) -> String {
    let l = out.lyapunov.expect("a growing separation has an estimate");
    format!(
        "the separation grew at {:.3} ± {:.3} /s, within what the tangent run's own error can add at rtol {:e} ({:.3} /s over its {} steps): {}",
        l.exponent,
        l.half_width,
        settings.lyapunov.solver.rtol,
        out.resolution,
        out.stats.accepted_steps,
        if settings.lyapunov.solver.method == crate::numerics::solver::Method::Dprkn12 {
            // Carried along the run: already at the run's tolerances.
            "run at a smaller rtol to tell chaos from solver drift"
        } else {
            "run with lyapunov = precise to tell chaos from solver drift"
        }
    )
}

/// The smallest k ≤ `max_cycle` (and ≤ half the samples) whose return distance
/// max_i d(s_i, s_{i+k}) is least, with that distance in units of `amplitude`:
/// the first k within `tolerance` wins; failing that, the k of least distance.
/// (An amplitude below 1e-10·|λ| counts as 1e-10·|λ|.)
fn cycle(
    samples: &[Strobe],
    amplitude: f64,
    period: f64,
    max_cycle: usize,
    tolerance: f64,
) -> (usize, f64) {
    // A film at rest (a damped square drive: w² is constant) has no amplitude; its
    // strobes then differ by the rounding of the right-hand side, which the floor of
    // 1e-10·|λ| (the studies' rtol: motion below it is not resolved) keeps out of
    // the verdict.
    let scale = amplitude.max(1e-10 * samples[0].lambda.abs().max(1.0));
    let omega = 2.0 * std::f64::consts::PI / period;
    let mut best = (1, f64::INFINITY);
    for k in 1..=max_cycle.min(samples.len() / 2) {
        let err = samples
            .iter()
            .zip(&samples[k..])
            .map(|(a, b)| {
                ((a.lambda - b.lambda).abs()).max((a.rate - b.rate).abs() / omega) / scale
            })
            .fold(0.0, f64::max);
        if err <= tolerance {
            return (k, err);
        }
        if err < best.1 {
            best = (k, err);
        }
    }
    best
}
