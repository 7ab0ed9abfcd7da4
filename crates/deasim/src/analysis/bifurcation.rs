//! Bifurcation diagrams and regime maps: the regime of a case
//! ([`crate::run::simulate::analyse_regime`]) over one or two case keys.
//!
//! A sweep is a list of [`Axis`] values over a base [`CaseBuilder`]:
//! - [`sweep_key`] checks that a key can be varied (a number that the regime
//!   analysis depends on), [`parse_bound`] reads an end of its range (unit strings:
//!   `1kV`, `0.2mm`), [`Axis::new`] spaces its values ([`Spacing`]);
//! - [`grid_cases`] builds the case of every point (all of them, before any run: a
//!   value the case refuses is reported with the point it belongs to), the first
//!   axis outermost;
//! - [`analyse_cases`] analyses them on the current rayon pool. Each result is that
//!   of `analyse_regime` on its own case, so the results come back in the order of
//!   the cases and are identical whatever the number of threads;
//! - [`chaotic_ranges`] gives the parameter ranges of a bifurcation diagram where
//!   the regime is chaotic (for a summary).
//!
//! The case's duration keeps its default max(5 s, 3/f) at every point unless it is
//! set: a frequency sweep then runs at least three periods at each frequency.
//!
//! ## Example
//! ```
//! use deasim::analysis::bifurcation::{analyse_cases, grid_cases, Axis, Spacing};
//! use deasim::run::case::{CaseBuilder, RawValue};
//!
//! let mut base = CaseBuilder::new();
//! base.set("duration", &RawValue::Text("0.3s".into()), None)?;
//! let voltage = Axis::new("voltage", 1e3, 2e3, 2, Spacing::Linear)?;
//! let cases = grid_cases(&base, &[voltage])?;
//! let regimes = analyse_cases(&cases, &|| {})?;
//! assert_eq!(regimes.len(), 2);
//! assert!(regimes.iter().all(|r| r.is_ok()));
//! # Ok::<(), deasim::Error>(())
//! ```

use crate::base::error::{number, Error, Result};
use crate::base::math;
use crate::base::units::{parse_quantity, Dimension};
use crate::run::case::keys::{self, KeyDef, Kind};
use crate::run::case::{Case, CaseBuilder, RawValue};
use crate::run::regime::{LyapunovMode, Regime, RegimeAnalysis};

/// Most values of one axis.
pub const MAX_POINTS: usize = 100_000;

/// Most points of a grid of two axes.
pub const MAX_CELLS: usize = 10_000;

/// How the values of an axis are spaced.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Spacing {
    /// Equal differences.
    #[default]
    Linear,
    /// Equal ratios (both ends of the same sign, not zero).
    Log,
}

impl Spacing {
    /// The name on the command line and in files (`linear`, `log`).
    pub fn name(self) -> &'static str {
        match self {
            Spacing::Linear => "linear",
            Spacing::Log => "log",
        }
    }
}

impl std::str::FromStr for Spacing {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "linear" | "lin" => Ok(Spacing::Linear),
            "log" | "logarithmic" => Ok(Spacing::Log),
            _ => Err(Error::invalid("scale", s, "expected linear or log")),
        }
    }
}

/// Why the numeric key `key` cannot be varied for a regime, or `None`.
fn no_effect(key: &str) -> Option<&'static str> {
    Some(match key {
        "output_step" => "the output grid is not used by the regime analysis",
        "spectrum_start" => "the spectrum is not used by the regime analysis",
        "dt" => "the regime analysis integrates with DOP853 whatever the solver, so rk4's step has no effect on it",
        "max_steps" => "a step budget is not a parameter of the actuator",
        _ => return None,
    })
}

/// The numeric keys that [`sweep_key`] accepts, in table order.
pub fn sweepable_keys() -> impl Iterator<Item = &'static str> {
    keys::KEYS
        .iter()
        .filter(|k| matches!(k.kind, Kind::Quantity(_) | Kind::NonNegative(_)))
        .filter(|k| no_effect(k.name).is_none())
        .map(|k| k.name)
}

