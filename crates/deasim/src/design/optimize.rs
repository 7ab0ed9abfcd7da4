//! A multi-objective design problem over a study's baseline: which designs of a
//! few varied keys are Pareto-optimal for some indicators, under constraints. The
//! problem is defined here (parsed from TOML, no I/O but the file); it is solved by
//! NSGA-II ([`crate::design::pareto`]), generation by generation, by the study engine
//! (`deasim_study::optimize_files`, `deasim optimize`).
//!
//! ```toml
//! [baseline]                # any case key; the paper's baseline otherwise
//! duration = "1s"
//! [optimize]
//! objectives = ["max steady_amplitude", "min overshoot_percent"]
//! constraints = ["lambda_min >= 0.25", "voltage <= 0.8 * pull_in_voltage"]
//! population = 64           # even, ≥ 4
//! generations = 60          # generation 0 (the initial sample) included
//! seed = 1
//! [vary]                    # the ranges and lists of a sensitivity study
//! length = { min = "5mm", max = "40mm" }
//! thickness = { min = "0.2mm", max = "1mm", scale = "log" }
//! material = ["VHB4910", "PDMS-SC1"]
//! ```
//!
//! ## Objectives
//! `max NAME` or `min NAME`, NAME a numeric result column of `cases.csv`
//! ([`INDICATORS`]). The optimiser minimises, so a maximised objective enters as
//! fᵢ = −yᵢ and a minimised one as fᵢ = yᵢ; every file and table shows yᵢ, the
//! indicator in its natural sign.
//!
//! ## Constraints
//! `LHS op RHS` with op one of `<=`, `>=`, `<`, `>`; each side a number (SI), a name
//! or `NUMBER * NAME`. A name is a numeric result column ([`INDICATORS`]), a numeric
//! case key (`voltage`, `length`, …, its value in SI) or [`PULL_IN_VOLTAGE`], the
//! case's own static pull-in voltage V_c (one-eighth model, V;
//! [`crate::physics::model::DeaModel::critical_voltage`]). Constraint i is turned into a
//! value gᵢ, satisfied when gᵢ ≤ 0:
//!
//! - `lhs <= rhs`: gᵢ = (lhs − rhs) / |rhs|; `lhs >= rhs`: gᵢ = (rhs − lhs) / |rhs|;
//! - the division by |rhs| (skipped when rhs = 0) **normalises** each constraint to
//!   a relative violation, so that a 10 % excess of a voltage and a 10 % shortfall
//!   of a stretch weigh the same in the total violation CV = Σᵢ max(0, gᵢ)
//!   ([`crate::design::pareto::Evaluation::from_constraints`]);
//! - `<` and `>` are the same as `<=` and `>=` except that gᵢ = 0 (the boundary) is
//!   a violation (by the smallest positive number);
//! - a film without a static pull-in (strain stiffening removes the snap-through)
//!   has V_c = +∞: gᵢ is then the limit of the formula, −1 for `x <= k·V_c`
//!   (k > 0: satisfied) and +1 for `x >= k·V_c`.
//!
//! ## Failed designs
//! A case that is invalid, whose run fails (collapse, …), that is chaotic (its
//! one-period indicators are one draw from its attractor), or that lacks an
//! objective or constraint value (a Ts that never settles) is a failed evaluation
//! ([`crate::design::pareto::Evaluation::failed`]): infeasible, worse than every design with
//! a finite violation, never on the front.
//!
//! ## Variables
//! A range factor `{ min, max, scale }` is a [`crate::design::pareto::Variable::linear`] or
//! [`crate::design::pareto::Variable::log`] variable in SI; a list of values is a
//! [`crate::design::pareto::Variable::levels`] variable whose level k is the k-th value as
//! written.

use crate::base::error::{Error, Result};
use crate::base::input::suggest;
use crate::design::pareto::{Evaluation, Settings, Variable};
use crate::design::sensitivity::Factor;
use crate::design::space::Scale;
use crate::design::study::{PlannedCase, SpaceKind, Study};
use crate::run::case::Case;
use crate::run::case::{canonical_key, KeyValue, RawValue, CASE_KEYS};
use std::path::Path;

