//! Ranking a study's designs with the radar-chart method (the paper's Section
//! 3.3–3.4, Figs. 10–11).
//!
//! Each design row (one parameter value, i.e. one case of an OAT study) carries the
//! five indicators x = (As, Mp, Ts, λmax, λmin). Each indicator j is normalised to
//! [0, 1] over a set of rows, with a direction:
//!
//! - larger is better: x̂ = (x − min)/(max − min);
//! - smaller is better: x̂ = (max − x)/(max − min).
//!
//! Defaults: As, λmax larger is better; Mp, Ts smaller is better; λmin smaller is
//! better (more compression). A degenerate range (max = min) normalises every row to
//! [`DEGENERATE_SCORE`] = 1 (no value is worse than another), never NaN. A missing Ts
//! (the response never settles) scores 0 (worst) and takes no part in min/max; a row
//! whose run failed scores 0 on every axis.
//!
//! Scores of a normalised row r: the weighted sum S = Σ wⱼ r̂ⱼ / Σ wⱼ and the radar
//! polygon area fraction A = Σⱼ r̂ⱼ r̂ⱼ₊₁ / 5 (the polygon's area relative to the full
//! pentagon; axes equally spaced). Both lie in [0, 1].
//!
//! - **Per-parameter radars** (Fig. 10a–g): rows normalised within their group.
//! - **Global ranking** (Fig. 10h): all rows normalised together, ranked by S.
//! - **Best value per parameter**: the row with the largest group-normalised S.
//! - **Comprehensive radar** (Fig. 11): the best rows of all parameters normalised
//!   among themselves and ranked by S: which parameter's best value performs best
//!   against the others' best values.
//! - **Influence**: the spread (max − min) of the globally normalised S across each
//!   parameter's values: how much choosing that parameter well matters. **The most
//!   influential parameter is the one to fix first** (`parameter_influence.csv`); the
//!   comprehensive ranking does not say which parameter matters most, only whose best
//!   value scores highest.
//!
//! Robustness: weights must be finite, ≥ 0 and not all zero ([`DesignSettings::validate`]);
//! any such weights (up to f64::MAX) and any indicator values (NaN and ±inf count as
//! missing) give scores in [0, 1], never NaN, so the best case is always ranked first.

use crate::base::error::{Error, Result};
use std::fmt;
use std::str::FromStr;

/// Number of radar axes.
pub const AXES: usize = 5;

/// Score of every row on an axis whose values are all equal.
pub const DEGENERATE_SCORE: f64 = 1.0;

/// The five radar indicators, in axis order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Indicator {
    /// Steady-state amplitude As.
    SteadyAmplitude,
    /// Overshoot Mp.
    Overshoot,
    /// Settling time Ts.
    SettlingTime,
    /// Maximum stretch λmax.
    LambdaMax,
    /// Minimum stretch λmin.
    LambdaMin,
}

impl Indicator {
    /// Axis order.
    pub const ALL: [Indicator; AXES] = [
        Indicator::SteadyAmplitude,
        Indicator::Overshoot,
        Indicator::SettlingTime,
        Indicator::LambdaMax,
        Indicator::LambdaMin,
    ];

    /// Short name (`As`, `Mp`, `Ts`, `lambda_max`, `lambda_min`).
    pub fn name(self) -> &'static str {
        match self {
            Indicator::SteadyAmplitude => "As",
            Indicator::Overshoot => "Mp",
            Indicator::SettlingTime => "Ts",
            Indicator::LambdaMax => "lambda_max",
            Indicator::LambdaMin => "lambda_min",
        }
    }
}

impl FromStr for Indicator {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        let k = s.trim().to_ascii_lowercase().replace(['-', ' '], "_");
        Ok(match k.as_str() {
            "as" | "steady_amplitude" => Indicator::SteadyAmplitude,
            "mp" | "overshoot" | "overshoot_percent" => Indicator::Overshoot,
            "ts" | "settling_time" => Indicator::SettlingTime,
            "lambda_max" | "lmax" | "λmax" => Indicator::LambdaMax,
            "lambda_min" | "lmin" | "λmin" => Indicator::LambdaMin,
            _ => {
                return Err(Error::invalid(
                    "indicator",
                    s,
                    "expected one of As, Mp, Ts, lambda_max, lambda_min",
                ))
            }
        })
    }
}

/// Which way an indicator is better.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// Larger values are better.
    Larger,
    /// Smaller values are better.
    Smaller,
}

