//! Frequency response: steady-state amplitude against drive frequency, swept up and
//! down with the state carried over from one frequency to the next, so that the jumps
//! and hysteresis of a nonlinear resonance show.
//!
//! At each drive frequency fₖ the film is driven for `settle_periods` periods from the
//! final state of the previous frequency (the first from the pre-stretched rest state);
//! the steady amplitude As = (max λ − min λ)/2 over the last period is recorded.
//! Because the Maxwell stress goes as V², a sine drive at f forces the film at 2f: the
//! main resonance of a film with natural frequency fₙ appears at a drive frequency
//! f ≈ fₙ/2. The output gives both the drive and the response (2f) frequency. Use
//! damping ([`crate::run::case::Case::damping_ratio`]) so that a steady state exists.
//!
//! Elastic, viscoelastic (the branch states are carried over too) and general
//! biaxial films (λ is then the thickness stretch λ₃) are all swept the same way.
//!
//! Each frequency's run is sampled every `period/200` (or the case's output step when
//! one is given; with RK4 a whole multiple of Δt), at least 20 samples per period. A
//! point whose run fails (collapse, …) is marked with its status, and the next point
//! of that sweep starts again from the rest state (marked `restarted`). Everything is
//! checked and sized before any run: at most [`MAX_POINTS`] frequencies, 2 to
//! [`MAX_PERIODS`] periods, at most [`MAX_SAMPLES_PER_POINT`] samples per run.
//!
//! The two sweeps run in parallel; each is sequential and deterministic, so the result
//! is identical in bits whatever the thread count.

use crate::base::error::{require_positive, Error, Result};
use crate::numerics::solver::{solve, OutputGrid, Termination};
use crate::physics::drive::Drive;
use crate::run::case::Case;
use crate::run::dynamics::{self, DynamicModel, ModelVisitor};

/// Lowest drive frequency of a sweep, Hz.
pub const MIN_SWEEP_FREQUENCY: f64 = 1e-6;
/// Most frequencies a sweep may have.
pub const MAX_POINTS: usize = 100_000;
/// Most drive periods per frequency.
pub const MAX_PERIODS: f64 = 10_000.0;
/// Most output samples of one frequency's run (periods × samples per period).
pub const MAX_SAMPLES_PER_POINT: f64 = 1.0e7;
/// Most periods of the film's fastest ring (its ring at the thinnest state the
/// drive pushes it to) one sweep direction may simulate (the default sweep: about
/// 6 600; 1e7 is a few minutes of work).
pub const MAX_NATURAL_PERIODS: f64 = 1.0e7;
/// Default samples per drive period.
pub const SAMPLES_PER_PERIOD: f64 = 200.0;
/// The case keys a frequency sweep sets itself, so that a case may not set them: the
/// drive frequency (the sweep's), the duration (its periods at each frequency), and
/// the spectrum's window and start (it computes no spectrum). Each front end refuses
/// them in its own words.
pub const SWEEP_OWNED_KEYS: [&str; 4] =
    ["frequency", "duration", "spectrum_window", "spectrum_start"];

/// Fewest samples per drive period that still measure an amplitude.
pub const MIN_SAMPLES_PER_PERIOD: f64 = 20.0;

/// One frequency of a sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResponsePoint {
    /// Drive frequency f, Hz.
    pub drive_frequency_hz: f64,
    /// Steady amplitude As over the last period (NaN after a failed run).
    pub amplitude: f64,
    /// Centre of the steady oscillation (NaN after a failed run).
    pub center: f64,
    /// Whether the run at this frequency completed.
    pub ok: bool,
    /// `ok`, or why the run failed (`collapsed`, `diverged`, `non_finite`,
    /// `step_underflow`, `too_many_steps`).
    pub status: &'static str,
    /// When the run failed, the time (s, from the start of this frequency) it stopped.
    pub failure_time: Option<f64>,
    /// Whether this run started from the rest state because the previous one failed
    /// (the sweep's history is lost there).
    pub restarted: bool,
}