/// The numeric result columns of `cases.csv` an objective or a constraint may name,
/// with the unit of each (`—` for a pure number) and the symbol used in figures.
pub const INDICATORS: [(&str, &str, &str); 36] = [
    ("steady_amplitude", "—", "As"),
    ("overshoot_percent", "%", "Mp"),
    ("overshoot_signed_percent", "%", "Mp (signed)"),
    ("settling_time", "s", "Ts"),
    ("lambda_max", "—", "λmax"),
    ("lambda_min", "—", "λmin"),
    ("dominant_frequency_hz", "Hz", "dominant frequency"),
    ("natural_frequency_hz", "Hz", "natural frequency"),
    ("prestress_pa", "Pa", "pre-stress"),
    ("rhs_evaluations", "—", "RHS evaluations"),
    ("regime_period_multiple", "—", "period multiple"),
    ("largest_lyapunov_exponent_per_s", "1/s", "λ₁"),
    ("lyapunov_half_width_per_s", "1/s", "λ₁ half-width"),
    ("attractor_amplitude_min", "—", "attractor As min"),
    ("attractor_amplitude_mean", "—", "attractor As mean"),
    ("attractor_amplitude_max", "—", "attractor As max"),
    ("static_pull_in_voltage_v", "V", "V_c"),
    ("dynamic_pull_in_voltage_v", "V", "V_d"),
    ("static_pull_in_margin", "—", "pull-in margin (static)"),
    ("dynamic_pull_in_margin", "—", "pull-in margin (step)"),
    ("limit_time_s", "s", "first limit time"),
    ("peak_true_field_v_per_m", "V/m", "peak true field"),
    ("breakdown_margin", "—", "breakdown margin"),
    ("rupture_margin", "—", "rupture margin"),
    ("min_in_plane_stress_pa", "Pa", "min in-plane stress"),
    ("stroke_m", "m", "stroke"),
    ("area_strain_percent", "%", "area strain"),
    ("capacitance_f", "F", "capacitance"),
    ("current_peak_a", "A", "peak current"),
    ("power_peak_w", "W", "peak power"),
    ("power_mean_w", "W", "mean power"),
    ("energy_supplied_per_period_j", "J", "energy per period"),
    ("blocked_force_n", "N", "blocked force"),
    ("free_stroke_m", "m", "free stroke"),
    ("load_work_per_period_j", "J", "load work per period"),
    ("efficiency", "—", "efficiency"),
];

/// The result columns of `cases.csv` that are text, refused as objectives.
pub const TEXT_COLUMNS: [&str; 4] = ["status", "reason", "regime", "limit"];

/// The name of the case's static pull-in voltage in a constraint.
pub const PULL_IN_VOLTAGE: &str = "pull_in_voltage";

/// The top-level tables of an optimisation file.
const TOP: [&str; 4] = ["name", "baseline", "optimize", "vary"];
/// The keys of `[optimize]`.
const SETTINGS: [&str; 5] = [
    "objectives",
    "constraints",
    "population",
    "generations",
    "seed",
];

/// The unit and figure symbol of an indicator ([`INDICATORS`]).
pub fn indicator(name: &str) -> Option<(&'static str, &'static str)> {
    INDICATORS
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|(_, u, s)| (*u, *s))
}

/// Whether an objective is minimised or maximised.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sense {
    /// Smaller is better.
    Min,
    /// Larger is better.
    Max,
}

impl Sense {
    /// `min` or `max`.
    pub fn name(self) -> &'static str {
        match self {
            Sense::Min => "min",
            Sense::Max => "max",
        }
    }
}

/// One objective: an indicator and its sense.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Objective {
    /// The indicator ([`INDICATORS`]).
    pub name: String,
    /// Minimised or maximised.
    pub sense: Sense,
}

impl Objective {
    /// Parses `max NAME` / `min NAME`.
    pub fn parse(text: &str) -> std::result::Result<Objective, String> {
        let mut words = text.split_whitespace();
        let (sense, name) = match (words.next(), words.next(), words.next()) {
            (Some("max"), Some(n), None) => (Sense::Max, n),
            (Some("min"), Some(n), None) => (Sense::Min, n),
            _ => {
                return Err(format!(
                    "objective '{text}': write \"max NAME\" or \"min NAME\" (e.g. \"max steady_amplitude\")"
                ))
            }
        };
        check_indicator(name, "objective").map(|name| Objective {
            name: name.to_string(),
            sense,
        })
    }

