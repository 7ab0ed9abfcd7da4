//! Parameter studies: a baseline case plus a parameter space, run in parallel.
//!
//! A [`Study`] is a baseline (key/value settings in the vocabulary of [`crate::run::case`])
//! and a space:
//!
//! - [`SpaceKind::Oat`] — one at a time (the paper's controlled-variable method): each
//!   listed parameter takes each of its values with every other parameter at the
//!   baseline; one group of cases per parameter;
//! - [`SpaceKind::Factorial`] — the Cartesian product of all listed values;
//! - [`SpaceKind::List`] — an explicit list of cases, each a set of overrides;
//! - [`SpaceKind::Sobol`] and [`SpaceKind::Morris`] — the runs of a global
//!   sensitivity design over ranges and lists of values ([`crate::design::sensitivity`]):
//!   Saltelli's N (D + 2) (or N (2D + 2)) points of a scrambled Sobol' sequence, or r
//!   Morris trajectories of D + 1 points; one group (`sobol`, `morris`) labelled by
//!   each run's role in the design.
//!
//! A **modulator** list of pre-stretches repeats the OAT space at each λp (the paper's
//! "pre-stretch as a global modulator"), so the sensitivity of every parameter can be
//! compared across pre-stretch values. Extra explicit cases (e.g. the paper's Fig. 2
//! pair λp = 1.0 vs 1.2) can be appended in named groups.
//!
//! [`run`] evaluates the cases on a rayon pool of a given size; results come back in
//! case order and are bit-identical whatever the thread count (each case is an
//! independent, sequential, deterministic computation). A case whose parameters are
//! invalid, or whose run fails, is recorded with its status and reason; the study goes
//! on.

use crate::base::error::{Error, Result};
use crate::base::input::suggest;
use crate::design::sensitivity::{Factor, Method, Role, Sampling};
use crate::design::space::Scale;
use crate::physics::model::Preload;
use crate::run::case::Case;
use crate::run::case::{canonical_key, CaseBuilder, RawValue, CASE_KEYS};
use crate::run::simulate::{simulate, Simulation};
use std::path::{Path, PathBuf};

/// Default relative tolerance of study cases (a study's `[baseline]` may override it).
///
/// Over the whole paper study, in both preload modes, rtol = 1e-10 keeps every
/// indicator within 0.1 % of a run at rtol = 1e-12 (worst, released: As 2.2e-7
/// relative, Mp 3.4e-5 percentage points; dominant frequency and Ts identical) at about
/// 75 % of the cost of the single-run default 1e-11; 1e-9 would save another 1.29× but
/// leaves Mp within 9.3e-4 percentage points of a 1e-3 budget (tested on a subset:
/// `tests/tolerance.rs`).
pub const STUDY_RTOL: f64 = 1e-10;
/// Default absolute tolerance of study cases.
pub const STUDY_ATOL: f64 = 1e-12;

/// Default largest number of cases of a study plan (`deasim study --max-cases`
/// raises it): each planned case holds its resolved parameters and a line of
/// study.json, so a plan is sized before it is built.
pub const DEFAULT_MAX_CASES: usize = 100_000;

/// Default seed of a sensitivity design (`[vary] seed`).
pub const DEFAULT_SEED: u64 = 1;
/// Default number of Morris trajectories (`[vary] trajectories`).
pub const DEFAULT_TRAJECTORIES: u64 = 10;
/// Default number of Morris grid levels (`[vary] levels`).
pub const DEFAULT_LEVELS: u64 = 4;

/// The `[vary]` keys that set a sensitivity design rather than a factor.
const SAMPLING_SETTINGS: [&str; 5] = ["samples", "second_order", "seed", "trajectories", "levels"];

/// A value of a study or optimisation file written under `key` as a case value (a
/// number or a text), or the message, with its place in `text`, of why not.
pub(crate) fn file_value(
    text: &str,
    key: &str,
    v: &toml::Value,
) -> std::result::Result<RawValue, String> {
    match v {
        toml::Value::Integer(i) => Ok(RawValue::Number(*i as f64)),
        toml::Value::Float(x) => Ok(RawValue::Number(*x)),
        toml::Value::String(s) => Ok(RawValue::Text(s.clone())),
        other => Err(format!(
            "{}key '{key}': expected a number or a string, found {}",
            crate::base::input::locate(text, key),
            other.type_str()
        )),
    }
}

/// The `name` of a study or optimisation file: its `name` string, else the file's
/// stem, else `default`; the message of why not when `name` is not a string.
pub(crate) fn file_name(
    table: &toml::Table,
    path: &Path,
    default: &str,
) -> std::result::Result<String, String> {
    match table.get("name") {
        Some(toml::Value::String(s)) => Ok(s.clone()),
        Some(_) => Err("'name' must be a string".into()),
        None => Ok(path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| default.into())),
    }
}

/// The canonical case key of `key` as a study or optimisation file writes it, or the
/// message (its place in `text`, "did you mean", the accepted keys) of why not.
pub(crate) fn file_key(text: &str, key: &str) -> std::result::Result<String, String> {
    let k = canonical_key(key);
    if CASE_KEYS.contains(&k.as_str()) {
        Ok(k)
    } else {
        Err(crate::base::input::locate(text, key)
            + &Error::UnknownKey {
                suggestion: suggest(&k, &CASE_KEYS).map(str::to_string),
                key: k,
                accepted: CASE_KEYS.join(", "),
            }
            .to_string())
    }
}

