//! The files of a bifurcation diagram and of a regime map
//! ([`deasim::analysis::bifurcation`]), and their readers (what the figures are drawn from).
//!
//! A bifurcation folder holds
//! - `bifurcation.csv`: `<key column>,time_s,lambda,dlambda_dt`, the last
//!   stroboscopic samples (λ(jT), λ̇(jT)) of every point, in the order of the values;
//! - `bifurcation_points.csv`: `<key column>,regime,regime_period_multiple,
//!   largest_lyapunov_exponent_per_s,lyapunov_half_width_per_s,
//!   attractor_amplitude_min,attractor_amplitude_mean,attractor_amplitude_max,note`,
//!   one row a point (a failed point: `regime` empty, its error in `note`);
//! - `bifurcation.json` ([`SweepJson`]): the axis, the settings and the resolved
//!   case (the varied key null), so that the run can be repeated and its figure
//!   titled.
//!
//! A regime-map folder holds `regime_map.csv` (`<x column>,<y column>,regime,
//! regime_period_multiple,largest_lyapunov_exponent_per_s,lyapunov_half_width_per_s,
//! attractor_amplitude_mean,note`, x outermost) and `regime_map.json`.
//!
//! The key columns are those of `cases.csv` ([`deasim::run::case::keys::KeyDef::csv_column`]:
//! `voltage_v`, `thickness_m`, …), SI. Parameters are written in Rust's shortest
//! round-trip decimal ([`crate::cells::display`]), computed signals in the same
//! digits in scientific form ([`crate::cells::exponent`]); a missing value is an
//! empty cell.

use crate::error::{Error, Result};
use crate::folder::write_atomic;
use crate::records::case_json;
use deasim::analysis::bifurcation::Axis;
use deasim::run::case::keys::{self, KeyDef};
use deasim::run::case::Case;
use deasim::run::regime::RegimeAnalysis;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The columns of `bifurcation.csv` after the key's.
pub const STROBE_COLUMNS: [&str; 3] = ["time_s", "lambda", "dlambda_dt"];

/// The columns of `bifurcation_points.csv` after the key's.
pub const POINT_COLUMNS: [&str; 8] = [
    "regime",
    "regime_period_multiple",
    "largest_lyapunov_exponent_per_s",
    "lyapunov_half_width_per_s",
    "attractor_amplitude_min",
    "attractor_amplitude_mean",
    "attractor_amplitude_max",
    "note",
];

/// The columns of `regime_map.csv` after the two keys'.
pub const MAP_COLUMNS: [&str; 6] = [
    "regime",
    "regime_period_multiple",
    "largest_lyapunov_exponent_per_s",
    "lyapunov_half_width_per_s",
    "attractor_amplitude_mean",
    "note",
];

/// One varied key, as recorded in the JSON of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxisRecord {
    /// The case key (`voltage`).
    pub key: String,
    /// Its column in the CSV files (`voltage_v`).
    pub column: String,
    /// The SI unit of its values (`V`, `—` for a pure number).
    pub unit: String,
    /// The first value, SI.
    pub from: f64,
    /// The last value, SI.
    pub to: f64,
    /// The number of values.
    pub points: usize,
    /// `linear` or `log`.
    pub scale: String,
}

impl AxisRecord {
    /// The record of `axis`.
    pub fn of(axis: &Axis) -> AxisRecord {
        AxisRecord {
            key: axis.key.name.to_string(),
            column: axis.key.csv_column.to_string(),
            unit: axis.key.unit.to_string(),
            from: axis.values[0],
            to: *axis.values.last().expect("an axis has at least 2 values"),
            points: axis.values.len(),
            scale: axis.spacing.name().to_string(),
        }
    }

    /// The key's definition (`None`: a key this version does not know).
    pub fn key_def(&self) -> Option<&'static KeyDef> {
        keys::find(&self.key)
    }
}

/// How many points ended in each regime, and how many failed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RegimeCount {
    /// The regime's name (`periodic`, `chaotic`, …), or `failed`.
    pub regime: String,
    /// Its points.
    pub points: usize,
}