/// The key named `name` (any spelling: `damping-ratio`, `damping_ratio`) if it can
/// be varied: a number on which the regime depends. `what` names the option in
/// errors (`vary`, `x`, `y`). An unknown key gets a "did you mean"; a name
/// (material, waveform, …) or a key without effect on the regime (the output step,
/// rk4's dt, the spectrum's start, the step budget) is refused, saying why.
pub fn sweep_key(what: &str, name: &str) -> Result<&'static KeyDef> {
    let canonical = crate::run::case::canonical_key(name);
    let accepted = || sweepable_keys().collect::<Vec<_>>().join(", ");
    let Some(key) = keys::find(&canonical) else {
        let names: Vec<&str> = keys::names().collect();
        let hint = crate::base::input::suggest(&canonical, &names)
            .map(|s| format!("did you mean {s}? "))
            .unwrap_or_default();
        return Err(Error::invalid(
            what,
            name,
            &format!(
                "not a case key; {hint}the keys that can be varied: {}",
                accepted()
            ),
        ));
    };
    if !matches!(key.kind, Kind::Quantity(_) | Kind::NonNegative(_)) {
        return Err(Error::invalid(
            what,
            name,
            &format!(
                "{} is not a number ({}); the keys that can be varied: {}",
                key.name,
                key.meaning.trim_end_matches('.'),
                accepted()
            ),
        ));
    }
    if let Some(why) = no_effect(key.name) {
        return Err(Error::invalid(
            what,
            name,
            &format!("{why}; the keys that can be varied: {}", accepted()),
        ));
    }
    Ok(key)
}

/// The dimension of a numeric key's values.
pub fn dimension(key: &KeyDef) -> Dimension {
    match key.kind {
        Kind::Quantity(d) | Kind::NonNegative(d) => d,
        _ => Dimension::Dimensionless,
    }
}

/// One end of `key`'s range as written (`1kV`, `0.2mm`, `1.2`), SI; `name` is the
/// option (`from`, `x-to`) named in errors.
pub fn parse_bound(key: &KeyDef, name: &str, text: &str) -> Result<f64> {
    parse_quantity(&format!("{name} ({})", key.name), text, dimension(key))
}

/// The values of one varied key.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The key varied.
    pub key: &'static KeyDef,
    /// Its values, SI, from the first end to the second.
    pub values: Vec<f64>,
    /// How they are spaced.
    pub spacing: Spacing,
}

impl Axis {
    /// `points` values of the key `key` (a name [`sweep_key`] accepts) from `from` to
    /// `to` (SI; either may be the larger), spaced by `spacing`; both ends are
    /// values exactly, the others rounded to 12 significant digits. Refuses fewer than 2 or more than [`MAX_POINTS`] points, equal
    /// or non-finite ends, and a log spacing of ends that are zero or of opposite
    /// signs.
    pub fn new(key: &str, from: f64, to: f64, points: usize, spacing: Spacing) -> Result<Axis> {
        let def = sweep_key("key", key)?;
        let range = || format!("{}..{}", number(from), number(to));
        if points < 2 {
            return Err(Error::out_of_range(
                &format!("points ({})", def.name),
                points as f64,
                "a sweep needs at least 2 points",
            ));
        }
        if points > MAX_POINTS {
            return Err(Error::out_of_range(
                &format!("points ({})", def.name),
                points as f64,
                &format!("a sweep has at most {MAX_POINTS} points"),
            ));
        }
        if !(from.is_finite() && to.is_finite()) {
            return Err(Error::invalid(
                def.name,
                &range(),
                "both ends of the range must be finite",
            ));
        }
        if from == to {
            return Err(Error::invalid(
                def.name,
                &range(),
                "the two ends of the range are equal: give two different values",
            ));
        }
        if spacing == Spacing::Log && from * to <= 0.0 {
            return Err(Error::invalid(
                def.name,
                &range(),
                "a log scale needs two ends of the same sign, neither zero (use --scale linear)",
            ));
        }
        let last = (points - 1) as f64;
        let values = (0..points)
            .map(|i| {
                if i == 0 {
                    return from;
                }
                if i == points - 1 {
                    return to;
                }
                let t = i as f64 / last;
                let v = match spacing {
                    Spacing::Linear => from * (1.0 - t) + to * t,
                    Spacing::Log => {
                        from.signum()
                            * math::exp(math::ln(from.abs()) * (1.0 - t) + math::ln(to.abs()) * t)
                    }
                };
                // 12 significant digits: 6e-4, not 6.000000000000001e-4, in the
                // files and in the case alike.
                format!("{v:.11e}").parse().unwrap_or(v)
            })
            .collect();
        Ok(Axis {
            key: def,
            values,
            spacing,
        })
    }
}