/// A sensitivity factor from its `[vary]` value: a list of levels, or a range
/// `{ min, max, scale }` of a numeric key (ends with units, converted to SI).
pub(crate) fn factor(
    text: &str,
    written: &str,
    key: String,
    value: &toml::Value,
    raw: &dyn Fn(&str, &toml::Value) -> Result<RawValue>,
) -> std::result::Result<Factor, String> {
    let at = crate::base::input::locate(text, written);
    match value {
        toml::Value::Array(a) if !a.is_empty() => Ok(Factor::Levels {
            key,
            values: a
                .iter()
                .map(|x| raw(written, x))
                .collect::<Result<Vec<_>>>()
                .map_err(|e| e.to_string())?,
        }),
        toml::Value::Table(t) => {
            let dim = match crate::run::case::keys::find(&key).map(|d| d.kind) {
                Some(crate::run::case::keys::Kind::Quantity(d) | crate::run::case::keys::Kind::NonNegative(d)) => d,
                _ => {
                    return Err(format!(
                        "{at}[vary] {key}: a range needs a numeric key; give '{key}' a list of values (e.g. {key} = [\"a\", \"b\"]), drawn uniformly"
                    ))
                }
            };
            for k in t.keys() {
                if !["min", "max", "scale"].contains(&k.as_str()) {
                    let hint = suggest(k, &["min", "max", "scale"])
                        .map(|s| format!(" (did you mean '{s}'?)"))
                        .unwrap_or_default();
                    return Err(format!(
                        "{at}[vary] {key}: unknown range key '{k}'{hint}; a range is {{ min = …, max = …, scale = \"linear\" or \"log\" }}"
                    ));
                }
            }
            let end = |name: &str| -> std::result::Result<f64, String> {
                match t.get(name) {
                    None => Err(format!(
                        "{at}[vary] {key}: a range needs both min and max ({name} is missing)"
                    )),
                    Some(toml::Value::Integer(i)) => Ok(*i as f64),
                    Some(toml::Value::Float(x)) => Ok(*x),
                    Some(toml::Value::String(s)) => crate::base::units::parse_quantity(&key, s, dim)
                        .map_err(|e| format!("{at}[vary] {key}.{name}: {e}")),
                    Some(other) => Err(format!(
                        "{at}[vary] {key}.{name}: expected a number or a string with a unit, found {}",
                        other.type_str()
                    )),
                }
            };
            let scale = match t.get("scale") {
                None => Scale::Linear,
                Some(toml::Value::String(s)) if s == "linear" => Scale::Linear,
                Some(toml::Value::String(s)) if s == "log" => Scale::Log,
                Some(other) => {
                    return Err(format!(
                        "{at}[vary] {key}.scale = {other}: expected \"linear\" or \"log\""
                    ))
                }
            };
            let f = Factor::Range {
                min: end("min")?,
                max: end("max")?,
                key,
                scale,
            };
            f.validate().map_err(|e| format!("{at}{e}"))?;
            Ok(f)
        }
        _ => Err(format!(
            "{at}[vary] {key}: expected a range {{ min = …, max = … }} or a non-empty list of values"
        )),
    }
}

/// The kind of parameter space.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpaceKind {
    /// One parameter at a time around the baseline.
    Oat,
    /// Every combination of the listed values.
    Factorial,
    /// An explicit list of cases.
    List,
    /// A Saltelli design for Sobol' indices ([`Study::sampling`]).
    Sobol,
    /// Morris trajectories for elementary effects ([`Study::sampling`]).
    Morris,
}

impl SpaceKind {
    /// The name used in study files.
    pub fn name(self) -> &'static str {
        match self {
            SpaceKind::Oat => "oat",
            SpaceKind::Factorial => "factorial",
            SpaceKind::List => "list",
            SpaceKind::Sobol => "sobol",
            SpaceKind::Morris => "morris",
        }
    }
}

/// One varied parameter and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Canonical key (`length`, `voltage`, …).
    pub key: String,
    /// The values, as written.
    pub values: Vec<RawValue>,
}

/// A named group of explicit cases appended to a study.
#[derive(Debug, Clone, PartialEq)]
pub struct ExtraGroup {
    /// Group name.
    pub name: String,
    /// Each case's overrides.
    pub cases: Vec<Vec<(String, RawValue)>>,
}

/// A parameter study.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    /// Name.
    pub name: String,
    /// Baseline overrides (on top of the paper's baseline).
    pub baseline: Vec<(String, RawValue)>,
    /// Space kind.
    pub kind: SpaceKind,
    /// Varied parameters (OAT, factorial).
    pub axes: Vec<Axis>,
    /// Explicit cases (list).
    pub cases: Vec<Vec<(String, RawValue)>>,
    /// Pre-stretches at which to repeat the OAT space.
    pub modulator: Vec<f64>,
    /// Extra named groups.
    pub extra: Vec<ExtraGroup>,
    /// Folder against which relative material paths resolve.
    pub base_dir: Option<PathBuf>,
    /// The sensitivity design of a [`SpaceKind::Sobol`] or [`SpaceKind::Morris`]
    /// study (its factors replace [`Study::axes`]).
    pub sampling: Option<Sampling>,
}

/// One case of a study, before it runs.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedCase {
    /// Index in the study, from 0.
    pub id: usize,
    /// Group: the varied parameter (OAT), `factorial`, `list`, or an extra group;
    /// OAT groups of a modulator repeat are suffixed `@prestretch=X`.
    pub group: String,
    /// The varied parameter of an OAT case.
    pub parameter: Option<String>,
    /// The value label of the case within its group.
    pub label: String,
    /// λp of the modulator repeat this case belongs to.
    pub modulator: Option<f64>,
    /// The overrides applied to the baseline.
    pub overrides: Vec<(String, RawValue)>,
    /// The resolved case, or why it is invalid.
    pub case: std::result::Result<Case, String>,
}

/// The result of one case.
#[derive(Debug, Clone)]
pub struct CaseOutcome {
    /// The planned case.
    pub planned: PlannedCase,
    /// `ok`, a failure status (`collapsed`, …) or `invalid`.
    pub status: String,
    /// Why the status is not `ok`.
    pub reason: Option<String>,
    /// The simulation, when the case was valid.
    pub simulation: Option<Simulation>,
}

fn describe(v: &RawValue) -> String {
    match v {
        RawValue::Number(x) => format!("{x}"),
        RawValue::Text(s) => s.clone(),
    }
}

impl Study {
    /// A study with no variation of the given kind.
    pub fn new(name: &str, kind: SpaceKind) -> Self {
        Study {
            name: name.to_string(),
            baseline: Vec::new(),
            kind,
            axes: Vec::new(),
            cases: Vec::new(),
            modulator: Vec::new(),
            extra: Vec::new(),
            base_dir: None,
            sampling: None,
        }
    }