/// `bifurcation.json` and `regime_map.json`: what was varied, how, and the case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepJson {
    /// `bifurcation` or `regime-map`.
    pub command: String,
    /// The varied keys: one (bifurcation) or x then y (regime map).
    pub axes: Vec<AxisRecord>,
    /// The stroboscopic samples kept per point (bifurcation), else `None`.
    pub strobes_per_point: Option<usize>,
    /// The points per regime, in the order of [`regime_order`].
    pub regimes: Vec<RegimeCount>,
    /// The ranges [first, last] of consecutive chaotic values (bifurcation), SI.
    pub chaotic_ranges: Vec<[f64; 2]>,
    /// The resolved case of the first point, with the varied keys null.
    pub case: Value,
    /// The deasim version that wrote it.
    pub deasim_version: String,
}

/// The regime names in the order of summaries and legends (`failed` last).
pub fn regime_order() -> [&'static str; 7] {
    [
        "steady",
        "periodic",
        "quasi_periodic",
        "chaotic",
        "transient",
        "undetermined",
        "failed",
    ]
}

/// The points of `results` per regime (those present only).
pub fn regime_counts(results: &[deasim::Result<RegimeAnalysis>]) -> Vec<RegimeCount> {
    let names: Vec<&str> = results
        .iter()
        .map(|r| r.as_ref().map_or("failed", |a| a.regime.name()))
        .collect();
    count_names(&names)
}

/// The points of each regime name in `names` (those present only), in the order of
/// [`regime_order`].
fn count_names(names: &[&str]) -> Vec<RegimeCount> {
    regime_order()
        .into_iter()
        .map(|name| RegimeCount {
            regime: name.to_string(),
            points: names.iter().filter(|n| **n == name).count(),
        })
        .filter(|c| c.points > 0)
        .collect()
}

fn opt_exponent(x: Option<f64>) -> String {
    x.map_or_else(String::new, |v| format!("{v:e}"))
}

fn csv_writer() -> csv::Writer<Vec<u8>> {
    csv::Writer::from_writer(Vec::new())
}

fn finish_csv(w: csv::Writer<Vec<u8>>, what: &'static str) -> Result<Vec<u8>> {
    w.into_inner()
        .map_err(|e| Error::encode(what, e.into_error()))
}

/// The regime cells of one result: regime, k, λ₁, h, and the note.
fn regime_cells(r: &deasim::Result<RegimeAnalysis>) -> (String, String, String, String, String) {
    match r {
        Ok(a) => (
            a.regime.name().to_string(),
            a.regime
                .multiple()
                .map_or_else(String::new, |k| k.to_string()),
            opt_exponent(a.lyapunov.map(|l| l.exponent)),
            opt_exponent(a.lyapunov.map(|l| l.half_width)),
            a.note.clone().unwrap_or_default(),
        ),
        Err(e) => (
            String::new(),
            String::new(),
            String::new(),
            String::new(),
            e.to_string(),
        ),
    }
}

/// The bytes of `bifurcation.csv`: the last `periods` stroboscopic samples of each
/// point of `axis` (all of them when a run has fewer).
pub fn bifurcation_csv(
    axis: &Axis,
    results: &[deasim::Result<RegimeAnalysis>],
    periods: usize,
) -> Result<Vec<u8>> {
    const WHAT: &str = "bifurcation.csv";
    let mut w = csv_writer();
    let bad = |e| Error::encode(WHAT, e);
    let mut header = vec![axis.key.csv_column];
    header.extend(STROBE_COLUMNS);
    w.write_record(&header).map_err(bad)?;
    for (v, r) in axis.values.iter().zip(results) {
        let Ok(a) = r else { continue };
        let kept = &a.strobes[a.strobes.len().saturating_sub(periods)..];
        for s in kept {
            w.write_record([
                v.to_string(),
                s.time.to_string(),
                format!("{:e}", s.lambda),
                format!("{:e}", s.rate),
            ])
            .map_err(bad)?;
        }
    }
    finish_csv(w, WHAT)
}