/// The case of every point of the grid of `axes` over `base` (the first axis
/// outermost: for two axes x, y the order is (x₀, y₀), (x₀, y₁), …), each key set
/// to its value as a plain SI number. Refuses two axes of the same key, more than
/// [`MAX_CELLS`] points for two or more axes, `lyapunov = off` (there would be no
/// regime), and a point whose case is invalid (named by its values).
pub fn grid_cases(base: &CaseBuilder, axes: &[Axis]) -> Result<Vec<Case>> {
    for (i, a) in axes.iter().enumerate() {
        if axes[..i].iter().any(|b| b.key.name == a.key.name) {
            return Err(Error::invalid(
                a.key.name,
                a.key.name,
                "is varied twice: vary two different keys",
            ));
        }
    }
    let n = axes
        .iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.values.len()))
        .unwrap_or(usize::MAX);
    if axes.len() >= 2 && n > MAX_CELLS {
        return Err(Error::out_of_range(
            "grid points",
            n as f64,
            &format!(
                "a regime map has at most {MAX_CELLS} points ({}): use fewer points",
                axes.iter()
                    .map(|a| a.values.len().to_string())
                    .collect::<Vec<_>>()
                    .join(" × ")
            ),
        ));
    }
    let mut cases = Vec::with_capacity(n);
    let mut index = vec![0usize; axes.len()];
    for _ in 0..n {
        let mut b = base.clone();
        for (a, &i) in axes.iter().zip(&index) {
            b.set(a.key.name, &RawValue::Number(a.values[i]), None)?;
        }
        let case = b.build().map_err(|e| at_point(e, axes, &index))?;
        if case.lyapunov == LyapunovMode::Off {
            return Err(Error::invalid(
                "lyapunov",
                "off",
                "a bifurcation diagram or regime map needs the regime analysis: use estimate or precise",
            ));
        }
        cases.push(case);
        // The next index, last axis fastest.
        for k in (0..axes.len()).rev() {
            index[k] += 1;
            if index[k] < axes[k].values.len() {
                break;
            }
            index[k] = 0;
        }
    }
    Ok(cases)
}

/// `e` for the point of the values at `index`: "sweep point: cannot use
/// 'prestretch = 0.5': … (narrow the range)".
fn at_point(e: Error, axes: &[Axis], index: &[usize]) -> Error {
    let at: Vec<String> = axes
        .iter()
        .zip(index)
        .map(|(a, &i)| format!("{} = {}", a.key.name, number(a.values[i])))
        .collect();
    Error::invalid(
        "sweep point",
        &at.join(", "),
        &format!("{e} (narrow the range)"),
    )
}

/// The regime of every case, analysed on the current rayon pool; `done` is called
/// (from a worker thread) as each case ends. The results are in the order of
/// `cases`, each that of [`crate::run::simulate::analyse_regime`] on its case (so bit for
/// bit the same for any number of threads). A stop request
/// ([`crate::base::interrupt`]) ends the whole analysis with [`Error::Interrupted`]: no
/// point is left to stand for a regime it was not given the time to show.
pub fn analyse_cases(
    cases: &[Case],
    done: &(dyn Fn() + Sync),
) -> Result<Vec<Result<RegimeAnalysis>>> {
    use rayon::prelude::*;
    let results: Vec<Result<RegimeAnalysis>> = cases
        .par_iter()
        .with_max_len(1)
        .map(|c| {
            if crate::base::interrupt::requested() {
                return Err(Error::Interrupted);
            }
            let r = crate::run::simulate::analyse_regime(c);
            done();
            r
        })
        .collect();
    if results.iter().any(|r| matches!(r, Err(Error::Interrupted))) {
        return Err(Error::Interrupted);
    }
    Ok(results)
}