/// Up- and down-sweep results, in ascending drive frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyResponse {
    /// Sweep with increasing frequency.
    pub up: Vec<ResponsePoint>,
    /// Sweep with decreasing frequency (reported in ascending order).
    pub down: Vec<ResponsePoint>,
}

/// `n` frequencies evenly spaced from `from` to `to` (inclusive).
///
/// Fails (before allocating) for more than [`MAX_POINTS`] points.
pub fn linear_frequencies(from: f64, to: f64, n: usize) -> Result<Vec<f64>> {
    for (name, f) in [("from", from), ("to", to)] {
        if !(f.is_finite() && (MIN_SWEEP_FREQUENCY..=crate::run::case::MAX_FREQUENCY).contains(&f))
        {
            return Err(Error::out_of_range(
                name,
                f,
                "a sweep's drive frequency must be between 1e-6 Hz and 1e9 Hz",
            ));
        }
    }
    if n > MAX_POINTS {
        return Err(Error::out_of_range(
            "points",
            n as f64,
            &format!("a sweep has at most {MAX_POINTS} frequencies"),
        ));
    }
    if to <= from || n < 2 {
        return Err(Error::invalid(
            "frequency range",
            &format!("{from}..{to} with {n} points"),
            "need from < to and at least 2 points",
        ));
    }
    Ok((0..n)
        .map(|i| from + (to - from) * i as f64 / (n - 1) as f64)
        .collect())
}

/// One sweep over `freqs` with the model type M (rebuilt at each frequency; its
/// state carried over).
fn sweep<M: DynamicModel<N>, const N: usize>(
    case: &Case,
    freqs: &[f64],
    settle_periods: f64,
    output_step: Option<f64>,
) -> Result<Vec<ResponsePoint>> {
    let mut state: Option<[f64; N]> = None;
    let mut restarted = false;
    let mut out = Vec::with_capacity(freqs.len());
    for &f in freqs {
        let mut c = case.clone();
        c.drive = Drive::new(case.drive.waveform(), case.drive.amplitude(), f)?;
        let period = 1.0 / f;
        let duration = settle_periods * period;
        let step = sample_step(case, f, output_step)?;
        c.duration = duration;
        c.output_step = step;
        let grid = OutputGrid::covering(duration, step)?;
        let model = M::from_case(&c)?;
        let y0 = state.unwrap_or_else(|| model.initial_state());
        let sol = solve(&model, y0, duration, grid, &c.solver)?;
        let ok = matches!(sol.termination, Termination::Completed);
        let (status, failure_time) = match &sol.termination {
            Termination::Completed => ("ok", None),
            Termination::Failed(e) => (e.kind.name(), Some(e.time)),
        };
        let n = sol.states.len();
        let last = sol
            .times
            .partition_point(|&t| t < duration - period - 1e-9 * step);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for y in &sol.states[last.min(n.saturating_sub(1))..] {
            let l = model.thickness_stretch(y).0;
            lo = lo.min(l);
            hi = hi.max(l);
        }
        out.push(ResponsePoint {
            drive_frequency_hz: f,
            amplitude: if ok { 0.5 * (hi - lo) } else { f64::NAN },
            center: if ok { 0.5 * (hi + lo) } else { f64::NAN },
            ok,
            status,
            failure_time,
            restarted,
        });
        // Carry the state over (phase restarts at t = 0 of the next frequency); after
        // a failure, start again from rest.
        restarted = !ok;
        state = if ok { sol.states.last().copied() } else { None };
    }
    Ok(out)
}