/// The bytes of `bifurcation_points.csv`: one row a point of `axis`.
pub fn bifurcation_points_csv(
    axis: &Axis,
    results: &[deasim::Result<RegimeAnalysis>],
) -> Result<Vec<u8>> {
    const WHAT: &str = "bifurcation_points.csv";
    let mut w = csv_writer();
    let bad = |e| Error::encode(WHAT, e);
    let mut header = vec![axis.key.csv_column];
    header.extend(POINT_COLUMNS);
    w.write_record(&header).map_err(bad)?;
    for (v, r) in axis.values.iter().zip(results) {
        let (regime, k, l1, h, note) = regime_cells(r);
        let spread = r
            .as_ref()
            .ok()
            .and_then(|a| a.attractor)
            .map(|a| a.steady_amplitude);
        w.write_record([
            v.to_string(),
            regime,
            k,
            l1,
            h,
            opt_exponent(spread.map(|s| s.min)),
            opt_exponent(spread.map(|s| s.mean)),
            opt_exponent(spread.map(|s| s.max)),
            note,
        ])
        .map_err(bad)?;
    }
    finish_csv(w, WHAT)
}

/// The bytes of `regime_map.csv`: one row a point of the grid of `x` (outermost)
/// and `y`; `results` in that order.
pub fn regime_map_csv(
    x: &Axis,
    y: &Axis,
    results: &[deasim::Result<RegimeAnalysis>],
) -> Result<Vec<u8>> {
    const WHAT: &str = "regime_map.csv";
    let mut w = csv_writer();
    let bad = |e| Error::encode(WHAT, e);
    let mut header = vec![x.key.csv_column, y.key.csv_column];
    header.extend(MAP_COLUMNS);
    w.write_record(&header).map_err(bad)?;
    let cells = x
        .values
        .iter()
        .flat_map(|xv| y.values.iter().map(move |yv| (*xv, *yv)));
    for ((xv, yv), r) in cells.zip(results) {
        let (regime, k, l1, h, note) = regime_cells(r);
        let mean = r
            .as_ref()
            .ok()
            .and_then(|a| a.attractor)
            .map(|a| a.steady_amplitude.mean);
        w.write_record([
            xv.to_string(),
            yv.to_string(),
            regime,
            k,
            l1,
            h,
            opt_exponent(mean),
            note,
        ])
        .map_err(bad)?;
    }
    finish_csv(w, WHAT)
}

/// The JSON record of a sweep of `case` (the first point's) over `axes`.
/// `bifurcation.json`'s or `regime_map.json`'s record of a sweep.
pub fn sweep_json(
    command: &str,
    case: &Case,
    axes: &[&Axis],
    results: &[deasim::Result<RegimeAnalysis>],
    strobes_per_point: Option<usize>,
) -> SweepJson {
    let mut c = case_json(case);
    if let Some(obj) = c.as_object_mut() {
        for a in axes {
            obj.insert(a.key.json_name.into(), Value::Null);
        }
    }
    let chaotic = if axes.len() == 1 {
        deasim::analysis::bifurcation::chaotic_ranges(&axes[0].values, results)
            .into_iter()
            .map(|(a, b)| [a, b])
            .collect()
    } else {
        Vec::new()
    };
    SweepJson {
        command: command.to_string(),
        axes: axes.iter().map(|a| AxisRecord::of(a)).collect(),
        strobes_per_point,
        regimes: regime_counts(results),
        chaotic_ranges: chaotic,
        case: c,
        deasim_version: env!("CARGO_PKG_VERSION").into(),
    }
}

fn write_json(path: &Path, record: &SweepJson, what: &'static str) -> Result<()> {
    let mut text = serde_json::to_string_pretty(record).map_err(|e| Error::encode(what, e))?;
    text.push('\n');
    write_atomic(path, text.as_bytes())
}