/// Most points [`check_work`] estimates one by one; the others are represented by
/// these, evenly spaced (first and last included).
pub const SAMPLED_POINTS: usize = 64;

/// The work of a bifurcation's or regime map's points, at most: the bound T·f*·k of
/// [`crate::run::work::bound`] on at most [`SAMPLED_POINTS`] of them, evenly spaced,
/// scaled to all; each sampled point is checked by [`crate::run::simulate::check_work`]
/// (one that would exhaust its step budget is refused, named by its index).
pub fn check_work(cases: &[Case]) -> Result<crate::run::work::WorkEstimate> {
    let n = cases.len();
    let picks: Vec<usize> = if n <= SAMPLED_POINTS {
        (0..n).collect()
    } else {
        let mut v: Vec<usize> = (0..SAMPLED_POINTS)
            .map(|k| k * (n - 1) / (SAMPLED_POINTS - 1))
            .collect();
        v.dedup();
        v
    };
    let mut total = crate::run::work::WorkEstimate {
        steps: 0.0,
        ring_hz: 0.0,
        measured: false,
        seconds_per_step: crate::run::work::SECONDS_PER_STEP,
    };
    let mut seconds = 0.0;
    for &i in &picks {
        let c = &cases[i];
        crate::run::simulate::check_work(c).map_err(|e| match e {
            Error::InvalidValue { expected, .. } => {
                Error::invalid("point", &format!("{} of {n}", i + 1), &expected)
            }
            e => e,
        })?;
        let w = match crate::run::work::bound(c)? {
            Ok(w) => w,
            Err(ring_hz) => crate::run::work::WorkEstimate {
                steps: c.duration * ring_hz * crate::run::work::STEPS_PER_RING,
                ring_hz,
                measured: false,
                seconds_per_step: crate::run::work::SECONDS_PER_STEP,
            },
        };
        total.steps += w.steps;
        total.ring_hz = total.ring_hz.max(w.ring_hz);
        total.measured |= w.measured;
        seconds += w.seconds();
    }
    let scale = n as f64 / picks.len().max(1) as f64;
    total.steps *= scale;
    if total.steps > 0.0 {
        total.seconds_per_step = seconds * scale / total.steps;
    }
    Ok(total)
}

/// The threads [`analyse_cases`] runs on (those of the current rayon pool).
pub fn threads() -> usize {
    rayon::current_num_threads()
}