    /// How it reads: `max steady_amplitude`.
    pub fn text(&self) -> String {
        format!("{} {}", self.sense.name(), self.name)
    }

    /// The value the optimiser minimises: y for `min`, −y for `max`.
    pub fn minimised(&self, y: f64) -> f64 {
        match self.sense {
            Sense::Min => y,
            Sense::Max => -y,
        }
    }
}

/// An indicator name, or why it is not one.
fn check_indicator<'a>(name: &'a str, what: &str) -> std::result::Result<&'a str, String> {
    if indicator(name).is_some() {
        return Ok(name);
    }
    let names: Vec<&str> = INDICATORS.iter().map(|(n, _, _)| *n).collect();
    if TEXT_COLUMNS.contains(&name) {
        return Err(format!(
            "{what} '{name}': the column is text, not a number; use one of {}",
            names.join(", ")
        ));
    }
    let hint = suggest(name, &names)
        .map(|s| format!(" (did you mean '{s}'?)"))
        .unwrap_or_default();
    Err(format!(
        "{what} '{name}' is not a numeric column of cases.csv{hint}; use one of {}",
        names.join(", ")
    ))
}

/// A comparison of a constraint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Op {
    /// `<=`.
    Le,
    /// `<`.
    Lt,
    /// `>=`.
    Ge,
    /// `>`.
    Gt,
}

impl Op {
    /// As written.
    pub fn symbol(self) -> &'static str {
        match self {
            Op::Le => "<=",
            Op::Lt => "<",
            Op::Ge => ">=",
            Op::Gt => ">",
        }
    }
}

/// One side of a constraint.
#[derive(Debug, Clone, PartialEq)]
pub enum Term {
    /// A number (SI).
    Number(f64),
    /// `factor * name` (factor 1 for a bare name).
    Name {
        /// The multiplier.
        factor: f64,
        /// An indicator, a numeric case key or [`PULL_IN_VOLTAGE`].
        name: String,
    },
}

impl Term {
    /// Its value, given the value of each name (`None`: missing).
    fn value(&self, value: &dyn Fn(&str) -> Option<f64>) -> Option<f64> {
        match self {
            Term::Number(x) => Some(*x),
            Term::Name { factor, name } => value(name).map(|v| factor * v),
        }
    }
}

/// One constraint `lhs op rhs`.
#[derive(Debug, Clone, PartialEq)]
pub struct Constraint {
    /// As written (trimmed).
    pub text: String,
    /// Left side.
    pub lhs: Term,
    /// The comparison.
    pub op: Op,
    /// Right side.
    pub rhs: Term,
}

/// The names a constraint may use: indicators, numeric case keys, pull-in.
fn constraint_names() -> Vec<&'static str> {
    let mut names: Vec<&str> = INDICATORS.iter().map(|(n, _, _)| *n).collect();
    names.extend(
        crate::run::case::keys::KEYS
            .iter()
            .filter(|k| k.kind.is_numeric())
            .map(|k| k.name),
    );
    names.push(PULL_IN_VOLTAGE);
    names
}

fn parse_name(name: &str, text: &str) -> std::result::Result<String, String> {
    let names = constraint_names();
    let canonical = canonical_key(name);
    if names.contains(&name) {
        return Ok(name.to_string());
    }
    if names.contains(&canonical.as_str()) {
        return Ok(canonical);
    }
    if TEXT_COLUMNS.contains(&name) || CASE_KEYS.contains(&canonical.as_str()) {
        return Err(format!(
            "constraint '{text}': '{name}' is not a number; a constraint compares numbers: result columns, numeric case keys or {PULL_IN_VOLTAGE}"
        ));
    }
    let hint = suggest(name, &names)
        .map(|s| format!(" (did you mean '{s}'?)"))
        .unwrap_or_default();
    Err(format!(
        "constraint '{text}': unknown name '{name}'{hint}; use a numeric column of cases.csv, a numeric case key (SI) or {PULL_IN_VOLTAGE}"
    ))
}