/// Writes `bifurcation.csv`, `bifurcation_points.csv` and `bifurcation.json` of the
/// sweep `axis` of `case` (the first point's) into `dir`, keeping the last `periods`
/// stroboscopic samples of each point; returns the files written and the record.
pub fn write_bifurcation(
    dir: &Path,
    case: &Case,
    axis: &Axis,
    results: &[deasim::Result<RegimeAnalysis>],
    periods: usize,
) -> Result<(Vec<PathBuf>, SweepJson)> {
    let strobes = dir.join("bifurcation.csv");
    write_atomic(&strobes, &bifurcation_csv(axis, results, periods)?)?;
    let points = dir.join("bifurcation_points.csv");
    write_atomic(&points, &bifurcation_points_csv(axis, results)?)?;
    let record = sweep_json("bifurcation", case, &[axis], results, Some(periods));
    let json = dir.join("bifurcation.json");
    write_json(&json, &record, "bifurcation.json")?;
    Ok((vec![strobes, points, json], record))
}

/// Most stroboscopic samples kept per point of a bifurcation diagram.
pub const MAX_PERIODS: usize = 1_000_000;

/// Refuses a bifurcation diagram that keeps no or too many stroboscopic samples per
/// point, or whose drive has no period (a DC step: no stroboscopic section).
pub fn check_bifurcation(cases: &[Case], periods: usize) -> Result<()> {
    if !(1..=MAX_PERIODS).contains(&periods) {
        return Err(Error::Input(deasim::Error::out_of_range(
            "periods",
            periods as f64,
            &format!("keep 1 to {MAX_PERIODS} stroboscopic samples per point"),
        )));
    }
    if let Some(c) = cases.iter().find(|c| c.drive.period().is_none()) {
        return Err(Error::Input(deasim::Error::invalid(
            "waveform",
            c.drive.waveform().name(),
            "a bifurcation diagram plots the stroboscopic samples λ(jT) of a periodic drive, and a DC drive has no period: use a periodic waveform, or a regime map for the regimes of DC steps",
        )));
    }
    Ok(())
}

/// Writes `regime_map.csv` and `regime_map.json` of the grid `x` × `y` (x
/// outermost) of `case` (the first point's) into `dir`; returns the files written and
/// the record.
pub fn write_regime_map(
    dir: &Path,
    case: &Case,
    x: &Axis,
    y: &Axis,
    results: &[deasim::Result<RegimeAnalysis>],
) -> Result<(Vec<PathBuf>, SweepJson)> {
    let csv_path = dir.join("regime_map.csv");
    write_atomic(&csv_path, &regime_map_csv(x, y, results)?)?;
    let record = sweep_json("regime-map", case, &[x, y], results, None);
    let json = dir.join("regime_map.json");
    write_json(&json, &record, "regime_map.json")?;
    Ok((vec![csv_path, json], record))
}

/// A regime cell read back: the point's regime (`""` for a failed point), k, λ₁ and
/// its half-width.
#[derive(Debug, Clone, PartialEq)]
pub struct RegimeCell {
    /// The regime's name, empty for a failed point.
    pub regime: String,
    /// k of a periodic regime's k-cycle.
    pub multiple: Option<usize>,
    /// λ₁, 1/s.
    pub exponent: Option<f64>,
    /// λ₁'s half-width, 1/s.
    pub half_width: Option<f64>,
}

/// A bifurcation folder read back.
#[derive(Debug, Clone, PartialEq)]
pub struct BifurcationData {
    /// `bifurcation.json`.
    pub info: SweepJson,
    /// (value, λ) of every stroboscopic sample of `bifurcation.csv`.
    pub strobes: Vec<(f64, f64)>,
    /// (value, cell) of every row of `bifurcation_points.csv`.
    pub points: Vec<(f64, RegimeCell)>,
}

/// A regime-map folder read back.
#[derive(Debug, Clone, PartialEq)]
pub struct RegimeMapData {
    /// `regime_map.json`.
    pub info: SweepJson,
    /// (x, y, cell) of every row of `regime_map.csv`.
    pub cells: Vec<(f64, f64, RegimeCell)>,
}

fn read_json(path: &Path) -> Result<SweepJson> {
    let text = deasim::base::input::read_text(path, deasim::base::input::MAX_INPUT_BYTES)?;
    serde_json::from_str(&text).map_err(|e| Error::malformed(path, "not a sweep record", e))
}