    /// The built-in `paper` study (Table A1): OAT around the paper's baseline over
    /// L0, H0, V0, waveform, f, material and λp; the Fig. 2 pair λp = 1.0 vs 1.2; and
    /// the OAT space (without λp) repeated at λp ∈ {1.2, 1.4, 1.6, 1.8, 2.0}.
    pub fn paper(preload: Preload) -> Study {
        let t = |s: &str| RawValue::Text(s.to_string());
        let n = RawValue::Number;
        let mut s = Study::new(&format!("paper ({})", preload.name()), SpaceKind::Oat);
        s.baseline = vec![("preload".into(), t(preload.name()))];
        let oat = |key: &str, values: Vec<RawValue>| Axis {
            key: key.into(),
            values,
        };
        s.axes = vec![
            oat("length", ["5mm", "10mm", "20mm", "40mm"].map(t).to_vec()),
            oat("thickness", ["0.2mm", "0.5mm", "1.0mm"].map(t).to_vec()),
            oat(
                "voltage",
                ["1kV", "3kV", "5kV", "7kV", "10kV"].map(t).to_vec(),
            ),
            oat(
                "waveform",
                ["sine", "square", "triangle", "sawtooth"].map(t).to_vec(),
            ),
            oat(
                "frequency",
                ["0.2Hz", "5Hz", "10Hz", "20Hz", "30Hz"].map(t).to_vec(),
            ),
            oat(
                "material",
                ["VHB4910", "PDMS-SC1", "PDMS-SC2"].map(t).to_vec(),
            ),
            oat("prestretch", [1.2, 1.4, 1.6, 1.8, 2.0].map(n).to_vec()),
        ];
        s.modulator = vec![1.2, 1.4, 1.6, 1.8, 2.0];
        s.extra = vec![ExtraGroup {
            name: "fig2".into(),
            cases: vec![
                vec![("prestretch".into(), n(1.0))],
                vec![("prestretch".into(), n(1.2))],
            ],
        }];
        s
    }

    /// Parses a study TOML file:
    ///
    /// ```toml
    /// name = "voltage and frequency"
    /// [baseline]            # any case key; the paper's baseline otherwise
    /// material = "VHB4910"
    /// [vary]
    /// mode = "oat"          # or "factorial", or "list" with [[cases]]
    /// voltage = ["1kV", "3kV", "5kV"]
    /// frequency = [5, 10, 20]
    /// [modulate]            # optional: repeat the OAT space at each pre-stretch
    /// prestretch = [1.2, 1.6, 2.0]
    /// ```
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Study> {
        let err = |message: String| Error::File {
            path: path.to_path_buf(),
            message,
        };
        let table: toml::Table = crate::base::input::parse_toml(text).map_err(err)?;
        let raw = |key: &str, v: &toml::Value| -> Result<RawValue> {
            file_value(text, key, v).map_err(err)
        };
        let check_key = |key: &str| -> Result<String> { file_key(text, key).map_err(err) };
        let flat = |t: &toml::Table| -> Result<Vec<(String, RawValue)>> {
            t.iter()
                .map(|(k, v)| Ok((check_key(k)?, raw(k, v)?)))
                .collect()
        };
        let name = file_name(&table, path, "study").map_err(err)?;
        for key in table.keys() {
            if !["name", "baseline", "vary", "modulate", "cases"].contains(&key.as_str()) {
                let top = ["name", "baseline", "vary", "modulate", "cases"];
                let hint = suggest(key, &top)
                    .map(|s| format!(" (did you mean '{s}'?)"))
                    .unwrap_or_default();
                return Err(err(format!(
                    "unknown top-level key '{key}'{hint}; accepted: {}",
                    top.join(", ")
                )));
            }
        }
        let sub = |key: &str| -> Result<Option<&toml::Table>> {
            match table.get(key) {
                None => Ok(None),
                Some(toml::Value::Table(t)) => Ok(Some(t)),
                Some(_) => Err(err(format!("'{key}' must be a table ([{key}])"))),
            }
        };
        let mut study = Study::new(&name, SpaceKind::Oat);
        study.base_dir = path.parent().map(Path::to_path_buf);
        if let Some(b) = sub("baseline")? {
            study.baseline = flat(b)?;
        }
        if let Some(v) = sub("vary")? {
            if let Some(value) = v.get("mode") {
                study.kind = match value.as_str() {
                    Some("oat") => SpaceKind::Oat,
                    Some("factorial") => SpaceKind::Factorial,
                    Some("list") => SpaceKind::List,
                    Some("sobol") => SpaceKind::Sobol,
                    Some("morris") => SpaceKind::Morris,
                    _ => {
                        return Err(err(format!(
                            "{}[vary] mode = {value}: expected \"oat\", \"factorial\", \"list\", \"sobol\" or \"morris\"",
                            crate::base::input::locate(text, "mode")
                        )))
                    }
                };
            }
            let sampled = matches!(study.kind, SpaceKind::Sobol | SpaceKind::Morris);
            let settings: &[&str] = match study.kind {
                SpaceKind::Sobol => &["samples", "second_order", "seed"],
                SpaceKind::Morris => &["trajectories", "levels", "seed"],
                _ => &[],
            };
            let mut factors = Vec::new();
            for (k, value) in v {
                if k == "mode" || settings.contains(&k.as_str()) {
                    continue;
                }
                if SAMPLING_SETTINGS.contains(&k.as_str()) {
                    return Err(err(format!(
                        "{}[vary] {k} is a setting of mode = \"{}\", not of mode = \"{}\"",
                        crate::base::input::locate(text, k),
                        if k == "samples" || k == "second_order" {
                            "sobol"
                        } else {
                            "morris"
                        },
                        study.kind.name()
                    )));
                }
                let key = check_key(k)?;
                if sampled {
                    factors.push(factor(text, k, key, value, &raw).map_err(err)?);
                    continue;
                }
                let values = match value {
                    toml::Value::Array(a) if !a.is_empty() => {
                        a.iter().map(|x| raw(k, x)).collect::<Result<Vec<_>>>()?
                    }
                    toml::Value::Table(_) => {
                        return Err(err(format!(
                            "{}[vary] {k}: a range {{ min, max }} needs mode = \"sobol\" or \"morris\"; mode = \"{}\" takes a non-empty list of values",
                            crate::base::input::locate(text, k),
                            study.kind.name()
                        )))
                    }
                    _ => {
                        return Err(err(format!(
                            "[vary] {k}: expected a non-empty list of values"
                        )))
                    }
                };
                study.axes.push(Axis { key, values });
            }
            if sampled {
                let count = |name: &str, default: Option<u64>| -> Result<u64> {
                    match v.get(name) {
                        None => default.ok_or_else(|| {
                            err(format!(
                                "[vary] mode = \"{}\" needs {name} = N (a power of two: N (D + 2) runs for D factors, e.g. 256)",
                                study.kind.name()
                            ))
                        }),
                        Some(toml::Value::Integer(i)) if *i >= 0 => Ok(*i as u64),
                        Some(other) => Err(err(format!(
                            "{}[vary] {name} = {}",
                            crate::base::input::locate(text, name),
                            crate::base::input::not_a_count(other)
                        ))),
                    }
                };
                let size = |n: u64| usize::try_from(n).unwrap_or(usize::MAX);
                let method = match study.kind {
                    SpaceKind::Sobol => Method::Sobol {
                        samples: size(count("samples", None)?),
                        second_order: match v.get("second_order") {
                            None => false,
                            Some(toml::Value::Boolean(b)) => *b,
                            Some(other) => {
                                return Err(err(format!(
                                    "{}[vary] second_order = {other}: expected true or false",
                                    crate::base::input::locate(text, "second_order")
                                )))
                            }
                        },
                    },
                    _ => Method::Morris {
                        trajectories: size(count("trajectories", Some(DEFAULT_TRAJECTORIES))?),
                        levels: size(count("levels", Some(DEFAULT_LEVELS))?),
                    },
                };
                let sampling = Sampling {
                    method,
                    seed: count("seed", Some(DEFAULT_SEED))?,
                    factors,
                };
                sampling.validate().map_err(|e| {
                    // The place of the setting it names (samples, levels, …), if written.
                    let at = match &e {
                        Error::InvalidValue { name, .. } if v.contains_key(name.as_str()) => {
                            crate::base::input::locate(text, name)
                        }
                        _ => String::new(),
                    };
                    err(format!("{at}{e}"))
                })?;
                study.sampling = Some(sampling);
            }
        }
        if let Some(m) = sub("modulate")? {
            for (k, value) in m {
                if canonical_key(k) != "prestretch" {
                    return Err(err(format!(
                        "[modulate] only takes 'prestretch', not '{k}'"
                    )));
                }
                let list = value.as_array().ok_or_else(|| {
                    err("[modulate] prestretch: expected a list of numbers".into())
                })?;
                for x in list {
                    let v = x
                        .as_float()
                        .or_else(|| x.as_integer().map(|i| i as f64))
                        .ok_or_else(|| err("[modulate] prestretch: expected numbers".into()))?;
                    study.modulator.push(v);
                }
            }
        }
        if let Some(cases) = table.get("cases") {
            let list = cases
                .as_array()
                .ok_or_else(|| err("'cases' must be an array of tables ([[cases]])".into()))?;
            for c in list {
                let t = c
                    .as_table()
                    .ok_or_else(|| err("each [[cases]] entry must be a table".into()))?;
                study.cases.push(flat(t)?);
            }
            if study.kind != SpaceKind::List {
                return Err(err("[[cases]] needs [vary] mode = \"list\"".into()));
            }
        }
        match study.kind {
            SpaceKind::List if study.cases.is_empty() => {
                return Err(err(
                    "mode = \"list\" needs at least one [[cases]] table".into()
                ))
            }
            SpaceKind::Oat | SpaceKind::Factorial if study.axes.is_empty() => {
                return Err(err("[vary] lists no parameter to vary".into()))
            }
            SpaceKind::Sobol | SpaceKind::Morris if study.sampling.is_none() => {
                return Err(err(format!(
                    "mode = \"{}\" needs a [vary] table of ranges and lists",
                    study.kind.name()
                )))
            }
            _ => {}
        }
        if !study.modulator.is_empty() && study.kind != SpaceKind::Oat {
            return Err(err(
                "[modulate] repeats an OAT space: use [vary] mode = \"oat\"".into(),
            ));
        }
        // Every value is checked on its own before anything runs, with its place in
        // the file; a bad baseline is refused now. The plan is not built here (its
        // size is checked against a limit first, by the caller).
        if let Err(e) = study.builder(&[]) {
            // Placed at the first baseline key that cannot be set on its own (a
            // material file that is not there), else at the table.
            let key = study.baseline.iter().find_map(|(k, v)| {
                CaseBuilder::new()
                    .set(k, v, study.base_dir.as_deref())
                    .is_err()
                    .then_some(k.as_str())
            });
            let at = match key {
                Some(k) => {
                    crate::base::input::locate_value(text, &[("baseline", None)], k, &|_| false)
                }
                None => crate::base::input::locate(text, "baseline"),
            };
            return Err(err(format!("{at}[baseline]: {e}")));
        }
        study.check_values(text, path)?;
        Ok(study)
    }