fn parse_term(side: &str, text: &str) -> std::result::Result<Term, String> {
    let side = side.trim();
    let number = |s: &str| s.trim().parse::<f64>().ok().filter(|x| x.is_finite());
    if side.is_empty() {
        return Err(format!(
            "constraint '{text}': a side is empty; write LHS op RHS, e.g. \"lambda_min >= 0.25\""
        ));
    }
    if let Some(x) = number(side) {
        return Ok(Term::Number(x));
    }
    if let Some((a, b)) = side.split_once('*') {
        let (factor, name) = match (number(a), number(b)) {
            (Some(f), None) => (f, b.trim()),
            (None, Some(f)) => (f, a.trim()),
            _ => {
                return Err(format!(
                    "constraint '{text}': '{side}' should be NUMBER * NAME (e.g. 0.8 * pull_in_voltage)"
                ))
            }
        };
        return Ok(Term::Name {
            factor,
            name: parse_name(name, text)?,
        });
    }
    if side.contains(char::is_whitespace) || side.starts_with(|c: char| c.is_ascii_digit()) {
        return Err(format!(
            "constraint '{text}': cannot read '{side}': each side is a number (SI, no units), a name or NUMBER * NAME"
        ));
    }
    Ok(Term::Name {
        factor: 1.0,
        name: parse_name(side, text)?,
    })
}

impl Constraint {
    /// Parses `LHS op RHS` (see the module documentation).
    pub fn parse(text: &str) -> std::result::Result<Constraint, String> {
        let t = text.trim();
        let found = ["<=", ">=", "<", ">"]
            .iter()
            .filter_map(|op| t.find(op).map(|at| (at, *op)))
            .min_by_key(|(at, op)| (*at, std::cmp::Reverse(op.len())));
        let Some((at, op)) = found else {
            return Err(format!(
                "constraint '{t}': no comparison; write LHS op RHS with op one of <=, >=, <, > (e.g. \"lambda_min >= 0.25\")"
            ));
        };
        let (lhs, rhs) = (&t[..at], &t[at + op.len()..]);
        if rhs.contains(['<', '>', '=']) {
            return Err(format!(
                "constraint '{t}': one comparison per constraint (op one of <=, >=, <, >); write a chain as two constraints"
            ));
        }
        let op = match op {
            "<=" => Op::Le,
            ">=" => Op::Ge,
            "<" => Op::Lt,
            _ => Op::Gt,
        };
        let (lhs, rhs) = (parse_term(lhs, t)?, parse_term(rhs, t)?);
        if matches!((&lhs, &rhs), (Term::Number(_), Term::Number(_))) {
            return Err(format!(
                "constraint '{t}' compares two numbers; name a result column, a case key or {PULL_IN_VOLTAGE}"
            ));
        }
        Ok(Constraint {
            text: t.to_string(),
            lhs,
            op,
            rhs,
        })
    }

    /// The names it uses.
    pub fn names(&self) -> Vec<&str> {
        [&self.lhs, &self.rhs]
            .into_iter()
            .filter_map(|t| match t {
                Term::Name { name, .. } => Some(name.as_str()),
                Term::Number(_) => None,
            })
            .collect()
    }

    /// gᵢ, ≤ 0 when satisfied (see the module documentation); NaN when a value is
    /// missing.
    pub fn value(&self, value: &dyn Fn(&str) -> Option<f64>) -> f64 {
        let (Some(l), Some(r)) = (self.lhs.value(value), self.rhs.value(value)) else {
            return f64::NAN;
        };
        let le = matches!(self.op, Op::Le | Op::Lt);
        let g = if r.is_infinite() && l.is_finite() {
            // The limit of (l − r)/|r| (or (r − l)/|r|) as |r| → ∞.
            if (r > 0.0) == le {
                -1.0
            } else {
                1.0
            }
        } else {
            let d = if le { l - r } else { r - l };
            if r != 0.0 {
                d / r.abs()
            } else {
                d
            }
        };
        if g == 0.0 && matches!(self.op, Op::Lt | Op::Gt) {
            f64::MIN_POSITIVE
        } else {
            g
        }
    }
}