/// The rows of the CSV file `path` whose header starts with `columns`, as text.
fn read_rows(path: &Path, columns: &[&str]) -> Result<Vec<csv::StringRecord>> {
    let file = std::fs::File::open(path).map_err(|e| Error::io("cannot read", path, e))?;
    let mut r = csv::Reader::from_reader(std::io::BufReader::new(file));
    let header = r
        .headers()
        .map_err(|e| Error::malformed(path, "not a CSV file", e))?
        .clone();
    if header.len() < columns.len() || header.iter().zip(columns).any(|(h, c)| h != *c) {
        return Err(Error::malformed(
            path,
            format!("expected the columns {}", columns.join(",")),
            std::io::Error::other(format!(
                "the header is {}",
                header.iter().collect::<Vec<_>>().join(",")
            )),
        ));
    }
    r.records()
        .enumerate()
        .map(|(i, rec)| rec.map_err(|e| Error::malformed(path, format!("bad row {}", i + 2), e)))
        .collect()
}

fn number(path: &Path, row: usize, cell: &str) -> Result<f64> {
    cell.parse().map_err(|e| {
        Error::malformed(
            path,
            format!("row {}: '{cell}' is not a number", row + 2),
            e,
        )
    })
}

fn optional(path: &Path, row: usize, cell: &str) -> Result<Option<f64>> {
    if cell.is_empty() {
        Ok(None)
    } else {
        number(path, row, cell).map(Some)
    }
}

fn cell(path: &Path, row: usize, rec: &csv::StringRecord, from: usize) -> Result<RegimeCell> {
    let get = |i: usize| rec.get(from + i).unwrap_or("");
    Ok(RegimeCell {
        regime: get(0).to_string(),
        multiple: optional(path, row, get(1))?.map(|k| k as usize),
        exponent: optional(path, row, get(2))?,
        half_width: optional(path, row, get(3))?,
    })
}

/// The column of the axis `k` of `info`.
fn axis_column(info: &SweepJson, k: usize, path: &Path) -> Result<String> {
    info.axes.get(k).map(|a| a.column.clone()).ok_or_else(|| {
        Error::malformed(
            path,
            "not a sweep record",
            std::io::Error::other(format!("it has {} axes", info.axes.len())),
        )
    })
}

/// Reads the files of a bifurcation folder `dir`.
pub fn read_bifurcation(dir: &Path) -> Result<BifurcationData> {
    let json = dir.join("bifurcation.json");
    let info = read_json(&json)?;
    let key = axis_column(&info, 0, &json)?;
    let path = dir.join("bifurcation.csv");
    let mut columns = vec![key.as_str()];
    columns.extend(STROBE_COLUMNS);
    let strobes = read_rows(&path, &columns)?
        .iter()
        .enumerate()
        .map(|(i, r)| Ok((number(&path, i, &r[0])?, number(&path, i, &r[2])?)))
        .collect::<Result<Vec<_>>>()?;
    let path = dir.join("bifurcation_points.csv");
    let mut columns = vec![key.as_str()];
    columns.extend(POINT_COLUMNS);
    let points = read_rows(&path, &columns)?
        .iter()
        .enumerate()
        .map(|(i, r)| Ok((number(&path, i, &r[0])?, cell(&path, i, r, 1)?)))
        .collect::<Result<Vec<_>>>()?;
    Ok(BifurcationData {
        info,
        strobes,
        points,
    })
}

