//! The five performance indicators of Section 2.3, with definitions that hold for any
//! response, including undamped ones that never settle.
//!
//! Input: λ(t) and λ̇(t) on a uniform grid from t₀ to t_end, and the drive period T
//! (`None` for a DC step). Extremes are found to the accuracy of the solver, not of
//! the grid: [`compute_exact`] takes them from the solver's own interpolant (every
//! turning point λ̇ = 0 located inside each step, [`crate::numerics::solver::Solution`], and
//! λ at the window bounds), so λmax, λmin, As and Mp do not depend on the output
//! step; [`compute`], for samples alone, maximises the cubic Hermite interpolant
//! built from (λ, λ̇) at both ends of every interval where λ̇ changes sign. Ts is a
//! time on the output grid in both (the first sample after the last one outside
//! the band), so it is resolved to one output step.
//!
//! **Periodic drives** (period T ≤ run length):
//! - steady-state window = the last full drive period [t_end − T, t_end];
//!   λc = (max λ + min λ)/2 over it, and
//!   **As** = (max λ − min λ)/2 over it;
//! - **Mp** = max(0, (A_max − As)/As)·100 %, A_max = max |λ(t) − λc| over the first
//!   drive period [t₀, t₀ + T] (the transient stage); a response that is periodic from
//!   the start has Mp = 0. Mp is clamped at 0: a first period whose excursion stays
//!   inside the steady band (A_max < As, e.g. a dead-loaded film whose forced
//!   oscillation grows from rest) reads 0 %, and the ranking uses the clamped value;
//!   [`Indicators::overshoot_signed_percent`] keeps the signed (A_max − As)/As;
//! - **Ts** = the earliest grid time after which |λ(t) − λ_ss(t)| ≤ 1 %·As, where the
//!   periodic steady state λ_ss is the steady-state window repeated backwards period
//!   by period (λ_ss(t) = λ(t + kT) with t + kT in the window). `None` when the
//!   response only enters the band inside the last two periods, i.e. it does not
//!   settle within the run;
//! - **λmax**, **λmin** over the whole run.
//!
//! **DC step** (or a period longer than the run): the classical step-response
//! definitions. The steady window is the last [`IndicatorSettings::dc_window_fraction`]
//! of the run, λ_final = λc of that window, As its half-range;
//! Mp = max(0, max_t (λ − λ_final)·sign(Δ)) / |Δ| · 100 % with the step
//! Δ = λ_final − λ(t₀) (so an underdamped linear oscillator gives exp(−πζ/√(1−ζ²)));
//! Ts = the earliest time after which |λ − λ_final| ≤ 1 %·|Δ|, `None` if that only
//! happens inside the final window.

use crate::base::error::{Error, Result};
use crate::numerics::solver::Observation;

/// Tunable parts of the indicator definitions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IndicatorSettings {
    /// Half-width of the settling band relative to As (periodic) or |Δ| (DC). Default 0.01.
    pub settling_band: f64,
    /// Fraction of the run at its end used as the steady window of a DC step. Default 0.1.
    pub dc_window_fraction: f64,
}

impl Default for IndicatorSettings {
    fn default() -> Self {
        IndicatorSettings {
            settling_band: 0.01,
            dc_window_fraction: 0.1,
        }
    }
}

/// The indicators of one response.
#[derive(Debug, Clone, PartialEq)]
pub struct Indicators {
    /// Steady-state amplitude As (dimensionless, in units of λ).
    pub steady_amplitude: f64,
    /// Centre λc of the steady-state oscillation.
    pub steady_center: f64,
    /// Overshoot Mp, % (clamped at 0). `None` when undefined (no steady amplitude,
    /// or no step).
    pub overshoot_percent: Option<f64>,
    /// The overshoot before the clamp at 0, % (negative when the first period's
    /// excursion is smaller than the steady amplitude).
    pub overshoot_signed_percent: Option<f64>,
    /// Settling time Ts, s. `None` when the response does not settle within the run.
    pub settling_time: Option<f64>,
    /// Why `settling_time` or `overshoot_percent` is `None`.
    pub note: Option<String>,
    /// Largest λ over the run.
    pub lambda_max: f64,
    /// Smallest λ over the run.
    pub lambda_min: f64,
    /// The steady-state window used, s.
    pub steady_window: (f64, f64),
}