impl fmt::Display for Direction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Direction::Larger => "max",
            Direction::Smaller => "min",
        })
    }
}

impl FromStr for Direction {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "max" | "larger" | "high" | "+" => Ok(Direction::Larger),
            "min" | "smaller" | "low" | "-" => Ok(Direction::Smaller),
            _ => Err(Error::invalid("direction", s, "expected max or min")),
        }
    }
}

/// Weights and directions of the five indicators.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignSettings {
    /// Weight per axis (≥ 0, not all zero).
    pub weights: [f64; AXES],
    /// Direction per axis.
    pub directions: [Direction; AXES],
}

impl Default for DesignSettings {
    fn default() -> Self {
        use Direction::*;
        DesignSettings {
            weights: [1.0; AXES],
            directions: [Larger, Smaller, Smaller, Larger, Smaller],
        }
    }
}

impl DesignSettings {
    /// Checks the weights.
    pub fn validate(&self) -> Result<()> {
        if let Some(j) = self
            .weights
            .iter()
            .position(|w| !(w.is_finite() && *w >= 0.0))
        {
            return Err(Error::invalid(
                "weights",
                &format!("{}={}", Indicator::ALL[j].name(), self.weights[j]),
                "each weight must be a finite number >= 0",
            ));
        }
        if self.weights.iter().all(|w| *w == 0.0) {
            return Err(Error::invalid(
                "weights",
                "all zero",
                "at least one weight must be > 0",
            ));
        }
        Ok(())
    }

    /// Applies `As=2,Mp=1,…` to the weights.
    pub fn set_weights(&mut self, spec: &str) -> Result<()> {
        for (ind, value) in parse_pairs(spec)? {
            let w: f64 = value
                .parse()
                .map_err(|_| Error::invalid("weights", &value, "expected a number"))?;
            self.weights[axis(ind)] = w;
        }
        self.validate()
    }

    /// Applies `As=max,lambda_min=min,…` to the directions.
    pub fn set_directions(&mut self, spec: &str) -> Result<()> {
        for (ind, value) in parse_pairs(spec)? {
            self.directions[axis(ind)] = value.parse()?;
        }
        Ok(())
    }
}

fn axis(ind: Indicator) -> usize {
    Indicator::ALL
        .iter()
        .position(|i| *i == ind)
        .expect("every indicator is an axis")
}

/// `NAME=VALUE` pairs; an empty list or an indicator named twice is refused (the
/// second value would silently replace the first).
fn parse_pairs(spec: &str) -> Result<Vec<(Indicator, String)>> {
    let pairs: Vec<(Indicator, String)> = spec
        .split(',')
        .filter(|p| !p.trim().is_empty())
        .map(|p| {
            let (k, v) = p.split_once('=').ok_or_else(|| {
                Error::invalid("design setting", p, "expected NAME=VALUE, e.g. As=2")
            })?;
            Ok((k.parse()?, v.trim().to_string()))
        })
        .collect::<Result<_>>()?;
    if pairs.is_empty() {
        return Err(Error::invalid(
            "design setting",
            spec,
            "expected NAME=VALUE pairs separated by commas, e.g. As=2,Mp=1",
        ));
    }
    for (i, (ind, _)) in pairs.iter().enumerate() {
        if pairs[..i].iter().any(|(other, _)| other == ind) {
            return Err(Error::invalid(
                "design setting",
                spec,
                &format!("{} is given twice", ind.name()),
            ));
        }
    }
    Ok(pairs)
}

/// One design row.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Case id.
    pub id: usize,
    /// Parameter group (e.g. `length`).
    pub group: String,
    /// Value label (e.g. `40mm`).
    pub label: String,
    /// Whether the run completed.
    pub ok: bool,
    /// (As, Mp, Ts, λmax, λmin); `None` where undefined (e.g. Ts of a response that
    /// never settles).
    pub values: [Option<f64>; AXES],
}

/// A normalised, scored row.
#[derive(Debug, Clone, PartialEq)]
pub struct Scored {
    /// Case id.
    pub id: usize,
    /// Group.
    pub group: String,
    /// Label.
    pub label: String,
    /// Normalised indicators in [0, 1].
    pub normalized: [f64; AXES],
    /// Weighted score S.
    pub score: f64,
    /// Radar area fraction A.
    pub area: f64,
}