/// A design evaluated: the indicators in their natural sign, the constraint values
/// and the optimiser's [`Evaluation`].
#[derive(Debug, Clone, PartialEq)]
pub struct Scored {
    /// yᵢ of each objective, natural sign (NaN: missing).
    pub objectives: Vec<f64>,
    /// gᵢ of each constraint (NaN: missing).
    pub constraints: Vec<f64>,
    /// What the optimiser is told.
    pub evaluation: Evaluation,
}

/// Largest accepted `population` of an optimisation.
pub const MAX_POPULATION: usize = 10_000;
/// Largest accepted `generations` of an optimisation.
pub const MAX_GENERATIONS: usize = 100_000;

/// A design problem (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// The baseline every design starts from (a study of no variation; its name is
    /// the file's `name` or stem).
    pub study: Study,
    /// The varied keys: ranges and lists.
    pub factors: Vec<Factor>,
    /// The objectives (at least one).
    pub objectives: Vec<Objective>,
    /// The constraints (maybe none).
    pub constraints: Vec<Constraint>,
    /// Designs per generation N (even, ≥ 4).
    pub population: usize,
    /// Generations G (≥ 1, generation 0 included): G·N evaluations.
    pub generations: usize,
    /// The seed of the optimiser's random streams.
    pub seed: u64,
}

impl Problem {
    /// The number of evaluations, population × generations, refused when it is more
    /// than `max_cases` (checked before any allocation; `--max-cases` raises it).
    pub fn check_size(&self, max_cases: usize) -> Result<usize> {
        let n = self.population.checked_mul(self.generations);
        match n {
            Some(n) if n <= max_cases => Ok(n),
            _ => Err(Error::invalid(
                "[optimize] population × generations",
                &format!("{} × {}", self.population, self.generations),
                &format!(
                    "an optimisation runs at most {max_cases} evaluations (--max-cases raises the limit): lower population or generations"
                ),
            )),
        }
    }

    /// Parses an optimisation file (see the module documentation). Every value is
    /// checked before anything runs: names, syntax, the settings, each range end and
    /// list value on the baseline.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Problem> {
        let err = |message: String| Error::File {
            path: path.to_path_buf(),
            message,
        };
        let at = |key: &str| crate::base::input::locate(text, key);
        let table: toml::Table = crate::base::input::parse_toml(text).map_err(err)?;
        for key in table.keys() {
            if !TOP.contains(&key.as_str()) {
                let hint = suggest(key, &TOP)
                    .map(|s| format!(" (did you mean '{s}'?)"))
                    .unwrap_or_default();
                return Err(err(format!(
                    "{}unknown top-level key '{key}'{hint}; accepted: {}",
                    at(key),
                    TOP.join(", ")
                )));
            }
        }
        let raw = |key: &str, v: &toml::Value| -> Result<RawValue> {
            crate::design::study::file_value(text, key, v).map_err(err)
        };
        let check_key = |key: &str| -> Result<String> {
            crate::design::study::file_key(text, key).map_err(err)
        };
        let sub = |key: &str| -> Result<Option<&toml::Table>> {
            match table.get(key) {
                None => Ok(None),
                Some(toml::Value::Table(t)) => Ok(Some(t)),
                Some(_) => Err(err(format!("'{key}' must be a table ([{key}])"))),
            }
        };
        let name = crate::design::study::file_name(&table, path, "optimize").map_err(err)?;
        let mut study = Study::new(&name, SpaceKind::List);
        study.base_dir = path.parent().map(Path::to_path_buf);
        if let Some(b) = sub("baseline")? {
            for (k, v) in b {
                study.baseline.push((check_key(k)?, raw(k, v)?));
            }
        }
        study.baseline_case()?;