    /// Checks each value of `[vary]`, `[[cases]]` and `[modulate]` on its own (units,
    /// names, material files): a malformed value is an error naming the file, the
    /// line and column, the key and the value, before any case runs.
    fn check_values(&self, text: &str, path: &Path) -> Result<()> {
        let place = |table: &[(&str, Option<usize>)], key: &str, v: &RawValue| {
            crate::base::input::locate_value(text, table, key, &|d| written_as(d, v))
        };
        let check = |table: &[(&str, Option<usize>)], key: &str, v: &RawValue| -> Result<()> {
            CaseBuilder::new()
                .set(key, v, self.base_dir.as_deref())
                .map_err(|e| Error::File {
                    path: path.to_path_buf(),
                    message: format!("{}{e}", place(table, key, v)),
                })
        };
        // Each value also on the baseline: a value the model refuses (a thickness of
        // 0, λp < 1, a duration of 1e308 s) is refused now, at its place, rather than
        // run as a group of invalid cases.
        let refuse =
            |table: &[(&str, Option<usize>)], key: &str, v: &RawValue, e: String| Error::File {
                path: path.to_path_buf(),
                message: format!(
                    "{}[vary] {key} = {}: refused on the baseline: {e}",
                    place(table, key, v),
                    match v {
                        RawValue::Number(x) => crate::base::error::number(*x),
                        RawValue::Text(t) => format!("\"{t}\""),
                    }
                ),
            };
        // A plan past the default size limit is refused by it before it is built
        // (unless --max-cases raises the limit): its values are then parsed here, and
        // checked on the baseline as its cases are planned.
        let within_limit = self.case_count().is_some_and(|n| n <= DEFAULT_MAX_CASES);
        let on_baseline = |table: &[(&str, Option<usize>)], key: &str, v: &RawValue| {
            check(table, key, v)?;
            if !within_limit {
                return Ok(None);
            }
            self.builder(&[(key.to_string(), v.clone())])
                .map(Some)
                .map_err(|e| refuse(table, key, v, e))
        };
        // The work of a run that would exhaust its step budget (1 GV, a film of 1 nm)
        // is refused too. Its check scans the film's excursion (about a millisecond),
        // so it is made at the ends of a numeric list, where the work is largest, and
        // at every value of a list of names.
        let work = |table: &[(&str, Option<usize>)], key: &str, v: &RawValue, c: &Case| {
            crate::run::simulate::check_work(c).map_err(|e| refuse(table, key, v, e.to_string()))
        };
        let vary = [("vary", None)];
        for axis in &self.axes {
            let mut seen: std::collections::HashMap<String, &RawValue> =
                std::collections::HashMap::new();
            let mut cases = Vec::with_capacity(axis.values.len());
            for v in &axis.values {
                let Some(c) = on_baseline(&vary, &axis.key, v)? else {
                    continue;
                };
                // One value twice ("1kV" and "1000V") would make the same cases twice:
                // the same resolved case (all its parameters; two material files of
                // one name are two values).
                if let Some(first) = seen.insert(format!("{c:?}"), v) {
                    return Err(Error::File {
                        path: path.to_path_buf(),
                        message: format!(
                            "{}[vary] {}: {} is the value {} again; give each value once",
                            place(&vary, &axis.key, v),
                            axis.key,
                            describe(v),
                            describe(first)
                        ),
                    });
                }
                cases.push(c);
            }
            for i in work_checked(&axis.key, &cases) {
                work(&vary, &axis.key, &axis.values[i], &cases[i])?;
            }
        }
        for (i, case) in self.cases.iter().enumerate() {
            let table = [("cases", Some(i))];
            for (k, v) in case {
                check(&table, k, v)?;
            }
            // The whole case on the baseline, as it will run (its work too, for a
            // list of at most a thousand cases; a longer one is checked as it runs).
            if !within_limit {
                continue;
            }
            let built = self.builder(case).and_then(|c| {
                if self.cases.len() <= 1000 {
                    crate::run::simulate::check_work(&c).map_err(|e| e.to_string())?;
                }
                Ok(c)
            });
            if let Err(e) = built {
                let at = case
                    .first()
                    .map(|(k, v)| place(&table, k, v))
                    .unwrap_or_default();
                return Err(Error::File {
                    path: path.to_path_buf(),
                    message: format!("{at}[[cases]] number {}: refused: {e}", i + 1),
                });
            }
        }
        for f in self.sampling.iter().flat_map(|s| &s.factors) {
            match f {
                Factor::Levels { key, values } => {
                    let cases = values
                        .iter()
                        .map(|v| on_baseline(&vary, key, v))
                        .collect::<Result<Option<Vec<_>>>>()?
                        .unwrap_or_default();
                    for i in work_checked(key, &cases) {
                        work(&vary, key, &values[i], &cases[i])?;
                    }
                }
                // Each end on the baseline: a range that runs out of what the model
                // accepts (λp < 1, a negative thickness) is refused now rather than
                // run as a share of invalid cases.
                Factor::Range { key, min, max, .. } => {
                    for end in [*min, *max] {
                        let v = RawValue::Number(end);
                        let checked = self.builder(&[(key.clone(), v)]).and_then(|c| {
                            crate::run::simulate::check_work(&c).map_err(|e| e.to_string())
                        });
                        if let Err(e) = checked {
                            return Err(Error::File {
                                path: path.to_path_buf(),
                                message: format!(
                                    "{}[vary] {key}: the range end {} is refused on the baseline: {e}",
                                    crate::base::input::locate(text, key),
                                    crate::base::error::number(end)
                                ),
                            });
                        }
                    }
                }
            }
        }
        let modulate = [("modulate", None)];
        for &lp in &self.modulator {
            let v = RawValue::Number(lp);
            check(&modulate, "prestretch", &v)?;
            // A modulator pre-stretch is a whole repeat of the space: out of range, it
            // is refused here rather than run as a repeat of invalid cases.
            crate::physics::prestretch::validate_prestretch(lp).map_err(|e| Error::File {
                path: path.to_path_buf(),
                message: format!("{}{e}", place(&modulate, "prestretch", &v)),
            })?;
        }
        Ok(())
    }