/// The output step of the run at drive frequency `f`: `output_step` when given, else
/// period/[`SAMPLES_PER_PERIOD`] (with RK4: the nearest whole multiple of Δt, at least
/// Δt). Fails when it gives fewer than [`MIN_SAMPLES_PER_PERIOD`] samples per period.
pub fn sample_step(case: &Case, f: f64, output_step: Option<f64>) -> Result<f64> {
    let period = 1.0 / f;
    let dt = case.solver.dt;
    let rk4 = !case.solver.method.is_adaptive();
    let step = match output_step {
        Some(h) => require_positive("output_step", h)?,
        None if rk4 => dt * (period / SAMPLES_PER_PERIOD / dt).round().max(1.0),
        None => period / SAMPLES_PER_PERIOD,
    };
    if step > period / MIN_SAMPLES_PER_PERIOD {
        let (name, value) = if output_step.is_none() && rk4 {
            ("dt", dt)
        } else {
            ("output_step", step)
        };
        return Err(Error::out_of_range(
            name,
            value,
            &format!(
                "too coarse to measure the steady amplitude at drive frequency {f} Hz: the run needs at least {MIN_SAMPLES_PER_PERIOD} samples per period, a step of at most {:e} s",
                period / MIN_SAMPLES_PER_PERIOD
            ),
        ));
    }
    Ok(step)
}

/// Both sweeps, in parallel, for the model of a case.
struct Sweeps<'a> {
    freqs: &'a [f64],
    settle_periods: f64,
    output_step: Option<f64>,
}

impl ModelVisitor for Sweeps<'_> {
    type Output = FrequencyResponse;

    fn visit<M: DynamicModel<N>, const N: usize>(
        self,
        case: &Case,
        _model: M,
    ) -> Result<FrequencyResponse> {
        let Sweeps {
            freqs,
            settle_periods,
            output_step,
        } = self;
        let down_freqs: Vec<f64> = freqs.iter().rev().copied().collect();
        let (up, down) = rayon::join(
            || sweep::<M, N>(case, freqs, settle_periods, output_step),
            || sweep::<M, N>(case, &down_freqs, settle_periods, output_step),
        );
        let mut down = down?;
        down.reverse();
        Ok(FrequencyResponse { up: up?, down })
    }
}

/// Sweeps `case` (its drive's waveform and amplitude; its frequency is replaced) over
/// `freqs` (ascending) up and down, `settle_periods` drive periods per frequency,
/// sampled every period/200 ([`frequency_response_sampled`] to choose the step).
pub fn frequency_response(
    case: &Case,
    freqs: &[f64],
    settle_periods: f64,
) -> Result<FrequencyResponse> {
    frequency_response_sampled(case, freqs, settle_periods, None)
}

/// Checks a sweep before it runs (see [`frequency_response_sampled`]): the case, 2 to
/// [`MAX_PERIODS`] periods, 1 to [`MAX_POINTS`] ascending positive frequencies, the
/// sampling of the highest frequency ([`sample_step`]) and at most
/// [`MAX_SAMPLES_PER_POINT`] samples at the lowest, and at most
/// [`MAX_NATURAL_PERIODS`] periods of the film's fastest ring simulated per direction.
pub fn check_sweep(
    case: &Case,
    freqs: &[f64],
    settle_periods: f64,
    output_step: Option<f64>,
) -> Result<()> {
    case.validate()?;
    crate::run::case::check_limits(case)?;
    if !case.drive.waveform().is_periodic() {
        return Err(Error::invalid(
            "waveform",
            &case.drive.waveform().to_string(),
            "a frequency response needs a periodic drive (sine, square, triangle or sawtooth): a DC drive has no frequency to sweep",
        ));
    }
    if !(settle_periods.is_finite() && (2.0..=MAX_PERIODS).contains(&settle_periods)) {
        return Err(Error::out_of_range(
            "periods",
            settle_periods,
            &format!("the drive periods per frequency must be a number from 2 to {MAX_PERIODS}"),
        ));
    }
    if freqs.is_empty() || freqs.len() > MAX_POINTS {
        return Err(Error::out_of_range(
            "points",
            freqs.len() as f64,
            &format!("a sweep has 1 to {MAX_POINTS} frequencies"),
        ));
    }
    if freqs
        .windows(2)
        .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
        || !freqs
            .iter()
            .all(|f| (MIN_SWEEP_FREQUENCY..=crate::run::case::MAX_FREQUENCY).contains(f))
    {
        return Err(Error::invalid(
            "frequencies",
            "",
            "need an ascending list of frequencies from 1e-6 Hz to 1e9 Hz",
        ));
    }
    let (lo, hi) = (freqs[0], freqs[freqs.len() - 1]);
    sample_step(case, hi, output_step)?;
    let step = sample_step(case, lo, output_step)?;
    let samples = settle_periods / lo / step;
    if samples > MAX_SAMPLES_PER_POINT {
        return Err(Error::out_of_range(
            "periods",
            settle_periods,
            &format!(
                "{settle_periods} periods at {lo} Hz sampled every {step:e} s are {samples:.3e} samples per run; at most {MAX_SAMPLES_PER_POINT:e} (fewer periods, or a coarser output step)"
            ),
        ));
    }
    // The work of a sweep grows with the simulated time in units of the film's own
    // period (an adaptive solver resolves its fastest ring, at the thinnest state the
    // drive pushes it to: crate::physics::model::DeaModel::stiffest_frequency_hz): bounded too.
    let simulated: f64 = freqs.iter().map(|f| settle_periods / f).sum();
    let fnat = case.model()?.stiffest_frequency_hz(case.drive.amplitude());
    if fnat.is_infinite() {
        // No turning point: refused with the reason.
        crate::run::simulate::check_work(case)?;
    }
    let rings = simulated * fnat;
    if rings > MAX_NATURAL_PERIODS {
        return Err(Error::out_of_range(
            "periods",
            settle_periods,
            &format!(
                "this sweep would simulate {simulated:.4e} s per direction, {rings:.3e} periods of the film's fastest ring ({fnat:.4e} Hz, at the thinnest state the drive pushes it to); at most {MAX_NATURAL_PERIODS:e} (fewer periods or points, higher frequencies, or a lower voltage)"
            ),
        ));
    }
    Ok(())
}