/// Normalises `rows` among themselves and scores them (in input order).
///
/// Non-finite indicator values (NaN, ±inf, e.g. from a hand-edited cases.csv) count
/// as missing: they score 0 and take no part in min/max. The arithmetic is scaled so
/// that any finite values, up to ±f64::MAX, normalise into [0, 1] without overflow.
pub fn normalize(rows: &[&Row], settings: &DesignSettings) -> Vec<Scored> {
    let mut lo = [f64::INFINITY; AXES];
    let mut hi = [f64::NEG_INFINITY; AXES];
    for r in rows.iter().filter(|r| r.ok) {
        for j in 0..AXES {
            if let Some(x) = r.values[j].filter(|x| x.is_finite()) {
                lo[j] = lo[j].min(x);
                hi[j] = hi[j].max(x);
            }
        }
    }
    // (x − lo)/(hi − lo); when hi − lo overflows (1e308 − (−1e308)), with everything
    // halved first.
    let unit = |x: f64, j: usize| -> f64 {
        let (mut x, mut l, mut h) = (x, lo[j], hi[j]);
        if !(h - l).is_finite() {
            (x, l, h) = (0.5 * x, 0.5 * l, 0.5 * h);
        }
        let t = match settings.directions[j] {
            Direction::Larger => (x - l) / (h - l),
            Direction::Smaller => (h - x) / (h - l),
        };
        t.clamp(0.0, 1.0)
    };
    rows.iter()
        .map(|r| {
            let mut n = [0.0; AXES];
            if r.ok {
                for j in 0..AXES {
                    n[j] = match r.values[j].filter(|x| x.is_finite()) {
                        None => 0.0,
                        Some(_) if hi[j] <= lo[j] => DEGENERATE_SCORE,
                        Some(x) => unit(x, j),
                    };
                }
            }
            Scored {
                id: r.id,
                group: r.group.clone(),
                label: r.label.clone(),
                normalized: n,
                score: weighted_score(&n, settings),
                area: radar_area(&n),
            }
        })
        .collect()
}

/// S = Σ wⱼ r̂ⱼ / Σ wⱼ; when Σ wⱼ overflows, the weights are divided by the largest first, so
/// that weights up to f64::MAX (`As=1e308,Mp=1e308`) neither overflow nor give NaN.
/// With r̂ ∈ [0, 1] and valid weights ([`DesignSettings::validate`]) S ∈ [0, 1].
pub fn weighted_score(n: &[f64; AXES], settings: &DesignSettings) -> f64 {
    let mut w = settings.weights;
    let sum: f64 = w.iter().sum();
    if !(sum.is_finite() && sum > 1e-300) {
        let largest = w.iter().copied().fold(0.0, f64::max);
        w = w.map(|x| x / largest);
    }
    let total: f64 = w.iter().sum();
    let s = n.iter().zip(&w).map(|(x, w)| x * w).sum::<f64>() / total;
    s.clamp(0.0, 1.0)
}

/// Area of the radar polygon with radii `n` on equally spaced axes, relative to the
/// polygon with all radii 1: Σⱼ r̂ⱼ r̂ⱼ₊₁ / N.
pub fn radar_area(n: &[f64; AXES]) -> f64 {
    (0..AXES).map(|j| n[j] * n[(j + 1) % AXES]).sum::<f64>() / AXES as f64
}

/// Influence of one parameter: the spread of its values' global scores.
#[derive(Debug, Clone, PartialEq)]
pub struct Influence {
    /// Group.
    pub group: String,
    /// max S − min S over the group's values (global normalisation).
    pub spread: f64,
    /// The best value's label.
    pub best_label: String,
    /// The best value's score on the comprehensive radar.
    pub comprehensive_score: f64,
}

/// The full result of the design method.
#[derive(Debug, Clone, PartialEq)]
pub struct Ranking {
    /// Per-parameter radars: rows normalised within their group (input order).
    pub per_group: Vec<Scored>,
    /// All rows normalised together, best first (ties by case id).
    pub global: Vec<Scored>,
    /// The best value of each group (group order of first appearance).
    pub best_per_group: Vec<Scored>,
    /// The best values normalised among themselves, best first (Fig. 11's radar; not
    /// the order in which to fix the parameters, see [`Ranking::influence`]).
    pub comprehensive: Vec<Scored>,
    /// Parameters by influence, largest spread first: the first is the parameter to
    /// fix first.
    pub influence: Vec<Influence>,
}

fn sort_best_first(v: &mut [Scored]) {
    v.sort_by(|a, b| b.score.total_cmp(&a.score).then(a.id.cmp(&b.id)));
}