    /// The number of cases of the plan, computed (with checked arithmetic) without
    /// building it; `None` when it overflows.
    pub fn case_count(&self) -> Option<usize> {
        let main = match self.kind {
            SpaceKind::Oat => {
                let oat = self
                    .axes
                    .iter()
                    .try_fold(0usize, |n, a| n.checked_add(a.values.len()))?;
                let repeat = self
                    .axes
                    .iter()
                    .filter(|a| a.key != "prestretch")
                    .try_fold(0usize, |n, a| n.checked_add(a.values.len()))?;
                oat.checked_add(repeat.checked_mul(self.modulator.len())?)?
            }
            SpaceKind::Factorial => self
                .axes
                .iter()
                .try_fold(1usize, |n, a| n.checked_mul(a.values.len()))?,
            SpaceKind::List => self.cases.len(),
            SpaceKind::Sobol | SpaceKind::Morris => self.sampling.as_ref()?.run_count()?,
        };
        self.extra
            .iter()
            .try_fold(main, |n, g| n.checked_add(g.cases.len()))
    }

    /// Refuses a plan of more than `max_cases` cases, before it is built.
    pub fn check_size(&self, max_cases: usize) -> Result<usize> {
        let n = self.case_count().ok_or_else(|| {
            Error::invalid(
                "cases",
                &format!("study '{}'", self.name),
                &format!(
                    "its plan has more cases than can be counted (the product of its [vary] lists overflows 2^64); a study runs at most {max_cases} cases (--max-cases raises the limit)"
                ),
            )
        })?;
        if n > max_cases {
            return Err(Error::invalid(
                "cases",
                &n.to_string(),
                &format!(
                    "a study of at most {max_cases} cases (--max-cases raises the limit); study '{}' plans {n}",
                    self.name
                ),
            ));
        }
        Ok(n)
    }

    /// Reads a study TOML file.
    pub fn from_toml_file(path: &Path) -> Result<Study> {
        let text = crate::base::input::read_text(path, crate::base::input::MAX_INPUT_BYTES)?;
        Study::from_toml_str(&text, path)
    }

    fn builder(&self, overrides: &[(String, RawValue)]) -> std::result::Result<Case, String> {
        let mut b = CaseBuilder::new();
        let defaults = [
            ("rtol".to_string(), RawValue::Number(STUDY_RTOL)),
            ("atol".to_string(), RawValue::Number(STUDY_ATOL)),
        ];
        for (k, v) in defaults.iter().chain(&self.baseline).chain(overrides) {
            b.set(k, v, self.base_dir.as_deref())
                .map_err(|e| e.to_string())?;
        }
        b.build().map_err(|e| e.to_string())
    }

    /// The case of the baseline with `overrides` (key, value) applied, as a plan
    /// builds each of its cases (e.g. a combination of best values).
    pub fn case_with(&self, overrides: &[(String, RawValue)]) -> Result<Case> {
        self.builder(overrides)
            .map_err(|e| Error::invalid("case", &self.name, &e))
    }