/// [`frequency_response`] with the output step of each run: `None` for period/200
/// (with RK4 a whole multiple of Δt), `Some(h)` for h (with RK4 a whole multiple of
/// Δt; at least 20 samples per period). Everything is checked by [`check_sweep`]
/// before the first run.
pub fn frequency_response_sampled(
    case: &Case,
    freqs: &[f64],
    settle_periods: f64,
    output_step: Option<f64>,
) -> Result<FrequencyResponse> {
    check_sweep(case, freqs, settle_periods, output_step)?;
    dynamics::dispatch(
        case,
        Sweeps {
            freqs,
            settle_periods,
            output_step,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::drive::Waveform;
    use crate::physics::material::{ConstitutiveLaw, InvariantModel, Material, MaxwellBranch};

    fn nh(mu: f64) -> InvariantModel {
        InvariantModel::NeoHookean { shear_modulus: mu }
    }

    #[test]
    fn a_branch_that_never_relaxes_sweeps_as_the_film_of_all_springs() {
        // No pre-stretch: ζ(0) = 1 and τ → ∞ make the branch a parallel spring, so
        // the sweep (branch states carried over) equals the elastic μ_eq + μ_b film's.
        let law = |mu| ConstitutiveLaw::Invariant(nh(mu));
        let ve = Material::new("ve", 1000.0, 4.7, 8.854e-12, law(2e4))
            .unwrap()
            .with_maxwell(vec![MaxwellBranch::new(nh(3e4), 1e12).unwrap()])
            .unwrap();
        let el = Material::new("el", 1000.0, 4.7, 8.854e-12, law(5e4)).unwrap();
        let run = |m: Material| {
            let mut c = Case::paper_baseline();
            c.material = m;
            c.prestretch = 1.0;
            c.drive = Drive::new(Waveform::Sine, 2e3, 10.0).unwrap();
            c.solver.rtol = 1e-11;
            c.solver.atol = 1e-13;
            frequency_response(&c, &[40.0, 50.0, 60.0], 6.0).unwrap()
        };
        let (a, b) = (run(ve), run(el));
        for (x, y) in a.up.iter().chain(&a.down).zip(b.up.iter().chain(&b.down)) {
            assert!(x.ok && y.ok);
            assert!(x.amplitude > 1e-4);
            assert!((x.amplitude - y.amplitude).abs() < 1e-9, "{x:?} {y:?}");
        }
    }

    #[test]
    fn uniaxial_prestretch_sweeps_on_the_thickness_stretch() {
        let mut c = Case::paper_baseline();
        c.prestretch = 2.0;
        c.prestretch_y = Some(1.0);
        c.drive = Drive::new(Waveform::Sine, 5e3, 10.0).unwrap();
        c.solver.rtol = 1e-9;
        c.solver.atol = 1e-11;
        let r = frequency_response(&c, &[50.0, 60.0], 4.0).unwrap();
        for p in r.up.iter().chain(&r.down) {
            assert!(p.ok && p.amplitude > 0.0);
            // Centred near the pre-stretched thickness 1/(2·1) = 0.5.
            assert!((p.center - 0.5).abs() < 0.05, "{p:?}");
        }
    }

    #[test]
    fn small_drive_resonates_at_half_the_natural_frequency() {
        let mut c = Case::paper_baseline();
        c.drive = Drive::new(Waveform::Sine, 500.0, 10.0).unwrap();
        c.damping_ratio = 0.05;
        c.solver.rtol = 1e-9;
        c.solver.atol = 1e-11;
        let fn_hz = c.model().unwrap().natural_frequency_hz();
        let freqs = linear_frequencies(0.35 * fn_hz, 0.65 * fn_hz, 61).unwrap();
        let r = frequency_response(&c, &freqs, 60.0).unwrap();
        let peak =
            r.up.iter()
                .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
                .unwrap();
        let df = freqs[1] - freqs[0];
        // Forced at 2f: resonance where 2f = fₙ (a damped oscillator peaks at
        // fₙ√(1 − 2ζ²), a 0.25 % shift, below the grid spacing).
        assert!(
            (2.0 * peak.drive_frequency_hz - fn_hz).abs() <= 2.0 * df,
            "peak at 2f = {}, fn = {fn_hz}",
            2.0 * peak.drive_frequency_hz
        );
        // Linear regime: up and down sweeps agree.
        for (u, d) in r.up.iter().zip(&r.down) {
            assert!(
                (u.amplitude - d.amplitude).abs() <= 1e-3 * peak.amplitude + 1e-12,
                "{u:?} vs {d:?}"
            );
        }
    }

    #[test]
    fn identical_bits_whatever_the_thread_count() {
        let mut c = Case::paper_baseline();
        c.damping_ratio = 0.05;
        let freqs = linear_frequencies(100.0, 200.0, 6).unwrap();
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| frequency_response(&c, &freqs, 10.0).unwrap());
        let two = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap()
            .install(|| frequency_response(&c, &freqs, 10.0).unwrap());
        let bits = |r: &FrequencyResponse| -> Vec<u64> {
            r.up.iter()
                .chain(&r.down)
                .map(|p| p.amplitude.to_bits())
                .collect()
        };
        assert_eq!(bits(&one), bits(&two));
    }

    #[test]
    fn rejects_bad_ranges() {
        assert!(linear_frequencies(10.0, 5.0, 10).is_err());
        assert!(linear_frequencies(0.0, 5.0, 10).is_err());
        assert!(linear_frequencies(1.0, 5.0, 1).is_err());
        let c = Case::paper_baseline();
        assert!(frequency_response(&c, &[2.0, 1.0], 10.0).is_err());
        assert!(frequency_response(&c, &[1.0, 2.0], 1.0).is_err());
    }

    #[test]
    fn failed_points_carry_their_status_and_the_next_restarts_from_rest() {
        // A soft neo-Hookean film without pre-stretch pulls in under a 30 kV sine.
        let law = ConstitutiveLaw::Invariant(nh(2e4));
        let mut c = Case::paper_baseline();
        c.material = Material::new("soft", 1000.0, 4.7, 8.854e-12, law).unwrap();
        c.prestretch = 1.0;
        c.drive = Drive::new(Waveform::Sine, 3e4, 10.0).unwrap();
        let r = frequency_response(&c, &[50.0, 60.0, 70.0], 4.0).unwrap();
        for (i, p) in r.up.iter().enumerate() {
            assert!(!p.ok && p.status == "collapsed", "{p:?}");
            assert!(p.amplitude.is_nan() && p.failure_time.unwrap() > 0.0);
            assert_eq!(p.restarted, i > 0, "{p:?}");
        }
        // Down-sweep, reported ascending: its first run is the highest frequency.
        assert!(!r.down[2].restarted && r.down[0].restarted);
    }

    #[test]
    fn rk4_and_an_output_step_are_honoured() {
        let mut c = Case::paper_baseline();
        c.damping_ratio = 0.05;
        c.drive = Drive::new(Waveform::Sine, 2e3, 10.0).unwrap();
        let freqs = [150.0, 157.0];
        let reference = frequency_response(&c, &freqs, 30.0).unwrap();
        let mut rk = c.clone();
        rk.solver.method = crate::numerics::solver::Method::Rk4;
        // 157 Hz: period/200 = 3.18e-5 s, not a multiple of dt = 1e-5: rounded to 3e-5.
        approx::assert_relative_eq!(
            sample_step(&rk, 157.0, None).unwrap(),
            3e-5,
            max_relative = 1e-12
        );
        let r = frequency_response(&rk, &freqs, 30.0).unwrap();
        let fine = frequency_response_sampled(&c, &freqs, 30.0, Some(2e-5)).unwrap();
        for ((a, b), d) in reference.up.iter().zip(&r.up).zip(&fine.up) {
            assert!(a.ok && b.ok && d.ok);
            assert!(
                (a.amplitude - b.amplitude).abs() < 1e-3 * a.amplitude,
                "{a:?} {b:?}"
            );
            assert!(
                (a.amplitude - d.amplitude).abs() < 1e-3 * a.amplitude,
                "{a:?} {d:?}"
            );
        }
        // Too coarse to see a period: refused, naming the step.
        let err = frequency_response_sampled(&c, &freqs, 30.0, Some(1e-3)).unwrap_err();
        assert!(err.to_string().starts_with("output_step = "), "{err}");
        let mut coarse = rk.clone();
        coarse.solver.dt = 1e-3;
        coarse.output_step = 1e-3;
        let err = frequency_response(&coarse, &freqs, 30.0).unwrap_err();
        assert!(err.to_string().starts_with("dt = "), "{err}");
    }

    #[test]
    fn sweeps_are_sized_before_they_run() {
        let c = Case::paper_baseline();
        let err = linear_frequencies(1.0, 2.0, 1_000_000_000).unwrap_err();
        assert!(err.to_string().starts_with("points = "), "{err}");
        linear_frequencies(1.0, 2.0, MAX_POINTS).unwrap();
        for periods in [f64::NAN, 0.0, 1.5, 1e12, f64::INFINITY, -3.0] {
            let err = frequency_response(&c, &[100.0, 200.0], periods).unwrap_err();
            assert!(
                err.to_string().starts_with("periods = "),
                "{periods}: {err}"
            );
        }
        // 10 000 periods at 0.01 Hz, sampled every 1e-4 s: 1e10 samples per run.
        let err = frequency_response_sampled(&c, &[0.01, 0.02], 1e4, Some(1e-4)).unwrap_err();
        assert!(err.to_string().contains("samples per run"), "{err}");
        // 1e4 periods at 1–2 mHz: about 1.5e7 s, 5e9 periods of the 327 Hz ring (the
        // film's fastest, at the thinnest state the 10 kV drive pushes it to).
        let err = frequency_response(&c, &[0.001, 0.002], 1e4).unwrap_err();
        assert!(err.to_string().contains("fastest ring"), "{err}");
        assert!(frequency_response(&c, &[], 10.0).is_err());
        assert!(frequency_response(&c, &[1.0, f64::NAN], 10.0).is_err());
        let mut dc = c.clone();
        dc.drive = Drive::new(Waveform::Dc, 1e3, 0.0).unwrap();
        let err = frequency_response(&dc, &[1.0, 2.0], 10.0).unwrap_err();
        assert!(err.to_string().starts_with("waveform"), "{err}");
    }
}