/// Reads the files of a regime-map folder `dir`.
pub fn read_regime_map(dir: &Path) -> Result<RegimeMapData> {
    let json = dir.join("regime_map.json");
    let info = read_json(&json)?;
    let (x, y) = (axis_column(&info, 0, &json)?, axis_column(&info, 1, &json)?);
    let path = dir.join("regime_map.csv");
    let mut columns = vec![x.as_str(), y.as_str()];
    columns.extend(MAP_COLUMNS);
    let cells = read_rows(&path, &columns)?
        .iter()
        .enumerate()
        .map(|(i, r)| {
            Ok((
                number(&path, i, &r[0])?,
                number(&path, i, &r[1])?,
                cell(&path, i, r, 2)?,
            ))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(RegimeMapData { info, cells })
}

/// Writes `regime_map.csv` and `regime_map.json` into `dir` (a study's `figures/`)
/// from the records of a factorial study over exactly two numeric keys (every
/// other key fixed): the regime of each of its cases over the plane of the two, as
/// `deasim regime-map` writes it for its grid. `None` for any other study, and for
/// one whose completed cases were not analysed (`lyapunov = off`): nothing written.
pub fn write_study_regime_map(
    dir: &Path,
    study: &deasim::design::study::Study,
    records: &[crate::cases::CaseRecord],
) -> Result<Option<Vec<PathBuf>>> {
    use deasim::run::case::KeyValue;
    if study.kind != deasim::design::study::SpaceKind::Factorial
        || study.axes.len() != 2
        || !study.extra.is_empty()
    {
        return Ok(None);
    }
    let defs: Vec<&'static KeyDef> = study
        .axes
        .iter()
        .filter_map(|a| keys::find(&a.key))
        .filter(|k| k.kind.is_numeric())
        .collect();
    let [kx, ky] = defs[..] else {
        return Ok(None);
    };
    // Not analysed (`lyapunov = off`): no map to draw.
    if records
        .iter()
        .any(|r| r.status == "ok" && r.regime.is_empty())
    {
        return Ok(None);
    }
    let plan = study.plan()?;
    let value = |id: usize, k: &KeyDef| match plan.get(id).map(|p| p.case.as_ref()) {
        Some(Ok(c)) => match c.value(k.name) {
            Some(KeyValue::Number(x)) => Some(x),
            _ => None,
        },
        _ => None,
    };
    let mut w = csv_writer();
    let bad = |e| Error::encode("regime_map.csv", e);
    let mut header = vec![kx.csv_column, ky.csv_column];
    header.extend(MAP_COLUMNS);
    w.write_record(&header).map_err(bad)?;
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    let mut names: Vec<&str> = Vec::new();
    for r in records {
        let (Some(x), Some(y)) = (value(r.case_id, kx), value(r.case_id, ky)) else {
            continue;
        };
        xs.push(x);
        ys.push(y);
        let regime = if r.status == "ok" {
            r.regime.clone()
        } else {
            String::new()
        };
        names.push(if regime.is_empty() {
            "failed"
        } else {
            r.regime.as_str()
        });
        let num = |v: Option<f64>| opt_exponent(v);
        w.write_record([
            x.to_string(),
            y.to_string(),
            regime,
            r.regime_period_multiple
                .map_or_else(String::new, |k| k.to_string()),
            num(r.largest_lyapunov_exponent_per_s),
            num(r.lyapunov_half_width_per_s),
            num(r.attractor_amplitude_mean),
            if r.status == "ok" {
                String::new()
            } else {
                format!("{}: {}", r.status, r.reason)
            },
        ])
        .map_err(bad)?;
    }
    if xs.is_empty() {
        return Ok(None);
    }
    let axis = |k: &KeyDef, v: &[f64]| {
        let mut d = v.to_vec();
        d.sort_by(f64::total_cmp);
        d.dedup();
        AxisRecord {
            key: k.name.to_string(),
            column: k.csv_column.to_string(),
            unit: k.unit.to_string(),
            from: d[0],
            to: d[d.len() - 1],
            points: d.len(),
            scale: "linear".into(),
        }
    };
    let mut case = case_json(&study.baseline_case()?);
    if let Some(obj) = case.as_object_mut() {
        for k in [kx, ky] {
            obj.insert(k.json_name.into(), Value::Null);
        }
    }
    let record = SweepJson {
        command: "study".into(),
        axes: vec![axis(kx, &xs), axis(ky, &ys)],
        strobes_per_point: None,
        regimes: count_names(&names),
        chaotic_ranges: Vec::new(),
        case,
        deasim_version: env!("CARGO_PKG_VERSION").into(),
    };
    std::fs::create_dir_all(dir).map_err(|e| Error::io("cannot create", dir, e))?;
    let csv_path = dir.join("regime_map.csv");
    write_atomic(&csv_path, &finish_csv(w, "regime_map.csv")?)?;
    let json = dir.join("regime_map.json");
    write_json(&json, &record, "regime_map.json")?;
    Ok(Some(vec![csv_path, json]))
}