    /// The resolved baseline case (study defaults, then the study's baseline settings).
    pub fn baseline_case(&self) -> Result<Case> {
        self.builder(&[])
            .map_err(|e| Error::invalid("baseline", &self.name, &e))
    }

    /// Expands the space into cases, refusing a plan of more than
    /// [`DEFAULT_MAX_CASES`]. Fails when the baseline itself is invalid; an invalid
    /// combination becomes a case with an error.
    pub fn plan(&self) -> Result<Vec<PlannedCase>> {
        self.plan_limited(DEFAULT_MAX_CASES)
    }

    /// [`Study::plan`] with a given largest number of cases. An interruption
    /// ([`crate::base::interrupt::request`]) while planning is [`Error::Interrupted`].
    pub fn plan_limited(&self, max_cases: usize) -> Result<Vec<PlannedCase>> {
        let count = self.check_size(max_cases)?;
        self.baseline_case()?;
        let mut out: Vec<PlannedCase> = Vec::with_capacity(count);
        let mut push = |group: String,
                        parameter: Option<String>,
                        label: String,
                        modulator: Option<f64>,
                        overrides: Vec<(String, RawValue)>| {
            if crate::base::interrupt::requested() {
                return;
            }
            let case = self.builder(&overrides);
            out.push(PlannedCase {
                id: out.len(),
                group,
                parameter,
                label,
                modulator,
                overrides,
                case,
            });
        };
        match self.kind {
            SpaceKind::Oat => {
                for axis in &self.axes {
                    for v in &axis.values {
                        push(
                            axis.key.clone(),
                            Some(axis.key.clone()),
                            describe(v),
                            None,
                            vec![(axis.key.clone(), v.clone())],
                        );
                    }
                }
                for &lp in &self.modulator {
                    for axis in self.axes.iter().filter(|a| a.key != "prestretch") {
                        for v in &axis.values {
                            push(
                                format!("{}@prestretch={lp}", axis.key),
                                Some(axis.key.clone()),
                                describe(v),
                                Some(lp),
                                vec![
                                    ("prestretch".into(), RawValue::Number(lp)),
                                    (axis.key.clone(), v.clone()),
                                ],
                            );
                        }
                    }
                }
            }
            SpaceKind::Factorial => {
                let mut index = vec![0usize; self.axes.len()];
                'outer: loop {
                    let overrides: Vec<(String, RawValue)> = self
                        .axes
                        .iter()
                        .zip(&index)
                        .map(|(a, &i)| (a.key.clone(), a.values[i].clone()))
                        .collect();
                    let label = overrides
                        .iter()
                        .map(|(k, v)| format!("{k}={}", describe(v)))
                        .collect::<Vec<_>>()
                        .join(" ");
                    push("factorial".into(), None, label, None, overrides);
                    // Odometer, last axis fastest.
                    for d in (0..index.len()).rev() {
                        index[d] += 1;
                        if index[d] < self.axes[d].values.len() {
                            continue 'outer;
                        }
                        index[d] = 0;
                    }
                    break;
                }
            }
            SpaceKind::Sobol | SpaceKind::Morris => {
                let sampling = self.sampling.as_ref().ok_or_else(|| {
                    Error::invalid(
                        "vary",
                        self.kind.name(),
                        "a sensitivity study needs its sampling (Study::sampling)",
                    )
                })?;
                let design = sampling.design()?;
                for (point, role) in design.points.iter().zip(&design.roles) {
                    let moved = match *role {
                        Role::Morris(t, k) if k > 0 => Some(design.trajectories[t].moves[k - 1].0),
                        _ => None,
                    };
                    let overrides = sampling
                        .factors
                        .iter()
                        .zip(point)
                        .map(|(f, &u)| (f.key().to_string(), f.value(u)))
                        .collect();
                    push(
                        self.kind.name().into(),
                        None,
                        role.label(&sampling.factors, moved),
                        None,
                        overrides,
                    );
                }
            }
            SpaceKind::List => {
                for (i, c) in self.cases.iter().enumerate() {
                    let label = if c.is_empty() {
                        format!("case {i}")
                    } else {
                        c.iter()
                            .map(|(k, v)| format!("{k}={}", describe(v)))
                            .collect::<Vec<_>>()
                            .join(" ")
                    };
                    push("list".into(), None, label, None, c.clone());
                }
            }
        }
        for g in &self.extra {
            for c in &g.cases {
                let label = c
                    .iter()
                    .map(|(_, v)| describe(v))
                    .collect::<Vec<_>>()
                    .join(" ");
                push(
                    g.name.clone(),
                    c.first().map(|(k, _)| k.clone()),
                    label,
                    None,
                    c.clone(),
                );
            }
        }
        // An interruption stops the planning (a big plan builds for seconds).
        if crate::base::interrupt::requested() {
            return Err(Error::Interrupted);
        }
        Ok(out)
    }
}

/// Runs one planned case.
pub fn run_case(planned: &PlannedCase) -> CaseOutcome {
    match &planned.case {
        Err(e) => CaseOutcome {
            planned: planned.clone(),
            status: "invalid".into(),
            reason: Some(e.clone()),
            simulation: None,
        },
        Ok(case) => outcome(planned, simulate(case)),
    }
}

/// A guess of a case's integration cost, to pair cases of similar cost: the number
/// of periods of its ring (linearised natural frequency) or drive over the run.
fn estimated_cost(planned: &PlannedCase) -> f64 {
    let Ok(case) = &planned.case else {
        return 0.0;
    };
    let ring = case
        .model()
        .map(|m| m.natural_frequency_hz())
        .unwrap_or(0.0);
    let drive = case.drive.frequency();
    let c = case.duration * ring.max(drive);
    if c.is_finite() {
        c
    } else {
        0.0
    }
}

/// The outcome of a planned case from its simulation.
fn outcome(planned: &PlannedCase, result: Result<crate::run::simulate::Simulation>) -> CaseOutcome {
    match result {
        Ok(sim) => CaseOutcome {
            planned: planned.clone(),
            status: sim.status.name().to_string(),
            reason: sim.status.describe(),
            simulation: Some(sim),
        },
        Err(e) => CaseOutcome {
            planned: planned.clone(),
            status: "invalid".into(),
            reason: Some(e.to_string()),
            simulation: None,
        },
    }
}