/// Min and max of the response over samples i0..=i1, refined between samples where
/// the velocity changes sign.
fn extremes(t: &[f64], x: &[f64], v: &[f64], i0: usize, i1: usize) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for &xi in &x[i0..=i1] {
        lo = lo.min(xi);
        hi = hi.max(xi);
    }
    for i in i0..i1 {
        if v[i] * v[i + 1] <= 0.0 {
            let h = t[i + 1] - t[i];
            for y in hermite_critical_values(x[i], x[i + 1], h * v[i], h * v[i + 1]) {
                lo = lo.min(y);
                hi = hi.max(y);
            }
        }
    }
    (lo, hi)
}

/// Values of the cubic Hermite interpolant p(θ) on [0, 1] (p(0) = p0, p(1) = p1,
/// p′(0) = m0, p′(1) = m1, slopes already scaled by the interval) at its interior
/// critical points.
fn hermite_critical_values(p0: f64, p1: f64, m0: f64, m1: f64) -> impl Iterator<Item = f64> {
    let a = 6.0 * p0 + 3.0 * m0 - 6.0 * p1 + 3.0 * m1;
    let b = -6.0 * p0 - 4.0 * m0 + 6.0 * p1 - 2.0 * m1;
    let c = m0;
    let mut roots = [f64::NAN; 2];
    if a.abs() < 1e-14 * (b.abs() + c.abs()) {
        if b != 0.0 {
            roots[0] = -c / b;
        }
    } else {
        let disc = b * b - 4.0 * a * c;
        if disc >= 0.0 {
            let sq = disc.sqrt();
            let q = -0.5 * (b + b.signum() * sq);
            roots[0] = q / a;
            if q != 0.0 {
                roots[1] = c / q;
            }
        }
    }
    roots
        .into_iter()
        .filter(|r| (0.0..=1.0).contains(r))
        .map(move |th| {
            let th2 = th * th;
            let th3 = th2 * th;
            (2.0 * th3 - 3.0 * th2 + 1.0) * p0
                + (th3 - 2.0 * th2 + th) * m0
                + (-2.0 * th3 + 3.0 * th2) * p1
                + (th3 - th2) * m1
        })
}

/// λ at an arbitrary time inside the grid, by cubic Hermite interpolation.
fn sample_at(t0: f64, dt: f64, x: &[f64], v: &[f64], time: f64) -> f64 {
    let s = (time - t0) / dt;
    let i = (s.floor().max(0.0) as usize).min(x.len() - 2);
    let th = (s - i as f64).clamp(0.0, 1.0);
    let (p0, p1, m0, m1) = (x[i], x[i + 1], dt * v[i], dt * v[i + 1]);
    let th2 = th * th;
    let th3 = th2 * th;
    (2.0 * th3 - 3.0 * th2 + 1.0) * p0
        + (th3 - 2.0 * th2 + th) * m0
        + (-2.0 * th3 + 3.0 * th2) * p1
        + (th3 - th2) * m1
}

/// The exact extremes of a run from its solver ([`crate::numerics::solver::Solution`]): every
/// turning point of λ, and λ at the bounds of the indicator windows
/// ([`window_marks`]), all from the method's own interpolant.
#[derive(Debug, Clone, Copy)]
pub struct Extremes<'a> {
    /// The turning points of λ (λ̇ = 0), in time order.
    pub turning_points: &'a [Observation],
    /// λ at the mark times ([`window_marks`] and t = 0), in time order.
    pub marks: &'a [Observation],
    /// The end of the run, s (the duration for a completed run).
    pub end: f64,
}

/// The times at which [`compute_exact`] needs λ: the bounds of its windows for a
/// run of `duration` under a drive of `period` (both branches, any order).
pub fn window_marks(duration: f64, period: Option<f64>, settings: &IndicatorSettings) -> Vec<f64> {
    let mut m = vec![
        0.0,
        duration,
        duration * (1.0 - settings.dc_window_fraction),
    ];
    if let Some(p) = period {
        if p <= duration {
            m.push(p);
            m.push(duration - p);
        }
    }
    m
}