        let Some(opt) = sub("optimize")? else {
            return Err(err(
                "an optimisation file needs an [optimize] table with objectives = [\"max NAME\", \"min NAME\"]".into(),
            ));
        };
        for key in opt.keys() {
            if !SETTINGS.contains(&key.as_str()) {
                let hint = suggest(key, &SETTINGS)
                    .map(|s| format!(" (did you mean '{s}'?)"))
                    .unwrap_or_default();
                return Err(err(format!(
                    "{}[optimize] unknown key '{key}'{hint}; accepted: {}",
                    at(key),
                    SETTINGS.join(", ")
                )));
            }
        }
        let strings = |key: &str| -> Result<Vec<String>> {
            match opt.get(key) {
                None => Ok(Vec::new()),
                Some(toml::Value::Array(a)) => a
                    .iter()
                    .map(|v| {
                        v.as_str().map(str::to_string).ok_or_else(|| {
                            err(format!(
                                "{}[optimize] {key}: expected a list of strings, found {v}",
                                at(key)
                            ))
                        })
                    })
                    .collect(),
                Some(other) => Err(err(format!(
                    "{}[optimize] {key}: expected a list of strings, found {}",
                    at(key),
                    other.type_str()
                ))),
            }
        };
        let objectives = strings("objectives")?
            .iter()
            .map(|o| Objective::parse(o).map_err(|e| err(format!("{}{e}", at("objectives")))))
            .collect::<Result<Vec<_>>>()?;
        if objectives.is_empty() {
            return Err(err(
                "[optimize] objectives: give at least one, e.g. objectives = [\"max steady_amplitude\", \"min overshoot_percent\"]".into(),
            ));
        }
        for (i, o) in objectives.iter().enumerate() {
            if objectives[..i].iter().any(|p| p.name == o.name) {
                return Err(err(format!(
                    "[optimize] objectives: '{}' is given twice",
                    o.name
                )));
            }
        }
        let constraints = strings("constraints")?
            .iter()
            .map(|c| Constraint::parse(c).map_err(|e| err(format!("{}{e}", at("constraints")))))
            .collect::<Result<Vec<_>>>()?;
        let count = |key: &str, default: u64| -> Result<u64> {
            match opt.get(key) {
                None => Ok(default),
                Some(toml::Value::Integer(i)) if *i >= 0 => Ok(*i as u64),
                Some(other) => Err(err(format!(
                    "{}[optimize] {key} = {}",
                    at(key),
                    crate::base::input::not_a_count(other)
                ))),
            }
        };
        let size = |n: u64| usize::try_from(n).unwrap_or(usize::MAX);
        let population = size(count("population", 100)?);
        let generations = size(count("generations", 50)?);
        let seed = count("seed", crate::design::study::DEFAULT_SEED)?;
        if population < 4 || population % 2 == 1 {
            return Err(err(format!(
                "{}[optimize] population = {population}: must be even and at least 4 (NSGA-II pairs its parents)",
                at("population")
            )));
        }
        if generations == 0 {
            return Err(err(format!(
                "{}[optimize] generations = 0: must be at least 1 (generation 0 is the initial sample)",
                at("generations")
            )));
        }
        // Checked here, before anything is allocated for the run: a population of 10⁹
        // would ask for a terabyte.
        if population > MAX_POPULATION {
            return Err(err(format!(
                "{}[optimize] population = {population}: at most {MAX_POPULATION} (each generation of NSGA-II sorts its population; give more generations instead)",
                at("population")
            )));
        }
        if generations > MAX_GENERATIONS {
            return Err(err(format!(
                "{}[optimize] generations = {generations}: at most {MAX_GENERATIONS}",
                at("generations")
            )));
        }