/// Runs `cases` on `threads` worker threads (0: all cores), calling `on_done` with
/// each outcome as soon as it is known (from the worker thread, in completion
/// order). Trajectories and spectra are kept only for the cases where
/// `keep_trajectories` says so, and dropped as soon as the indicators are known
/// otherwise, to bound memory.
pub fn run(
    cases: &[PlannedCase],
    threads: usize,
    keep_trajectories: &(dyn Fn(&PlannedCase) -> bool + Sync),
    on_done: &(dyn Fn(&CaseOutcome) + Sync),
) -> Result<Vec<CaseOutcome>> {
    let never = std::sync::atomic::AtomicBool::new(false);
    run_until(cases, threads, keep_trajectories, on_done, &never)
}

/// [`run`] that starts no new case once `stop` is set (the cases already running —
/// up to four per thread, see [`crate::run::simulate::simulate_each`] — finish and are
/// reported): the outcomes returned are those of the cases that ran, in case order.
pub fn run_until(
    cases: &[PlannedCase],
    threads: usize,
    keep_trajectories: &(dyn Fn(&PlannedCase) -> bool + Sync),
    on_done: &(dyn Fn(&CaseOutcome) + Sync),
    stop: &std::sync::atomic::AtomicBool,
) -> Result<Vec<CaseOutcome>> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Error::invalid("threads", &threads.to_string(), &e.to_string()))?;
    // Each worker runs the cases four at a time, in lockstep (simulate_each), the
    // costliest first so that the last ones to finish are short. Each case's bits are
    // its own: the order changes only when results arrive.
    let results: std::sync::Mutex<Vec<Option<CaseOutcome>>> =
        std::sync::Mutex::new(vec![None; cases.len()]);
    let finish = |i: usize, mut out: CaseOutcome| {
        if !keep_trajectories(&cases[i]) {
            if let Some(sim) = out.simulation.as_mut() {
                sim.trajectory = Default::default();
                sim.spectrum = None;
            }
        }
        on_done(&out);
        results.lock().expect("no worker panicked")[i] = Some(out);
    };
    let valid: Vec<usize> = (0..cases.len())
        .filter(|&i| cases[i].case.is_ok())
        .collect();
    for i in (0..cases.len()).filter(|&i| cases[i].case.is_err()) {
        if !stop.load(std::sync::atomic::Ordering::SeqCst) && !crate::base::interrupt::requested() {
            finish(i, run_case(&cases[i]));
        }
    }
    // Identical cases run once (results are deterministic): the paper's plan repeats
    // its baseline in every group and its whole modulator pass at λp = 1.6, 30 % of
    // its work. A case is identified by its full resolved parameters.
    let mut first: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
    let mut unique: Vec<usize> = Vec::new();
    let mut twins: Vec<Vec<usize>> = Vec::new();
    for &i in &valid {
        let key = format!("{:?}", cases[i].case.as_ref().ok());
        match first.get(&key) {
            Some(&u) => twins[u].push(i),
            None => {
                first.insert(key, unique.len());
                unique.push(i);
                twins.push(Vec::new());
            }
        }
    }
    let refs: Vec<&Case> = unique
        .iter()
        .filter_map(|&i| cases[i].case.as_ref().ok())
        .collect();
    let cost: Vec<f64> = unique.iter().map(|&i| estimated_cost(&cases[i])).collect();
    let mut order: Vec<usize> = (0..unique.len()).collect();
    order.sort_by(|&i, &j| cost[j].total_cmp(&cost[i]).then(i.cmp(&j)));
    pool.install(|| {
        crate::run::simulate::simulate_each(&refs, &order, stop, &|u, result| {
            // A case cut short by a stop request is no outcome: it was not run.
            if matches!(result, Err(Error::Interrupted)) {
                return;
            }
            for &i in &twins[u] {
                finish(i, outcome(&cases[i], result.clone()));
            }
            finish(unique[u], outcome(&cases[unique[u]], result));
        })
    })?;
    Ok(results
        .into_inner()
        .expect("no worker panicked")
        .into_iter()
        .flatten()
        .collect())
}

/// The indices of `cases` (one list's values on the baseline) whose work
/// [`Study::check_values`] checks: the smallest and the largest value of a numeric
/// key, every value of a key of names.
fn work_checked(key: &str, cases: &[Case]) -> Vec<usize> {
    let numbers: Option<Vec<f64>> = cases
        .iter()
        .map(|c| match c.value(key) {
            Some(crate::run::case::KeyValue::Number(x)) => Some(x),
            Some(crate::run::case::KeyValue::Count(n)) => Some(n as f64),
            _ => None,
        })
        .collect();
    match numbers {
        Some(xs) if !xs.is_empty() => {
            let by = |f: fn(f64, f64) -> bool| {
                (0..xs.len()).fold(0, |best, i| if f(xs[i], xs[best]) { i } else { best })
            };
            let (lo, hi) = (by(|a, b| a < b), by(|a, b| a > b));
            if lo == hi {
                vec![lo]
            } else {
                vec![lo, hi]
            }
        }
        _ => (0..cases.len()).collect(),
    }
}