impl Extremes<'_> {
    /// λ at a mark time, if it was recorded.
    fn at(&self, time: f64) -> Option<f64> {
        let tol = 1e-12 * time.abs().max(1e-3);
        let i = self.marks.partition_point(|m| m.time < time - tol);
        self.marks
            .get(i)
            .filter(|m| (m.time - time).abs() <= tol)
            .map(|m| m.value)
    }

    /// (min, max) of λ over [a, b]: the turning points inside and λ at both bounds.
    fn range(&self, a: f64, b: f64) -> Option<(f64, f64)> {
        let (xa, xb) = (self.at(a)?, self.at(b)?);
        let mut lo = xa.min(xb);
        let mut hi = xa.max(xb);
        let i = self.turning_points.partition_point(|p| p.time < a);
        for p in self.turning_points[i..].iter().take_while(|p| p.time <= b) {
            lo = lo.min(p.value);
            hi = hi.max(p.value);
        }
        Some((lo, hi))
    }
}

/// Computes the indicators of the response λ(t) (with velocity λ̇) on the uniform
/// grid `t`, for a drive of period `period` (`None` for DC), from the samples alone.
pub fn compute(
    t: &[f64],
    lambda: &[f64],
    velocity: &[f64],
    period: Option<f64>,
    settings: &IndicatorSettings,
) -> Result<Indicators> {
    check_samples(t, lambda, velocity)?;
    let n = t.len();
    let index_at = |time: f64| first_index_at(t, time);
    let range = |a: f64, b: f64| {
        let i0 = index_at(a);
        let i1 = if b >= t[n - 1] {
            n - 1
        } else {
            index_at(b).max(i0 + 1).min(n - 1)
        };
        extremes(t, lambda, velocity, i0, i1)
    };
    evaluate(t, lambda, velocity, period, settings, t[n - 1], &range)
}

/// [`compute`] with λmax, λmin, As and Mp from the solver's exact extremes (see the
/// module docs): independent of the output grid. Window bounds the solver did not
/// record fall back to the samples.
pub fn compute_exact(
    t: &[f64],
    lambda: &[f64],
    velocity: &[f64],
    period: Option<f64>,
    settings: &IndicatorSettings,
    exact: &Extremes,
) -> Result<Indicators> {
    check_samples(t, lambda, velocity)?;
    let n = t.len();
    let range = |a: f64, b: f64| {
        exact.range(a, b).unwrap_or_else(|| {
            let i0 = first_index_at(t, a);
            let i1 = first_index_at(t, b).max(i0 + 1).min(n - 1);
            extremes(t, lambda, velocity, i0, i1)
        })
    };
    evaluate(t, lambda, velocity, period, settings, exact.end, &range)
}

fn check_samples(t: &[f64], lambda: &[f64], velocity: &[f64]) -> Result<()> {
    let n = t.len();
    if n < 3 || lambda.len() != n || velocity.len() != n {
        return Err(Error::out_of_range(
            "indicator samples",
            n as f64,
            "need at least 3 samples of t, λ and dλ/dt, of equal length",
        ));
    }
    Ok(())
}

/// First index with t ≥ `time` (the grid is uniform).
fn first_index_at(t: &[f64], time: f64) -> usize {
    let n = t.len();
    let dt = t[1] - t[0];
    (((time - t[0]) / dt - 1e-9).ceil().max(0.0) as usize).min(n - 1)
}