/// Runs the design method on `rows`.
pub fn rank(rows: &[Row], settings: &DesignSettings) -> Result<Ranking> {
    settings.validate()?;
    if rows.is_empty() {
        return Err(Error::invalid(
            "rank",
            "no rows",
            "need at least one case to rank",
        ));
    }
    let mut groups: Vec<String> = Vec::new();
    for r in rows {
        if !groups.contains(&r.group) {
            groups.push(r.group.clone());
        }
    }
    let mut per_group = Vec::with_capacity(rows.len());
    let mut best_per_group = Vec::new();
    for g in &groups {
        let members: Vec<&Row> = rows.iter().filter(|r| &r.group == g).collect();
        let scored = normalize(&members, settings);
        let mut sorted = scored.clone();
        sort_best_first(&mut sorted);
        best_per_group.push(sorted[0].clone());
        per_group.extend(scored);
    }
    per_group.sort_by_key(|s| s.id);
    let all: Vec<&Row> = rows.iter().collect();
    let mut global = normalize(&all, settings);
    let best_rows: Vec<&Row> = best_per_group
        .iter()
        .map(|b| rows.iter().find(|r| r.id == b.id).expect("best row exists"))
        .collect();
    let mut comprehensive = normalize(&best_rows, settings);
    sort_best_first(&mut comprehensive);
    let mut influence: Vec<Influence> = groups
        .iter()
        .map(|g| {
            let scores: Vec<f64> = global
                .iter()
                .filter(|s| &s.group == g)
                .map(|s| s.score)
                .collect();
            let spread = scores.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                - scores.iter().copied().fold(f64::INFINITY, f64::min);
            let best = best_per_group
                .iter()
                .find(|b| &b.group == g)
                .expect("each group has a best");
            let comp = comprehensive
                .iter()
                .find(|c| &c.group == g)
                .map_or(0.0, |c| c.score);
            Influence {
                group: g.clone(),
                spread,
                best_label: best.label.clone(),
                comprehensive_score: comp,
            }
        })
        .collect();
    influence.sort_by(|a, b| b.spread.total_cmp(&a.spread).then(a.group.cmp(&b.group)));
    sort_best_first(&mut global);
    Ok(Ranking {
        per_group,
        global,
        best_per_group,
        comprehensive,
        influence,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn row(id: usize, group: &str, label: &str, v: [Option<f64>; AXES]) -> Row {
        Row {
            id,
            group: group.into(),
            label: label.into(),
            ok: true,
            values: v,
        }
    }

    #[test]
    fn normalisation_by_hand() {
        // As: 1, 2, 3 (larger better) → 0, .5, 1; Mp: 10, 20, 30 (smaller) → 1, .5, 0.
        let rows = [
            row(
                0,
                "g",
                "a",
                [Some(1.0), Some(10.0), Some(0.125), Some(1.0), Some(0.5)],
            ),
            row(
                1,
                "g",
                "b",
                [Some(2.0), Some(20.0), None, Some(1.5), Some(0.375)],
            ),
            row(
                2,
                "g",
                "c",
                [Some(3.0), Some(30.0), Some(0.25), Some(2.0), Some(0.25)],
            ),
        ];
        let refs: Vec<&Row> = rows.iter().collect();
        let s = normalize(&refs, &DesignSettings::default());
        assert_eq!(s[0].normalized, [0.0, 1.0, 1.0, 0.0, 0.0]);
        assert_eq!(s[1].normalized, [0.5, 0.5, 0.0, 0.5, 0.5]); // missing Ts: worst
        assert_eq!(s[2].normalized, [1.0, 0.0, 0.0, 1.0, 1.0]);
        assert_relative_eq!(s[0].score, 2.0 / 5.0);
        assert_relative_eq!(s[1].score, 2.0 / 5.0);
        assert_relative_eq!(s[2].score, 3.0 / 5.0);
        // Area: Σ rⱼrⱼ₊₁/5; row 2: 1·0 + 0·0 + 0·1 + 1·1 + 1·1 = 2 → 0.4.
        assert_relative_eq!(s[2].area, 0.4);
        assert_relative_eq!(s[1].area, (0.25 + 0.0 + 0.0 + 0.25 + 0.25) / 5.0);
    }

    #[test]
    fn degenerate_axis_is_a_constant_not_nan() {
        let rows = [
            row(
                0,
                "g",
                "a",
                [Some(1.0), Some(5.0), None, Some(2.0), Some(0.4)],
            ),
            row(
                1,
                "g",
                "b",
                [Some(1.0), Some(5.0), None, Some(2.0), Some(0.4)],
            ),
        ];
        let refs: Vec<&Row> = rows.iter().collect();
        for s in normalize(&refs, &DesignSettings::default()) {
            assert_eq!(s.normalized, [1.0, 1.0, 0.0, 1.0, 1.0]);
            assert!(s.score.is_finite() && s.area.is_finite());
        }
    }

    #[test]
    fn failed_rows_score_zero_and_do_not_set_the_range() {
        let mut bad = row(
            2,
            "g",
            "x",
            [Some(100.0), Some(0.0), Some(0.0), Some(100.0), Some(-5.0)],
        );
        bad.ok = false;
        let rows = [
            row(
                0,
                "g",
                "a",
                [Some(1.0), Some(1.0), Some(1.0), Some(1.0), Some(1.0)],
            ),
            row(
                1,
                "g",
                "b",
                [Some(2.0), Some(2.0), Some(2.0), Some(2.0), Some(2.0)],
            ),
            bad,
        ];
        let refs: Vec<&Row> = rows.iter().collect();
        let s = normalize(&refs, &DesignSettings::default());
        assert_eq!(s[2].normalized, [0.0; AXES]);
        assert_eq!(s[1].normalized[0], 1.0);
    }

    #[test]
    fn weights_and_directions_change_the_ranking() {
        let rows = [
            row(
                0,
                "v",
                "low",
                [Some(1.0), Some(1.0), Some(1.0), Some(1.0), Some(1.0)],
            ),
            row(
                1,
                "v",
                "high",
                [Some(2.0), Some(2.0), Some(2.0), Some(2.0), Some(2.0)],
            ),
        ];
        let mut s = DesignSettings::default();
        // Default: high wins As, λmax; low wins Mp, Ts, λmin → 3:2 for low.
        assert_eq!(rank(&rows, &s).unwrap().global[0].label, "low");
        s.set_weights("As=10").unwrap();
        assert_eq!(rank(&rows, &s).unwrap().global[0].label, "high");
        let mut d = DesignSettings::default();
        d.set_directions("Mp=max,Ts=max,lambda_min=max").unwrap();
        assert_eq!(rank(&rows, &d).unwrap().global[0].label, "high");
        assert!(DesignSettings::default()
            .set_weights("As=0,Mp=0,Ts=0,lambda_max=0,lambda_min=0")
            .is_err());
        assert!(DesignSettings::default().set_weights("Q=1").is_err());
        assert!(DesignSettings::default().set_weights("As=-1").is_err());
    }

    #[test]
    fn comprehensive_and_influence_by_hand() {
        // Group "a" spans a wide range of quality, group "b" a narrow one.
        let rows = [
            row(
                0,
                "a",
                "a0",
                [Some(0.0), Some(4.0), Some(4.0), Some(0.0), Some(4.0)],
            ),
            row(
                1,
                "a",
                "a1",
                [Some(4.0), Some(0.0), Some(0.0), Some(4.0), Some(0.0)],
            ),
            row(
                2,
                "b",
                "b0",
                [Some(2.0), Some(2.0), Some(2.0), Some(2.0), Some(2.0)],
            ),
            row(
                3,
                "b",
                "b1",
                [Some(2.5), Some(2.0), Some(2.0), Some(2.0), Some(2.0)],
            ),
        ];
        let r = rank(&rows, &DesignSettings::default()).unwrap();
        assert_eq!(
            r.best_per_group
                .iter()
                .map(|b| b.label.as_str())
                .collect::<Vec<_>>(),
            ["a1", "b1"]
        );
        assert_eq!(r.influence[0].group, "a");
        assert_relative_eq!(r.influence[0].spread, 1.0);
        // Global: a1 perfect (1.0); b1: As 2.5/4, others 0.5 → (0.625 + 4·0.5)/5.
        assert_eq!(r.global[0].label, "a1");
        let b1 = r.global.iter().find(|s| s.label == "b1").unwrap();
        assert_relative_eq!(b1.score, (0.625 + 2.0) / 5.0);
        assert_relative_eq!(r.influence[1].spread, 0.125 / 5.0, epsilon = 1e-15);
        assert_eq!(r.comprehensive[0].label, "a1");
        assert_eq!(r.per_group.len(), 4);
    }
}