/// Whether the TOML value `d` is the value `v` as read (a string of the same text, a
/// number of the same value).
fn written_as(d: &toml::de::DeValue<'_>, v: &RawValue) -> bool {
    use toml::de::DeValue;
    match (d, v) {
        (DeValue::String(t), RawValue::Text(s)) => t.as_ref() == s,
        (DeValue::Float(f), RawValue::Number(x)) => {
            f.as_str().replace('_', "").parse::<f64>().ok() == Some(*x)
        }
        (DeValue::Integer(i), RawValue::Number(x)) => {
            i64::from_str_radix(&i.as_str().replace('_', ""), i.radix())
                .ok()
                .map(|i| i as f64)
                == Some(*x)
        }
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(s: &str) -> RawValue {
        RawValue::Text(s.to_string())
    }

    #[test]
    fn oat_varies_one_parameter_at_a_time() {
        let mut s = Study::new("s", SpaceKind::Oat);
        s.axes = vec![
            Axis {
                key: "voltage".into(),
                values: vec![t("1kV"), t("3kV")],
            },
            Axis {
                key: "length".into(),
                values: vec![t("5mm"), t("10mm"), t("20mm")],
            },
        ];
        let plan = s.plan().unwrap();
        assert_eq!(plan.len(), 5);
        let c = plan[3].case.as_ref().unwrap();
        assert_eq!(plan[3].group, "length");
        assert!((c.geometry.half_length() - 0.01).abs() < 1e-15);
        assert_eq!(c.drive.amplitude(), 1e4, "others stay at the baseline");
        assert!(plan.iter().enumerate().all(|(i, p)| p.id == i));
    }

    #[test]
    fn factorial_is_the_cartesian_product() {
        let mut s = Study::new("s", SpaceKind::Factorial);
        s.axes = vec![
            Axis {
                key: "voltage".into(),
                values: vec![t("1kV"), t("3kV")],
            },
            Axis {
                key: "waveform".into(),
                values: vec![t("sine"), t("square"), t("dc")],
            },
        ];
        let plan = s.plan().unwrap();
        assert_eq!(plan.len(), 6);
        let combos: Vec<(f64, &str)> = plan
            .iter()
            .map(|p| {
                let c = p.case.as_ref().unwrap();
                (c.drive.amplitude(), c.drive.waveform().name())
            })
            .collect();
        assert_eq!(
            combos,
            vec![
                (1e3, "sine"),
                (1e3, "square"),
                (1e3, "dc"),
                (3e3, "sine"),
                (3e3, "square"),
                (3e3, "dc")
            ]
        );
    }

    #[test]
    fn a_modulator_prestretch_out_of_range_is_refused_up_front() {
        let text = "name = \"m\"\n[vary]\nmode = \"oat\"\nvoltage = [\"1kV\"]\n[modulate]\nprestretch = [1.2, 0.5]\n";
        let err = Study::from_toml_str(text, Path::new("m.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("m.toml") && err.contains("prestretch = 0.5"),
            "{err}"
        );
    }

    #[test]
    fn modulator_repeats_oat_at_each_prestretch() {
        let mut s = Study::new("s", SpaceKind::Oat);
        s.axes = vec![
            Axis {
                key: "voltage".into(),
                values: vec![t("1kV"), t("3kV")],
            },
            Axis {
                key: "prestretch".into(),
                values: vec![RawValue::Number(1.2), RawValue::Number(2.0)],
            },
        ];
        s.modulator = vec![1.4, 1.8];
        let plan = s.plan().unwrap();
        // 4 OAT cases, then voltage (not prestretch) at each of the two modulators.
        assert_eq!(plan.len(), 4 + 2 * 2);
        assert_eq!(plan[5].group, "voltage@prestretch=1.4");
        assert_eq!(plan[5].case.as_ref().unwrap().prestretch, 1.4);
        assert_eq!(plan[7].modulator, Some(1.8));
    }

    #[test]
    fn invalid_combination_is_a_case_not_an_error() {
        let mut s = Study::new("s", SpaceKind::List);
        s.cases = vec![
            vec![("thickness".into(), t("-1mm"))],
            vec![("voltage".into(), t("3kV"))],
        ];
        let plan = s.plan().unwrap();
        assert!(plan[0].case.is_err());
        assert!(plan[1].case.is_ok());
        let out = run(&plan, 1, &|_| false, &|_| {}).unwrap();
        assert_eq!(out[0].status, "invalid");
        assert!(out[0].reason.as_ref().unwrap().contains("thickness"));
    }

    #[test]
    fn paper_study_is_table_a1() {
        let plan = Study::paper(Preload::DeadLoad).plan().unwrap();
        let count = |g: &str| plan.iter().filter(|p| p.group == g).count();
        assert_eq!(
            [
                count("length"),
                count("thickness"),
                count("voltage"),
                count("waveform"),
                count("frequency"),
                count("material"),
                count("prestretch")
            ],
            [4, 3, 5, 4, 5, 3, 5]
        );
        assert_eq!(count("fig2"), 2);
        assert_eq!(plan.len(), 29 + 2 + 5 * 24);
        assert!(plan.iter().all(|p| p.case.is_ok()));
        // f = 0.2 Hz runs three periods.
        let slow = plan
            .iter()
            .find(|p| p.group == "frequency" && p.label == "0.2Hz")
            .unwrap();
        assert!((slow.case.as_ref().unwrap().duration - 15.0).abs() < 1e-9);
    }

    #[test]
    fn case_count_is_checked_before_the_plan() {
        let mut s = Study::new("s", SpaceKind::Factorial);
        let values: Vec<RawValue> = (1..=1000).map(|i| RawValue::Number(i as f64)).collect();
        for key in ["voltage", "frequency", "length"] {
            s.axes.push(Axis {
                key: key.into(),
                values: values.clone(),
            });
        }
        assert_eq!(s.case_count(), Some(1_000_000_000));
        let e = s.plan().unwrap_err().to_string();
        assert!(e.contains("1000000000") && e.contains("--max-cases"), "{e}");
        // Overflow is an error too, not a wrap-around.
        for _ in 0..4 {
            s.axes.push(s.axes[0].clone());
        }
        assert_eq!(s.case_count(), None);
        assert!(s.plan().is_err());
        let paper = Study::paper(Preload::DeadLoad);
        assert_eq!(paper.case_count(), Some(paper.plan().unwrap().len()));
    }

    #[test]
    fn a_bad_value_is_refused_with_its_place() {
        let text = "[baseline]\nvoltage = \"5kV\"\n[vary]\nmode = \"oat\"\nvoltage = [\"1kV\", \"5 kv\"]\n";
        let e = Study::from_toml_str(text, Path::new("v.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("v.toml") && e.contains("line 5, column 19") && e.contains("5 kv"),
            "{e}"
        );
        let text = "[vary]\nmode = \"list\"\n[[cases]]\nwaveform = \"sine\"\n[[cases]]\nwaveform = \"sinus\"\n";
        let e = Study::from_toml_str(text, Path::new("l.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 6, column 12") && e.contains("sinus"),
            "{e}"
        );
    }

    #[test]
    fn study_file_parses_and_reports_typos() {
        let text = r#"
name = "demo"
[baseline]
voltage = "5kV"
[vary]
mode = "factorial"
length = ["10mm", "20mm"]
frequency = [5, 10]
"#;
        let s = Study::from_toml_str(text, Path::new("demo.toml")).unwrap();
        assert_eq!(s.kind, SpaceKind::Factorial);
        assert_eq!(s.plan().unwrap().len(), 4);
        let bad = text.replace("frequency", "frequncy");
        let e = Study::from_toml_str(&bad, Path::new("demo.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("did you mean 'frequency'"), "{e}");
        assert!(
            e.contains("demo.toml") && e.contains("line 8, column 1"),
            "{e}"
        );
        let bad = text.replace("[vary]", "[varry]");
        assert!(Study::from_toml_str(&bad, Path::new("d.toml"))
            .unwrap_err()
            .to_string()
            .contains("vary"));
        let bad = text.replace("voltage = \"5kV\"", "voltage = \"5 bananas\"");
        assert!(Study::from_toml_str(&bad, Path::new("d.toml")).is_err());
    }
}
