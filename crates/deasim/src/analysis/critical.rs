//! The critical amplitude of a drive: the smallest V₀ whose run pulls the film in.
//!
//! The energy method of [`crate::physics::envelope::dynamic_pull_in`] gives the critical
//! *step* V_d in closed form. A periodic drive has none: whether the film survives
//! V(t) = V₀w(t) over the run depends on the resonance, the waveform and the
//! duration. [`critical_amplitude`] finds it by simulation: it runs the case at n
//! amplitudes V_max·k/n (k = 1…n, in parallel), takes the first that pulls in (the
//! run ends `collapsed`: λ → 0), and bisects between it and the one before to a
//! relative width `rel_tol`. Every run is the case as given (its waveform, frequency,
//! duration, preload, damping and circuit), with the regime analysis off.
//!
//! Survival need not be monotone in V₀ (a resonance may pull a film in at one
//! amplitude and spare it at a larger one that detunes it), so the result is the
//! lowest transition the scan resolves: amplitudes below `V_max/n` that pull in
//! between two that survive are not seen. For a `dc` drive it is the dynamic pull-in
//! of the step (tested against the energy method).

use crate::base::error::{Error, Result};
use crate::numerics::solver::FailureKind;
use crate::physics::drive::Drive;
use crate::run::case::Case;
use crate::run::regime::LyapunovMode;
use crate::run::simulate::{simulate, RunStatus};

/// Most amplitudes of the scan.
pub const MAX_SCAN_POINTS: usize = 1000;

/// What [`critical_amplitude`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct CriticalAmplitude {
    /// The critical amplitude (the middle of the final bracket), V; `None` when no
    /// amplitude up to V_max pulls the film in.
    pub voltage_v: Option<f64>,
    /// The largest amplitude known to survive (the bracket's low end), V.
    pub survives_v: f64,
    /// The smallest amplitude known to pull in (the bracket's high end), V.
    pub pulls_in_v: Option<f64>,
    /// When the run at `pulls_in_v` collapsed, s.
    pub pull_in_time_s: Option<f64>,
    /// The scan: each amplitude, V, and whether its run pulled in.
    pub scan: Vec<(f64, bool)>,
    /// Runs made (scan and bisection).
    pub runs: usize,
}

/// Whether the run of `case` at amplitude `v` pulls the film in, and when; any
/// other failure is an error (it says nothing about pull-in).
fn pulls_in(case: &Case, v: f64) -> Result<Option<f64>> {
    let mut c = case.clone();
    c.drive = Drive::new(case.drive.waveform(), v, case.drive.frequency())?;
    c.lyapunov = LyapunovMode::Off;
    match simulate(&c)?.status {
        RunStatus::Ok => Ok(None),
        RunStatus::Failed {
            kind: FailureKind::Collapsed,
            time,
            ..
        } => Ok(Some(time)),
        RunStatus::Failed { kind, time, .. } => Err(Error::invalid(
            "voltage",
            &crate::base::error::number(v),
            &format!(
                "the run at this amplitude failed at t = {time:e} s ({kind}), not by pull-in: the critical amplitude cannot be bracketed (try an adaptive solver, a larger max_steps or a smaller maximum)"
            ),
        )),
    }
}

/// The critical amplitude of `case`'s drive in (0, `max_voltage`] (module
/// documentation): a scan of `scan_points` amplitudes, then bisection to a bracket
/// narrower than `rel_tol` of its high end. Refused: `max_voltage` not positive
/// and finite, `scan_points` outside 1…[`MAX_SCAN_POINTS`], `rel_tol` outside
/// [1e-12, 0.5]. Deterministic whatever the thread count.
pub fn critical_amplitude(
    case: &Case,
    max_voltage: f64,
    scan_points: usize,
    rel_tol: f64,
) -> Result<CriticalAmplitude> {
    use rayon::prelude::*;
    case.validate()?;
    if !(max_voltage.is_finite() && max_voltage > 0.0) {
        return Err(Error::out_of_range(
            "voltage",
            max_voltage,
            "the largest amplitude to try must be finite and > 0",
        ));
    }
    if !(1..=MAX_SCAN_POINTS).contains(&scan_points) {
        return Err(Error::out_of_range(
            "scan_points",
            scan_points as f64,
            "must be 1 to 1000",
        ));
    }
    if !(1e-12..=0.5).contains(&rel_tol) {
        return Err(Error::out_of_range(
            "amplitude_tolerance",
            rel_tol,
            "the bracket's relative width must be in [1e-12, 0.5] (1e-4 by default)",
        ));
    }
    let amplitudes: Vec<f64> = (1..=scan_points)
        .map(|k| max_voltage * k as f64 / scan_points as f64)
        .collect();
    let outcomes: Vec<Option<f64>> = amplitudes
        .par_iter()
        .map(|&v| pulls_in(case, v))
        .collect::<Result<_>>()?;
    let scan: Vec<(f64, bool)> = amplitudes
        .iter()
        .zip(&outcomes)
        .map(|(&v, o)| (v, o.is_some()))
        .collect();
    let mut runs = scan_points;
    let Some(first) = outcomes.iter().position(Option::is_some) else {
        return Ok(CriticalAmplitude {
            voltage_v: None,
            survives_v: max_voltage,
            pulls_in_v: None,
            pull_in_time_s: None,
            scan,
            runs,
        });
    };
    let (mut lo, mut hi) = (
        if first == 0 {
            0.0
        } else {
            amplitudes[first - 1]
        },
        amplitudes[first],
    );
    let mut hi_time = outcomes[first];
    while hi - lo > rel_tol * hi {
        let mid = 0.5 * (lo + hi);
        runs += 1;
        match pulls_in(case, mid)? {
            Some(t) => {
                hi = mid;
                hi_time = Some(t);
            }
            None => lo = mid,
        }
    }
    Ok(CriticalAmplitude {
        voltage_v: Some(0.5 * (lo + hi)),
        survives_v: lo,
        pulls_in_v: Some(hi),
        pull_in_time_s: hi_time,
        scan,
        runs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arguments_are_checked() {
        let c = Case::paper_baseline();
        assert!(critical_amplitude(&c, 0.0, 8, 1e-3).is_err());
        assert!(critical_amplitude(&c, f64::NAN, 8, 1e-3).is_err());
        assert!(critical_amplitude(&c, 1e4, 0, 1e-3).is_err());
        assert!(critical_amplitude(&c, 1e4, 8, 0.0).is_err());
    }
}