/// The ranges [first, last] of consecutive `values` whose result is chaotic (for a
/// summary of a bifurcation diagram), in the order of `values`.
pub fn chaotic_ranges(values: &[f64], results: &[Result<RegimeAnalysis>]) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut open = false;
    for (v, r) in values.iter().zip(results) {
        let chaotic = matches!(r, Ok(a) if a.regime == Regime::Chaotic);
        match (chaotic, open) {
            (true, true) => out.last_mut().expect("an open range").1 = *v,
            (true, false) => out.push((*v, *v)),
            _ => {}
        }
        open = chaotic;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_are_spaced_with_exact_ends() {
        let a = Axis::new("voltage", 1e3, 12e3, 12, Spacing::Linear).unwrap();
        assert_eq!(a.values.len(), 12);
        assert_eq!((a.values[0], a.values[11]), (1e3, 12e3));
        assert!((a.values[1] - 2e3).abs() < 1e-9);
        let l = Axis::new("frequency", 1.0, 100.0, 3, Spacing::Log).unwrap();
        assert_eq!(l.values[0], 1.0);
        assert!((l.values[1] - 10.0).abs() < 1e-12);
        assert_eq!(l.values[2], 100.0);
        let down = Axis::new("thickness", 1e-3, 2e-4, 5, Spacing::Linear).unwrap();
        assert!(down.values.windows(2).all(|w| w[1] < w[0]));
    }

    #[test]
    fn bad_axes_are_refused_with_reasons() {
        let e = |r: Result<Axis>| r.unwrap_err().to_string();
        assert!(e(Axis::new("voltage", 1.0, 2.0, 1, Spacing::Linear)).contains("at least 2"));
        assert!(e(Axis::new(
            "voltage",
            1.0,
            2.0,
            MAX_POINTS + 1,
            Spacing::Linear
        ))
        .contains("at most 100000"));
        assert!(e(Axis::new("voltage", 1.0, 1.0, 5, Spacing::Linear)).contains("equal"));
        assert!(e(Axis::new("voltage", -1.0, 1.0, 5, Spacing::Log)).contains("same sign"));
        assert!(
            e(Axis::new("voltag", 1.0, 2.0, 5, Spacing::Linear)).contains("did you mean voltage")
        );
        assert!(e(Axis::new("material", 1.0, 2.0, 5, Spacing::Linear)).contains("not a number"));
        assert!(e(Axis::new("output-step", 1.0, 2.0, 5, Spacing::Linear)).contains("not used"));
        assert!(sweep_key("vary", "damping-ratio").is_ok());
        assert!("LOG".parse::<Spacing>().is_ok() && "cubic".parse::<Spacing>().is_err());
    }

    #[test]
    fn grids_are_first_axis_outermost_and_checked() {
        let mut base = CaseBuilder::new();
        base.set("duration", &RawValue::Text("0.1s".into()), None)
            .unwrap();
        let x = Axis::new("voltage", 1e3, 2e3, 2, Spacing::Linear).unwrap();
        let y = Axis::new("frequency", 5.0, 10.0, 3, Spacing::Linear).unwrap();
        let cases = grid_cases(&base, &[x.clone(), y.clone()]).unwrap();
        let pairs: Vec<(f64, f64)> = cases
            .iter()
            .map(|c| (c.drive.amplitude(), c.drive.frequency()))
            .collect();
        assert_eq!(pairs[0], (1e3, 5.0));
        assert_eq!(pairs[1], (1e3, 7.5));
        assert_eq!(pairs[3], (2e3, 5.0));
        assert_eq!(pairs.len(), 6);
        assert!(grid_cases(&base, &[x.clone(), x.clone()]).is_err());
        // The default duration follows each point's frequency.
        let f = Axis::new("frequency", 0.1, 10.0, 2, Spacing::Linear).unwrap();
        let c = grid_cases(&CaseBuilder::new(), &[f]).unwrap();
        assert_eq!((c[0].duration, c[1].duration), (30.0, 5.0));
        // An invalid point is named.
        let p = Axis::new("prestretch", 0.5, 1.5, 3, Spacing::Linear).unwrap();
        let e = grid_cases(&base, &[p]).unwrap_err().to_string();
        assert!(e.contains("prestretch = 0.5"), "{e}");
        let big = Axis::new("voltage", 1e3, 2e3, 101, Spacing::Linear).unwrap();
        let big_y = Axis::new("frequency", 5.0, 10.0, 100, Spacing::Linear).unwrap();
        let e = grid_cases(&base, &[big, big_y]).unwrap_err().to_string();
        assert!(e.contains("at most 10000"), "{e}");
        let mut off = base.clone();
        off.set("lyapunov", &RawValue::Text("off".into()), None)
            .unwrap();
        assert!(grid_cases(&off, &[y]).is_err());
    }

    #[test]
    fn chaotic_ranges_join_neighbours() {
        let a = |regime| {
            Ok(RegimeAnalysis {
                regime,
                lyapunov: None,
                attractor: None,
                strobes: Vec::new(),
                cycle_error: None,
                note: None,
                resolution: 0.0,
                carried: false,
                stats: Default::default(),
            })
        };
        let c = Regime::Chaotic;
        let p = Regime::Periodic { multiple: 1 };
        let r = vec![a(p), a(c), a(c), a(p), a(c)];
        assert_eq!(
            chaotic_ranges(&[1.0, 2.0, 3.0, 4.0, 5.0], &r),
            [(2.0, 3.0), (5.0, 5.0)]
        );
    }
}