        let Some(vary) = sub("vary")? else {
            return Err(err(
                "an optimisation file needs a [vary] table of ranges and lists, e.g. length = { min = \"5mm\", max = \"40mm\" }".into(),
            ));
        };
        let mut factors = Vec::new();
        for (k, value) in vary {
            if k == "mode"
                || ["samples", "second_order", "seed", "trajectories", "levels"]
                    .contains(&k.as_str())
            {
                return Err(err(format!(
                    "{}[vary] {k}: the [vary] of an optimisation takes only ranges and lists (its settings are in [optimize])",
                    at(k)
                )));
            }
            let key = check_key(k)?;
            factors.push(crate::design::study::factor(text, k, key, value, &raw).map_err(err)?);
        }
        if factors.is_empty() {
            return Err(err("[vary] lists no key to vary".into()));
        }
        // Each range end and list value, alone on the baseline.
        for f in &factors {
            let values: Vec<RawValue> = match f {
                Factor::Range { min, max, .. } => {
                    vec![RawValue::Number(*min), RawValue::Number(*max)]
                }
                Factor::Levels { values, .. } => values.clone(),
            };
            for v in values {
                study
                    .case_with(&[(f.key().to_string(), v)])
                    .map_err(|e| err(format!("{}[vary] {}: {e}", at(f.key()), f.key())))?;
            }
        }
        let problem = Problem {
            study,
            factors,
            objectives,
            constraints,
            population,
            generations,
            seed,
        };
        crate::design::pareto::Nsga2::new(problem.settings()).map_err(|e| err(e.to_string()))?;
        Ok(problem)
    }

    /// Reads an optimisation file.
    pub fn from_toml_file(path: &Path) -> Result<Problem> {
        let text = crate::base::input::read_text(path, crate::base::input::MAX_INPUT_BYTES)?;
        Problem::from_toml_str(&text, path)
    }

    /// The optimiser's settings: one variable per factor, the defaults of
    /// [`Settings::new`] but for N, G and the seed.
    pub fn settings(&self) -> Settings {
        let variables = self
            .factors
            .iter()
            .map(|f| match f {
                Factor::Range {
                    key,
                    min,
                    max,
                    scale: Scale::Linear,
                } => Variable::linear(key, *min, *max),
                Factor::Range { key, min, max, .. } => Variable::log(key, *min, *max),
                Factor::Levels { key, values } => Variable::levels(key, values.len()),
            })
            .collect();
        let mut s = Settings::new(variables, self.objectives.len());
        s.population = self.population;
        s.generations = self.generations;
        s.seed = self.seed;
        s
    }

    /// The case overrides of design `x` (the optimiser's coordinates: SI values, or
    /// level indices).
    pub fn overrides(&self, x: &[f64]) -> Vec<(String, RawValue)> {
        self.factors
            .iter()
            .zip(x)
            .map(|(f, &v)| {
                let value = match f {
                    Factor::Range { .. } => RawValue::Number(v),
                    Factor::Levels { values, .. } => {
                        values[(v.max(0.0) as usize).min(values.len() - 1)].clone()
                    }
                };
                (f.key().to_string(), value)
            })
            .collect()
    }

    /// The planned case of design `index` of generation `generation`: id
    /// `generation · N + index`, group `optimize`, label `generation G`.
    pub fn planned(&self, generation: usize, index: usize, x: &[f64]) -> PlannedCase {
        let overrides = self.overrides(x);
        PlannedCase {
            id: generation * self.population + index,
            group: "optimize".into(),
            parameter: None,
            label: format!("generation {generation}"),
            modulator: None,
            case: self.study.case_with(&overrides).map_err(|e| e.to_string()),
            overrides,
        }
    }

    /// Scores a design from its run: `ok` (the run's status is `ok` and it is not
    /// chaotic), its resolved case (for case keys and the pull-in voltage) and the
    /// value of each result column (`None`: missing).
    pub fn score(
        &self,
        ok: bool,
        case: Option<&Case>,
        result: &dyn Fn(&str) -> Option<f64>,
    ) -> Scored {
        let pull_in = case
            .and_then(|c| c.model().ok())
            .map(|m| m.critical_voltage().unwrap_or(f64::INFINITY));
        let value = |name: &str| -> Option<f64> {
            if name == PULL_IN_VOLTAGE {
                return pull_in;
            }
            if indicator(name).is_some() {
                return result(name).filter(|v| v.is_finite());
            }
            match case?.value(name)? {
                KeyValue::Number(x) => Some(x),
                KeyValue::Count(n) => Some(n as f64),
                _ => None,
            }
        };
        let objectives: Vec<f64> = self
            .objectives
            .iter()
            .map(|o| value(&o.name).unwrap_or(f64::NAN))
            .collect();
        let constraints: Vec<f64> = self.constraints.iter().map(|c| c.value(&value)).collect();
        let evaluation = if ok && objectives.iter().all(|y| y.is_finite()) {
            Evaluation::from_constraints(
                self.objectives
                    .iter()
                    .zip(&objectives)
                    .map(|(o, &y)| o.minimised(y))
                    .collect(),
                &constraints,
            )
        } else {
            Evaluation::failed(self.objectives.len())
        };
        Scored {
            objectives,
            constraints,
            evaluation,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = r#"
[baseline]
duration = "0.05s"
[optimize]
objectives = ["max steady_amplitude", "min overshoot_percent"]
constraints = ["lambda_min >= 0.25", "voltage <= 0.8 * pull_in_voltage"]
population = 8
generations = 3
[vary]
length = { min = "5mm", max = "40mm" }
material = ["VHB4910", "PDMS-SC1"]
"#;

    fn parse(text: &str) -> std::result::Result<Problem, String> {
        Problem::from_toml_str(text, Path::new("t.toml")).map_err(|e| e.to_string())
    }

    #[test]
    fn a_problem_parses_into_variables_and_cases() {
        let p = parse(FILE).unwrap();
        assert_eq!(p.objectives[0].sense, Sense::Max);
        assert_eq!(p.constraints.len(), 2);
        let s = p.settings();
        assert_eq!(s.variables.len(), 2);
        assert_eq!(s.population, 8);
        let planned = p.planned(2, 3, &[0.01, 1.0]);
        assert_eq!(planned.id, 19);
        let case = planned.case.unwrap();
        assert_eq!(case.geometry.half_length(), 0.01);
        assert_eq!(case.material.name(), "PDMS-SC1");
    }

    #[test]
    fn constraints_normalise_by_the_right_side() {
        let c = Constraint::parse("lambda_min >= 0.25").unwrap();
        let v = |x: f64| move |n: &str| (n == "lambda_min").then_some(x);
        assert!((c.value(&v(0.2)) - 0.2).abs() < 1e-12); // (0.25 − 0.2)/0.25
        assert!((c.value(&v(0.5)) + 1.0).abs() < 1e-12);
        let c = Constraint::parse("voltage <= 0.8 * pull_in_voltage").unwrap();
        let at = |v: f64, vc: f64| {
            move |n: &str| match n {
                "voltage" => Some(v),
                _ => Some(vc),
            }
        };
        assert!((c.value(&at(10e3, 10e3)) - 0.25).abs() < 1e-12);
        assert_eq!(c.value(&at(10e3, f64::INFINITY)), -1.0);
        let c = Constraint::parse("settling_time < 0").unwrap();
        assert!(c.value(&|_| Some(0.0)) > 0.0);
        assert!(c.value(&|_| None).is_nan());
        let c = Constraint::parse("2*length<0.05").unwrap();
        assert_eq!(c.names(), ["length"]);
    }

    #[test]
    fn bad_input_is_refused_clearly() {
        let with = |from: &str, to: &str| parse(&FILE.replace(from, to)).unwrap_err();
        let e = with("max steady_amplitude", "max steady_amplitud");
        assert!(e.contains("did you mean 'steady_amplitude'"), "{e}");
        let e = with("max steady_amplitude", "max status");
        assert!(e.contains("is text"), "{e}");
        let e = with("max steady_amplitude", "maximise steady_amplitude");
        assert!(e.contains("\"max NAME\""), "{e}");
        let e = with("lambda_min >= 0.25", "lambda_min = 0.25");
        assert!(e.contains("no comparison"), "{e}");
        let e = with("lambda_min >= 0.25", "0.1 < lambda_min < 0.25");
        assert!(e.contains("one comparison"), "{e}");
        let e = with("lambda_min >= 0.25", "lambda_mim >= 0.25");
        assert!(e.contains("did you mean 'lambda_min'"), "{e}");
        let e = with("lambda_min >= 0.25", "waveform >= 0.25");
        assert!(e.contains("not a number"), "{e}");
        let e = with("population = 8", "population = 7");
        assert!(e.contains("even and at least 4"), "{e}");
        let e = with("population = 8", "population = 2");
        assert!(e.contains("even and at least 4"), "{e}");
        let e = with(
            "material = [\"VHB4910\", \"PDMS-SC1\"]",
            "waveform = { min = 1, max = 2 }",
        );
        assert!(e.contains("a range needs a numeric key"), "{e}");
        let e = with("[optimize]", "[optimise]");
        assert!(e.contains("did you mean 'optimize'"), "{e}");
        let e = with("length = { min = \"5mm\"", "length = { min = \"-5mm\"");
        assert!(e.contains("[vary] length"), "{e}");
    }
}