/// The indicators, with (min, max) of λ over a time range from `range` and the run
/// ending at `t_end`.
fn evaluate(
    t: &[f64],
    lambda: &[f64],
    velocity: &[f64],
    period: Option<f64>,
    settings: &IndicatorSettings,
    t_end: f64,
    range: &dyn Fn(f64, f64) -> (f64, f64),
) -> Result<Indicators> {
    let n = t.len();
    let dt = t[1] - t[0];
    let t0 = t[0];
    let slack = 1e-9 * dt;
    let index_at = |time: f64| first_index_at(t, time);
    let (lambda_min, lambda_max) = range(t0, t_end);
    let band = settings.settling_band;

    match period.filter(|&p| p <= t_end - t0 + slack) {
        Some(p) => {
            let w0 = index_at(t_end - p);
            let (lo, hi) = range(t_end - p, t_end);
            let center = 0.5 * (lo + hi);
            let amp = 0.5 * (hi - lo);
            let (flo, fhi) = range(t0, t0 + p);
            let a_max = (fhi - center).abs().max((flo - center).abs());
            let tiny = 1e-14 * center.abs().max(1.0);
            let mut note = None;
            let signed = if amp > tiny {
                Some((a_max - amp) / amp * 100.0)
            } else if a_max <= tiny {
                Some(0.0)
            } else {
                note = Some("no steady-state oscillation: overshoot undefined".to_string());
                None
            };
            let overshoot = signed.map(|m| m.max(0.0));
            // Deviation from the periodic steady state, scanned backwards from the window.
            let per = p / dt;
            let shift = per.round();
            let exact_shift = shift >= 1.0 && (per - shift).abs() <= 1e-6 * per;
            let tol = band * amp;
            let mut last_violation: Option<usize> = None;
            for i in (0..w0).rev() {
                let k = ((t[w0] - t[i]) / p - 1e-9).ceil().max(1.0);
                let reference = if exact_shift {
                    let j = i + (k * shift) as usize;
                    lambda[j.min(n - 1)]
                } else {
                    sample_at(t0, dt, lambda, velocity, (t[i] + k * p).min(t_end))
                };
                if (lambda[i] - reference).abs() > tol {
                    last_violation = Some(i);
                    break;
                }
            }
            let ts = last_violation.map_or(t0, |i| t[i + 1]);
            let settling = if ts > t_end - 2.0 * p + slack {
                note.get_or_insert_with(|| match last_violation {
                    Some(_) => format!(
                        "does not settle within the run: still outside ±{}% of As of the periodic steady state at t = {:.6} s (within the last two periods)",
                        band * 100.0,
                        ts - dt
                    ),
                    // Nothing before the last period to compare with it.
                    None => format!(
                        "settling not judged: the run holds {:.2} drive periods, Ts needs at least two",
                        (t_end - t0) / p
                    ),
                });
                None
            } else {
                Some(ts)
            };
            Ok(Indicators {
                steady_amplitude: amp,
                steady_center: center,
                overshoot_percent: overshoot,
                overshoot_signed_percent: signed,
                settling_time: settling,
                note,
                lambda_max,
                lambda_min,
                steady_window: (t_end - p, t_end),
            })
        }
        None => {
            let w_start = t_end - settings.dc_window_fraction * (t_end - t0);
            let w0 = index_at(w_start);
            let (lo, hi) = range(w_start, t_end);
            let center = 0.5 * (lo + hi);
            let amp = 0.5 * (hi - lo);
            let step = center - lambda[0];
            let mut note = None;
            let (signed, settling) = if step.abs() <= 1e-12 * center.abs().max(1.0) {
                note =
                    Some("no net step response: overshoot and settling time undefined".to_string());
                (None, None)
            } else {
                let sign = step.signum();
                let peak = if sign > 0.0 { lambda_max } else { lambda_min };
                let mp = (peak - center) * sign / step.abs() * 100.0;
                let tol = band * step.abs();
                let last = (0..n).rev().find(|&i| (lambda[i] - center).abs() > tol);
                let ts = last.map_or(t0, |i| t[(i + 1).min(n - 1)]);
                let settling = if ts > t[w0] + slack {
                    note = Some(format!(
                        "does not settle within the run: still outside ±{}% of the step around the final value inside the final window",
                        band * 100.0
                    ));
                    None
                } else {
                    Some(ts)
                };
                (Some(mp), settling)
            };
            Ok(Indicators {
                steady_amplitude: amp,
                steady_center: center,
                overshoot_percent: signed.map(|m| m.max(0.0)),
                overshoot_signed_percent: signed,
                settling_time: settling,
                note,
                lambda_max,
                lambda_min,
                steady_window: (w_start, t_end),
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::base::math;
    use approx::assert_relative_eq;
    use std::f64::consts::PI;

    fn grid(end: f64, dt: f64) -> Vec<f64> {
        (0..=((end / dt).round() as usize))
            .map(|i| i as f64 * dt)
            .collect()
    }

    /// Unit step response of x″ + 2ζωx′ + ω²x = ω², from rest (closed form).
    fn step_response(zeta: f64, omega: f64, t: f64) -> (f64, f64) {
        let wd = omega * (1.0 - zeta * zeta).sqrt();
        let e = math::exp(-zeta * omega * t);
        let r = zeta / (1.0 - zeta * zeta).sqrt();
        let x = 1.0 - e * (math::cos(wd * t) + r * math::sin(wd * t));
        let v = e * omega * omega / wd * math::sin(wd * t);
        (x, v)
    }

    #[test]
    fn dc_step_overshoot_and_settling_match_closed_form() {
        let dt = 1e-3;
        for &zeta in &[0.05, 0.2, 0.5] {
            let omega = 2.0 * PI * 5.0;
            let t = grid(40.0, dt);
            let (x, v): (Vec<f64>, Vec<f64>) =
                t.iter().map(|&t| step_response(zeta, omega, t)).unzip();
            let ind = compute(&t, &x, &v, None, &IndicatorSettings::default()).unwrap();
            let mp = 100.0 * math::exp(-PI * zeta / (1.0 - zeta * zeta).sqrt());
            assert_relative_eq!(ind.overshoot_percent.unwrap(), mp, max_relative = 1e-6);
            // |x − 1| ≤ e^(−ζωt)/√(1−ζ²): the band is entered for good before the envelope
            // does, and at most half a damped period earlier.
            let t_env = -math::ln(0.01 * (1.0 - zeta * zeta).sqrt()) / (zeta * omega);
            let half = PI / (omega * (1.0 - zeta * zeta).sqrt());
            let ts = ind.settling_time.unwrap();
            assert!(
                ts <= t_env + dt && ts >= t_env - half,
                "ζ = {zeta}: Ts = {ts}, envelope {t_env}"
            );
            assert_relative_eq!(ind.steady_center, 1.0, epsilon = 1e-9);
            assert_relative_eq!(ind.lambda_max, 1.0 + mp / 100.0, max_relative = 1e-8);
            assert!(ind.lambda_min.abs() < 1e-12, "{}", ind.lambda_min);
        }
    }

    #[test]
    fn undamped_step_never_settles() {
        let dt = 1e-3;
        let t = grid(10.0, dt);
        let (x, v): (Vec<f64>, Vec<f64>) = t
            .iter()
            .map(|&t| step_response(0.0, 2.0 * PI * 3.0, t))
            .unzip();
        let ind = compute(&t, &x, &v, None, &IndicatorSettings::default()).unwrap();
        assert_relative_eq!(ind.overshoot_percent.unwrap(), 100.0, max_relative = 1e-6);
        assert!(ind.settling_time.is_none());
        assert!(ind.note.unwrap().contains("does not settle"));
        assert_relative_eq!(ind.steady_amplitude, 1.0, max_relative = 1e-6);
    }

    /// λ = c + a sin(2π·2f t) + b e^(−t/τ) sin(ωt): a forced response plus a decaying ring.
    fn forced(t: f64, f: f64, tau: f64, b: f64) -> (f64, f64) {
        let (c, a, w) = (0.5, 0.02, 2.0 * PI * 137.0);
        let wf = 2.0 * PI * 2.0 * f;
        let e = math::exp(-t / tau);
        let x = c + a * math::sin(wf * t) + b * e * math::sin(w * t);
        let v =
            a * wf * math::cos(wf * t) + b * e * (w * math::cos(w * t) - math::sin(w * t) / tau);
        (x, v)
    }

    #[test]
    fn periodic_indicators_match_construction() {
        let (f, tau, b, dt) = (10.0, 0.3, 0.01, 1e-4);
        let t = grid(5.0, dt);
        let (x, v): (Vec<f64>, Vec<f64>) = t.iter().map(|&t| forced(t, f, tau, b)).unzip();
        let ind = compute(&t, &x, &v, Some(1.0 / f), &IndicatorSettings::default()).unwrap();
        assert_relative_eq!(ind.steady_amplitude, 0.02, max_relative = 1e-6);
        assert_relative_eq!(ind.steady_center, 0.5, epsilon = 1e-8);
        // Ring envelope b·e^(−t/τ) falls below 1 % of As at τ ln(b / (0.01 a)).
        let t_env = tau * math::ln(b / (0.01 * 0.02));
        let ts = ind.settling_time.unwrap();
        assert!(
            ts <= t_env + dt && ts >= t_env - 0.5 / 137.0,
            "Ts = {ts}, envelope {t_env}"
        );
        // Overshoot: the first period's excursion exceeds As by roughly the ring amplitude.
        let mp = ind.overshoot_percent.unwrap();
        assert!(mp > 0.0 && mp <= 100.0 * b / 0.02 + 1e-6, "Mp = {mp}");
        assert_eq!(ind.steady_window.1, 5.0);
        assert_relative_eq!(ind.steady_window.0, 4.9, epsilon = 1e-9);
    }

    #[test]
    fn periodic_from_the_start_has_no_overshoot_and_settles_at_once() {
        let (f, dt) = (10.0, 1e-4);
        let t = grid(1.0, dt);
        let (x, v): (Vec<f64>, Vec<f64>) = t.iter().map(|&t| forced(t, f, 1.0, 0.0)).unzip();
        let ind = compute(&t, &x, &v, Some(1.0 / f), &IndicatorSettings::default()).unwrap();
        assert!(ind.overshoot_percent.unwrap() < 1e-6);
        assert_eq!(ind.settling_time, Some(0.0));
    }

    #[test]
    fn a_run_of_one_period_says_settling_is_not_judged() {
        // A perfectly periodic signal over one period: nothing earlier to compare with.
        let (f, dt) = (10.0, 1e-4);
        let t = grid(0.1, dt);
        let (x, v): (Vec<f64>, Vec<f64>) = t.iter().map(|&t| forced(t, f, 1.0, 0.0)).unzip();
        let ind = compute(&t, &x, &v, Some(1.0 / f), &IndicatorSettings::default()).unwrap();
        assert_eq!(ind.settling_time, None);
        let note = ind.note.unwrap();
        assert!(
            note.contains(
                "settling not judged: the run holds 1.00 drive periods, Ts needs at least two"
            ),
            "{note}"
        );
    }

    #[test]
    fn period_not_a_multiple_of_the_grid() {
        // T = 1/7 s on a 1e-4 s grid: the steady state is interpolated, not shifted.
        let (f, tau, b, dt) = (7.0, 0.3, 0.01, 1e-4);
        let t = grid(6.0, dt);
        let (x, v): (Vec<f64>, Vec<f64>) = t.iter().map(|&t| forced(t, f, tau, b)).unzip();
        let ind = compute(&t, &x, &v, Some(1.0 / f), &IndicatorSettings::default()).unwrap();
        let t_env = tau * math::ln(b / (0.01 * 0.02));
        let ts = ind.settling_time.unwrap();
        assert!(
            ts <= t_env + dt && ts >= t_env - 0.5 / 137.0,
            "Ts = {ts}, envelope {t_env}"
        );
    }

    #[test]
    fn quasi_periodic_response_never_settles() {
        // Undamped ring at an incommensurate frequency: never periodic with T.
        let (f, dt) = (10.0, 1e-4);
        let t = grid(2.0, dt);
        let (x, v): (Vec<f64>, Vec<f64>) = t.iter().map(|&t| forced(t, f, 1e9, 0.005)).unzip();
        let ind = compute(&t, &x, &v, Some(1.0 / f), &IndicatorSettings::default()).unwrap();
        assert!(ind.settling_time.is_none());
        assert!(ind.note.is_some());
    }

    #[test]
    fn extremes_are_refined_between_samples() {
        // A coarse grid misses the crest of sin; the Hermite refinement recovers it.
        let dt = 0.01;
        let t = grid(0.3, dt); // one crest (t ≈ 0.0674) and one trough (t ≈ 0.2341)
        let w = 2.0 * PI * 3.0;
        let x: Vec<f64> = t.iter().map(|&t| math::sin(w * t + 0.3)).collect();
        let v: Vec<f64> = t.iter().map(|&t| w * math::cos(w * t + 0.3)).collect();
        let raw = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let ind = compute(&t, &x, &v, None, &IndicatorSettings::default()).unwrap();
        assert!(1.0 - raw > 1e-3, "the grid should miss the crest");
        assert!((ind.lambda_max - 1.0).abs() < 1e-5, "{}", ind.lambda_max);
        assert!((ind.lambda_min + 1.0).abs() < 1e-5, "{}", ind.lambda_min);
    }

    #[test]
    fn constant_response_is_degenerate_not_nan() {
        let t = grid(1.0, 1e-2);
        let x = vec![0.39; t.len()];
        let v = vec![0.0; t.len()];
        let ind = compute(&t, &x, &v, Some(0.1), &IndicatorSettings::default()).unwrap();
        assert_eq!(ind.steady_amplitude, 0.0);
        assert_eq!(ind.overshoot_percent, Some(0.0));
        assert_eq!(ind.settling_time, Some(0.0));
        let dc = compute(&t, &x, &v, None, &IndicatorSettings::default()).unwrap();
        assert!(dc.overshoot_percent.is_none() && dc.settling_time.is_none());
    }

    #[test]
    fn rejects_short_or_mismatched_input() {
        let s = IndicatorSettings::default();
        assert!(compute(&[0.0, 1.0], &[1.0, 1.0], &[0.0, 0.0], None, &s).is_err());
        assert!(compute(&[0.0, 1.0, 2.0], &[1.0, 1.0], &[0.0, 0.0, 0.0], None, &s).is_err());
    }
}
