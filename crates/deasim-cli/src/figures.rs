//! Which figures each command draws, and the data files they are drawn from.
//!
//! Every figure is drawn from files a run wrote (`trajectory.csv`, `spectrum.csv`,
//! `indicators.json` of `simulate`; `figures/*.csv`, `figures/index.json` and the
//! ranking files of `study --plot` and `reproduce`), so `deasim plot DIR` redraws
//! exactly what the run drew, without simulating again.

use crate::output::{case_json, write_atomic};
use crate::plot::{Bars, Figure, Format, Lines, Mark, Panel, Polygon, Radar, Series, Table};
use anyhow::{bail, Context, Result};
use deasim::study::CaseOutcome;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// How figures are drawn.
#[derive(Debug, Clone, Copy)]
pub struct PlotOptions {
    /// Image formats.
    pub format: Format,
    /// Length of the steady-state detail window at the end of a run, s.
    pub steady_window: f64,
    /// Plot spectra with a logarithmic amplitude axis.
    pub log_spectrum: bool,
    /// Draw the drive voltage on a second axis of the time response.
    pub voltage_trace: bool,
}

impl Default for PlotOptions {
    fn default() -> Self {
        PlotOptions {
            format: Format::Svg,
            steady_window: 0.02,
            log_spectrum: false,
            voltage_trace: true,
        }
    }
}

/// Length of the early-transient detail, s (the paper's Fig. 2c).
pub const TRANSIENT_WINDOW: f64 = 0.2;

/// Groups with more cases than this get no overlaid trace figures (unreadable).
pub const MAX_OVERLAY: usize = 10;

/// Most polygons on one radar: a larger group shows its best-scoring values.
pub const MAX_RADAR: usize = 12;

/// Panel letter (a), (b), …; past (z) the panel number.
fn panel_letter(k: usize) -> String {
    if k < 26 {
        char::from(b'a' + k as u8).to_string()
    } else {
        (k + 1).to_string()
    }
}

/// The five indicators as (CSV column, axis name with unit).
const INDICATORS: [(&str, &str); 5] = [
    ("steady_amplitude", "As"),
    ("overshoot_percent", "Mp (%)"),
    ("settling_time", "Ts (s)"),
    ("lambda_max", "λmax"),
    ("lambda_min", "λmin"),
];

/// Radar axis names, in the order of the ranking files' `*_norm` columns.
const RADAR_AXES: [&str; 5] = ["As", "Mp", "Ts", "λmax", "λmin"];

/// One group of overlaid cases in `figures/index.json`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct GroupEntry {
    /// File prefix of its data and figures (`fig3_length`, or the group name).
    pub prefix: String,
    /// The study group (parameter) it shows.
    pub group: String,
    /// Title: the group and the parameters its cases share.
    pub title: String,
    /// Whether the full time record and the 0.2 s transient were saved (Fig. 2).
    pub time: bool,
}

/// `figures/index.json`: what a study's figure data holds.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct FigureIndex {
    /// The study's name.
    pub study: String,
    /// Name the figures as the paper's (fig10_radar, fig11_comprehensive).
    pub paper_numbers: bool,
    /// The groups.
    pub groups: Vec<GroupEntry>,
    /// The resolved baseline case (as in indicators.json), if known.
    #[serde(default)]
    pub baseline: Value,
}

/// Labelled values of a resolved case (from its JSON), in a fixed order.
pub fn case_facts(case: &Value) -> Vec<(&'static str, String)> {
    let num = |k: &str| case.get(k).and_then(Value::as_f64);
    let text = |k: &str| {
        case.get(k)
            .and_then(Value::as_str)
            .unwrap_or("")
            .to_string()
    };
    let si = crate::tables::si;
    let mut v = vec![(
        "material",
        case.pointer("/material/name")
            .and_then(Value::as_str)
            .unwrap_or("?")
            .to_string(),
    )];
    if let Some(x) = num("prestretch") {
        v.push(("prestretch", format!("λp = {x}")));
    }
    if let Some(x) = num("length_m") {
        v.push(("length", format!("L0 = {}", si(x, "m"))));
    }
    if let Some(x) = num("thickness_m") {
        v.push(("thickness", format!("H0 = {}", si(x, "m"))));
    }
    if let Some(x) = num("voltage_v") {
        v.push(("voltage", format!("V0 = {}", si(x, "V"))));
    }
    if let Some(x) = num("frequency_hz") {
        v.push(("frequency", format!("f = {}", si(x, "Hz"))));
    }
    v.push(("waveform", text("waveform")));
    v.push(("preload", text("preload")));
    if let Some(z) = num("damping_ratio").filter(|z| *z > 0.0) {
        v.push(("damping_ratio", format!("ζ = {z}")));
    }
    if let Some(c) = num("damping_coefficient_per_s").filter(|c| *c > 0.0) {
        v.push(("damping_coefficient", format!("c = {c}/s")));
    }
    v
}

/// The facts shared by all `cases` (what a figure over them holds fixed).
fn shared_facts(cases: &[Value]) -> String {
    let all: Vec<Vec<(&str, String)>> = cases.iter().map(case_facts).collect();
    let Some(first) = all.first() else {
        return String::new();
    };
    first
        .iter()
        .filter(|f| all.iter().all(|c| c.contains(f)))
        .map(|f| f.1.clone())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The symbol of a study parameter in legends ("λp", "L0", …), or its name.
fn symbol(key: &str) -> &str {
    match key {
        "prestretch" => "λp",
        "prestretch_y" => "λp,y",
        "length" => "L0",
        "thickness" => "H0",
        "voltage" => "V0",
        "frequency" => "f",
        "damping_ratio" => "ζ",
        "damping_coefficient" => "c",
        other => other,
    }
}

/// A value with a unit suffix spaced as in print: "5mm" → "5 mm", "10kV" → "10 kV".
fn spaced(value: &str) -> String {
    let n = value
        .char_indices()
        .take_while(|(_, c)| c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E'))
        .map(|(i, c)| i + c.len_utf8())
        .last()
        .unwrap_or(0);
    // "1e" of "1eV" is not a number: back off to the longest numeric prefix.
    let n = (0..=n)
        .rev()
        .find(|&k| k > 0 && value[..k].parse::<f64>().is_ok())
        .unwrap_or(0);
    let (num, unit) = value.split_at(n);
    if n > 0 && unit.starts_with(|c: char| c.is_alphabetic()) {
        format!("{num} {unit}")
    } else {
        value.to_string()
    }
}

/// A case's legend label that names its parameter: value "1.2" of group "prestretch"
/// → "λp = 1.2", "5mm" of "length" → "L0 = 5 mm", a factorial case
/// "voltage=2kV frequency=5Hz" → "V0 = 2 kV, f = 5 Hz". Other groups keep the value.
pub fn value_label(group: &str, value: &str) -> String {
    if value.contains('=') {
        return value
            .split_whitespace()
            .map(|kv| match kv.split_once('=') {
                Some((k, v)) => format!("{} = {}", symbol(k), spaced(v)),
                None => kv.to_string(),
            })
            .collect::<Vec<_>>()
            .join(", ");
    }
    // "prestretch (Fig. 2 pair)" is the pre-stretch too.
    let key = group.split_whitespace().next().unwrap_or("");
    let known = symbol(key) != key || matches!(key, "material" | "waveform" | "preload" | "solver");
    if known {
        format!("{} = {}", symbol(key), spaced(value))
    } else {
        value.to_string()
    }
}

/// The parameters a group of "k=v k=v" labels varies, in order ("voltage × frequency").
fn varied_keys(labels: &[String]) -> Vec<String> {
    let mut keys: Vec<String> = Vec::new();
    for l in labels {
        for kv in l.split_whitespace() {
            if let Some((k, _)) = kv.split_once('=') {
                if !keys.iter().any(|x| x == k) {
                    keys.push(k.to_string());
                }
            }
        }
    }
    keys
}

/// The title of a group figure: what it varies, then what it holds fixed.
fn group_title(group: &str, labels: &[String], fixed: &str) -> String {
    let keys = varied_keys(labels);
    let head = match group {
        "factorial" if !keys.is_empty() => format!("Factorial over {}", keys.join(" × ")),
        "list" if !keys.is_empty() => format!("Cases varying {}", keys.join(", ")),
        g => {
            let key = g.split_whitespace().next().unwrap_or("");
            if symbol(key) != key {
                format!("Effect of {key} {}{}", symbol(key), &g[key.len()..])
            } else {
                format!("Effect of {g}")
            }
        }
    };
    if fixed.is_empty() {
        head
    } else {
        format!("{head} — {fixed}")
    }
}

/// The steady-state detail window: the requested length, or two periods of the
/// slowest response among the cases if that is longer. `periods` are the periods
/// 1/f_dom of each case's dominant response (see [`response_period`]): what the
/// reader sees — a released film rings at hundreds of Hz under a 10 Hz drive, and two
/// drive periods of that ring would be a solid band.
/// The period of a case's dominant response, 1/f_dom, or the drive period when the
/// spectrum has no dominant peak (`None` for DC without one).
pub fn response_period(dominant_hz: Option<f64>, drive_hz: Option<f64>) -> Option<f64> {
    dominant_hz
        .filter(|f| *f > 0.0)
        .or(drive_hz.filter(|f| *f > 0.0))
        .map(|f| 1.0 / f)
}

pub fn steady_window(requested: f64, periods: impl IntoIterator<Item = f64>) -> f64 {
    let slowest = periods
        .into_iter()
        .filter(|p| p.is_finite() && *p > 0.0)
        .fold(0.0, f64::max);
    requested.max(2.0 * slowest)
}

/// A CSV file's bytes from a header and rows of cells.
pub fn csv_from_rows(header: &[&str], rows: impl Iterator<Item = Vec<String>>) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header)?;
    for r in rows {
        w.write_record(&r)?;
    }
    Ok(w.into_inner().map_err(|e| e.into_error())?)
}

fn opt(x: Option<f64>) -> String {
    x.map(|v| format!("{v:e}")).unwrap_or_default()
}

/// Writes the long-format figure data of one group of cases into `dir`:
/// `{prefix}_indicators.csv`, `_spectrum.csv`, `_steady.csv` (the last
/// `steady_window` s), `_phase.csv` and, when `full_time`, `_time.csv` and
/// `_transient.csv` (the first 0.2 s). Returns the group's index entry.
pub fn write_group_data(
    dir: &Path,
    prefix: &str,
    group: &str,
    cases: &[&CaseOutcome],
    full_time: bool,
    steady_window: f64,
) -> Result<GroupEntry> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let label = |o: &CaseOutcome| o.planned.label.clone();
    let sims: Vec<(&CaseOutcome, &deasim::simulate::Simulation)> = cases
        .iter()
        .filter_map(|o| o.simulation.as_ref().map(|s| (*o, s)))
        .collect();
    // Two periods of the slowest dominant response at least.
    let steady_window = self::steady_window(
        steady_window,
        sims.iter().filter_map(|(o, s)| {
            let drive = o
                .planned
                .case
                .as_ref()
                .ok()
                .map(case_json)
                .filter(|c| c.get("waveform").and_then(Value::as_str) != Some("dc"))
                .and_then(|c| c.get("frequency_hz").and_then(Value::as_f64));
            response_period(s.dominant.map(|p| p.frequency_hz), drive)
        }),
    );
    let put = |name: &str, bytes: Vec<u8>| {
        write_atomic(&dir.join(format!("{prefix}_{name}.csv")), &bytes)
    };
    let mut header = vec!["value"];
    header.extend(INDICATORS.iter().map(|i| i.0));
    header.extend(["dominant_frequency_hz", "status"]);
    put(
        "indicators",
        csv_from_rows(
            &header,
            cases.iter().map(|o| {
                let ind = o.simulation.as_ref().and_then(|s| s.indicators.as_ref());
                vec![
                    label(o),
                    opt(ind.map(|i| i.steady_amplitude)),
                    opt(ind.and_then(|i| i.overshoot_percent)),
                    opt(ind.and_then(|i| i.settling_time)),
                    opt(ind.map(|i| i.lambda_max)),
                    opt(ind.map(|i| i.lambda_min)),
                    opt(o
                        .simulation
                        .as_ref()
                        .and_then(|s| s.dominant)
                        .map(|p| p.frequency_hz)),
                    o.status.clone(),
                ]
            }),
        )?,
    )?;
    put(
        "spectrum",
        csv_from_rows(
            &["value", "frequency_hz", "amplitude"],
            sims.iter().flat_map(|(o, s)| {
                let l = label(o);
                s.spectrum.iter().flat_map(move |sp| {
                    let l = l.clone();
                    sp.frequencies
                        .iter()
                        .zip(&sp.amplitudes)
                        .take_while(|(f, _)| **f <= 2000.0)
                        .map(move |(f, a)| vec![l.clone(), format!("{f}"), format!("{a:e}")])
                })
            }),
        )?,
    )?;
    let window_rows = |from_end: bool, width: f64, with_rate: bool| {
        sims.iter().flat_map(move |(o, s)| {
            let tr = &s.trajectory;
            let end = tr.time.last().copied().unwrap_or(0.0);
            let l = label(o);
            (0..tr.time.len())
                .filter(move |&i| {
                    if from_end {
                        tr.time[i] >= end - width - 1e-12
                    } else {
                        tr.time[i] <= width + 1e-12
                    }
                })
                .map(move |i| {
                    let mut r = vec![
                        l.clone(),
                        format!("{}", tr.time[i]),
                        format!("{:e}", tr.time[i] - end),
                        format!("{:e}", tr.lambda[i]),
                    ];
                    if with_rate {
                        r.push(format!("{:e}", tr.dlambda_dt[i]));
                    }
                    r
                })
        })
    };
    put(
        "steady",
        csv_from_rows(
            &["value", "t", "t_from_end", "lambda"],
            window_rows(true, steady_window, false),
        )?,
    )?;
    put(
        "phase",
        csv_from_rows(
            &["value", "lambda", "dlambda_dt"],
            sims.iter().flat_map(|(o, s)| {
                let tr = &s.trajectory;
                let every = tr.time.len().div_ceil(10_000).max(1);
                let l = label(o);
                (0..tr.time.len()).step_by(every).map(move |i| {
                    vec![
                        l.clone(),
                        format!("{:e}", tr.lambda[i]),
                        format!("{:e}", tr.dlambda_dt[i]),
                    ]
                })
            }),
        )?,
    )?;
    if full_time {
        put(
            "time",
            csv_from_rows(
                &["value", "t", "lambda", "voltage"],
                sims.iter().flat_map(|(o, s)| {
                    let tr = &s.trajectory;
                    let l = label(o);
                    (0..tr.time.len()).map(move |i| {
                        vec![
                            l.clone(),
                            format!("{}", tr.time[i]),
                            format!("{:e}", tr.lambda[i]),
                            format!("{:e}", tr.voltage[i]),
                        ]
                    })
                }),
            )?,
        )?;
        put(
            "transient",
            csv_from_rows(
                &["value", "t", "t_from_end", "lambda", "dlambda_dt"],
                window_rows(false, TRANSIENT_WINDOW, true),
            )?,
        )?;
    }
    let resolved: Vec<Value> = cases
        .iter()
        .filter_map(|o| o.planned.case.as_ref().ok().map(case_json))
        .collect();
    let fixed = shared_facts(&resolved);
    Ok(GroupEntry {
        prefix: prefix.to_string(),
        group: group.to_string(),
        title: group_title(
            group,
            &cases.iter().map(|o| label(o)).collect::<Vec<_>>(),
            &fixed,
        ),
        time: full_time,
    })
}

/// Writes `figures/index.json`.
pub fn write_index(figures_dir: &Path, index: &FigureIndex) -> Result<()> {
    let mut t = serde_json::to_string_pretty(index)?;
    t.push('\n');
    write_atomic(&figures_dir.join("index.json"), t.as_bytes())
}

/// Rows of a long-format CSV grouped by its first column (in order of first
/// appearance), with the named numeric columns (empty cells → NaN).
type Long = Vec<(String, Vec<Vec<f64>>)>;

fn read_long(path: &Path, columns: &[&str]) -> Result<Long> {
    read_numeric(path, columns, true)
}

/// A plain CSV (one header row) as a vector of columns.
fn read_columns(path: &Path, columns: &[&str]) -> Result<Vec<Vec<f64>>> {
    Ok(read_numeric(path, columns, false)?
        .pop()
        .map(|(_, c)| c)
        .unwrap_or_else(|| vec![Vec::new(); columns.len()]))
}

/// The named numeric columns of a CSV, grouped by its first column when `grouped`
/// (else all rows in one group).
fn read_numeric(path: &Path, columns: &[&str], grouped: bool) -> Result<Long> {
    let mut r =
        csv::Reader::from_path(path).with_context(|| format!("cannot read {}", path.display()))?;
    let header = r.headers()?.clone();
    let idx: Vec<usize> = columns
        .iter()
        .map(|c| {
            header.iter().position(|h| h == *c).with_context(|| {
                format!(
                    "{}: no column '{c}' (was it written by deasim?)",
                    path.display()
                )
            })
        })
        .collect::<Result<_>>()?;
    let mut out: Long = Vec::new();
    for (line, rec) in r.records().enumerate() {
        let rec = rec.with_context(|| format!("{}: bad row {}", path.display(), line + 2))?;
        let label = if grouped {
            rec.get(0).unwrap_or("")
        } else {
            ""
        };
        let pos = match out.iter().position(|(l, _)| l == label) {
            Some(p) => p,
            None => {
                out.push((label.to_string(), vec![Vec::new(); columns.len()]));
                out.len() - 1
            }
        };
        for (k, &j) in idx.iter().enumerate() {
            let cell = rec.get(j).unwrap_or("");
            let v = if cell.is_empty() {
                f64::NAN
            } else {
                cell.parse::<f64>().with_context(|| {
                    format!(
                        "{}: row {}, column '{}': '{cell}' is not a number",
                        path.display(),
                        line + 2,
                        columns[k]
                    )
                })?
            };
            out[pos].1[k].push(v);
        }
    }
    Ok(out)
}

/// A JSON file written by a run.
fn read_json(path: &Path) -> Result<Value> {
    let t = deasim::input::read_text(path, deasim::input::MAX_INPUT_BYTES)
        .with_context(|| format!("cannot read {}", path.display()))?;
    serde_json::from_str(&t).with_context(|| format!("{} is not JSON", path.display()))
}

/// A title from the resolved case under `info["case"]`, without the `skip` facts.
fn facts_title(info: &Value, skip: &[&str]) -> String {
    info.get("case")
        .map(|c| {
            case_facts(c)
                .into_iter()
                .filter(|f| !skip.contains(&f.0))
                .map(|f| f.1)
                .collect::<Vec<_>>()
                .join(", ")
        })
        .unwrap_or_default()
}

fn series(label: &str, color: usize, x: Vec<f64>, y: Vec<f64>) -> Series {
    Series {
        label: label.to_string(),
        color,
        x,
        y,
    }
}

/// Upper end of a spectrum plot: a few times the highest dominant frequency.
fn spectrum_top(dominant: impl Iterator<Item = f64>, data_top: f64) -> f64 {
    let d = dominant.filter(|f| f.is_finite()).fold(0.0, f64::max);
    if d > 0.0 {
        (4.0 * d).clamp(50.0, data_top.max(50.0))
    } else {
        data_top
    }
}

// ---------------------------------------------------------------- one run

/// The figures of one `simulate` run in `dir`: `time`, `transient`, `steady`,
/// `phase` and `spectrum` (.svg and/or .png).
pub fn simulation_figures(dir: &Path, opts: &PlotOptions) -> Result<Vec<PathBuf>> {
    let tr = read_columns(
        &dir.join("trajectory.csv"),
        &["t", "lambda", "dlambda_dt", "voltage"],
    )?;
    let sp = read_columns(&dir.join("spectrum.csv"), &["frequency_hz", "amplitude"])?;
    let info = read_json(&dir.join("indicators.json"))?;
    let facts = facts_title(&info, &[]);
    let (t, lambda, rate, volt) = (&tr[0], &tr[1], &tr[2], &tr[3]);
    let end = t.last().copied().unwrap_or(0.0);
    let start = t.first().copied().unwrap_or(0.0);
    let lam = |c: usize| series("λ", c, t.clone(), lambda.clone());
    let volt_kv: Vec<f64> = volt.iter().map(|v| v / 1e3).collect();
    let mut files = Vec::new();
    let time = Lines {
        caption: format!("Time response over {} s", crate::plot::tick(end - start)),
        x_label: "t (s)".into(),
        y_label: "thickness stretch λ".into(),
        series: vec![lam(0)],
        secondary: opts.voltage_trace.then(|| {
            (
                "V0·w(t) (kV)".to_string(),
                series("voltage", 7, t.clone(), volt_kv),
            )
        }),
        ordered_x: true,
        ..Default::default()
    };
    files.extend(Figure::single(&facts, Panel::Lines(time)).save(&dir.join("time"), opts.format)?);
    let detail = |caption: String, from: f64, to: f64| Lines {
        caption,
        x_label: "t (s)".into(),
        y_label: "thickness stretch λ".into(),
        series: vec![lam(0)],
        x_range: Some((from, to)),
        ordered_x: true,
        ..Default::default()
    };
    let tw = TRANSIENT_WINDOW.min(end - start);
    files.extend(
        Figure::single(
            &facts,
            Panel::Lines(detail(
                format!("Early transient (first {} s)", crate::plot::tick(tw)),
                start,
                start + tw,
            )),
        )
        .save(&dir.join("transient"), opts.format)?,
    );
    let case = info.get("case");
    let drive = case
        .filter(|c| c.get("waveform").and_then(Value::as_str) != Some("dc"))
        .and_then(|c| c.get("frequency_hz"))
        .and_then(Value::as_f64);
    let dominant = info.get("dominant_frequency_hz").and_then(Value::as_f64);
    let sw = steady_window(opts.steady_window, response_period(dominant, drive)).min(end - start);
    files.extend(
        Figure::single(
            &facts,
            Panel::Lines(detail(
                format!("Steady-state detail (last {} s)", crate::plot::tick(sw)),
                end - sw,
                end,
            )),
        )
        .save(&dir.join("steady"), opts.format)?,
    );
    let phase = Lines {
        caption: "Phase portrait".into(),
        x_label: "λ".into(),
        y_label: "dλ/dt (1/s)".into(),
        series: vec![series("", 0, lambda.clone(), rate.clone())],
        ..Default::default()
    };
    files
        .extend(Figure::single(&facts, Panel::Lines(phase)).save(&dir.join("phase"), opts.format)?);
    let peaks: Vec<(f64, f64)> = info
        .get("spectrum_peaks")
        .and_then(Value::as_array)
        .map(|a| {
            a.iter()
                .filter_map(|p| {
                    Some((
                        p.get("frequency_hz")?.as_f64()?,
                        p.get("amplitude")?.as_f64()?,
                    ))
                })
                .take(4)
                .collect()
        })
        .unwrap_or_default();
    let top = spectrum_top(
        peaks.iter().map(|p| p.0),
        sp[0].last().copied().unwrap_or(1.0),
    );
    let spectrum = Lines {
        caption: "Amplitude spectrum of λ(t) (steady part)".into(),
        x_label: "frequency (Hz)".into(),
        y_label: "amplitude of λ".into(),
        series: vec![series("", 0, sp[0].clone(), sp[1].clone())],
        log_y: opts.log_spectrum,
        marks: peaks
            .iter()
            .map(|&(f, a)| Mark {
                x: f,
                y: a,
                text: format!(" {} Hz", crate::plot::tick(f)),
                color: 3,
            })
            .collect(),
        x_range: Some((0.0, top)),
        ordered_x: true,
        ..Default::default()
    };
    files.extend(
        Figure::single(&facts, Panel::Lines(spectrum)).save(&dir.join("spectrum"), opts.format)?,
    );
    Ok(files)
}

// ---------------------------------------------------------------- studies

/// The panels of one group: (a) spectrum, (b) indicators, (c) steady-state detail,
/// (d) phase portrait; with the full record, the paper's Fig. 2 order instead:
/// (a) 5 s response, (b) phase, (c) 0.2 s detail, (d) spectrum, (e–f) indicators.
fn group_panels(fig: &Path, g: &GroupEntry, opts: &PlotOptions) -> Result<Vec<Panel>> {
    let file = |name: &str| fig.join(format!("{}_{name}.csv", g.prefix));
    let mut cols = vec!["value"];
    cols.extend(INDICATORS.iter().map(|i| i.0));
    cols.push("dominant_frequency_hz");
    let ind = read_long(&file("indicators"), &cols[1..])?;
    let colors: BTreeMap<String, usize> = ind
        .iter()
        .enumerate()
        .map(|(i, (l, _))| (l.clone(), i))
        .collect();
    let color_of = |l: &str| colors.get(l).copied().unwrap_or(0);
    // One legend per figure: the indicator panel names every colour (the other
    // panels would cover their data with the same list).
    let legend = |l: &str| value_label(&g.group, l);
    let bars = Bars {
        caption: "Performance indicators".into(),
        categories: ind.iter().map(|(l, _)| legend(l)).collect(),
        indicators: INDICATORS
            .iter()
            .enumerate()
            .map(|(k, (_, name))| {
                (
                    name.to_string(),
                    ind.iter()
                        .map(|(_, c)| c[k].first().copied().filter(|v| v.is_finite()))
                        .collect(),
                )
            })
            .collect(),
    };
    let spec = read_long(&file("spectrum"), &["frequency_hz", "amplitude"])?;
    let data_top = spec
        .iter()
        .filter_map(|(_, c)| c[0].last().copied())
        .fold(0.0, f64::max);
    let top = spectrum_top(
        ind.iter().filter_map(|(_, c)| c[5].first().copied()),
        data_top,
    );
    let spectrum = Lines {
        caption: "Frequency spectrum".into(),
        x_label: "frequency (Hz)".into(),
        y_label: "amplitude of λ".into(),
        series: spec
            .iter()
            .map(|(l, c)| series("", color_of(l), c[0].clone(), c[1].clone()))
            .collect(),
        log_y: opts.log_spectrum,
        marks: spec
            .iter()
            .filter_map(|(l, c)| {
                let k = (1..c[1].len())
                    .filter(|&k| c[0][k] <= top)
                    .max_by(|&a, &b| c[1][a].total_cmp(&c[1][b]))?;
                Some(Mark {
                    x: c[0][k],
                    y: c[1][k],
                    text: format!(" {} Hz", crate::plot::tick(c[0][k])),
                    color: color_of(l),
                })
            })
            .collect(),
        x_range: Some((0.0, top.max(1e-9))),
        ordered_x: true,
        ..Default::default()
    };
    // One curve per value from the (x, y) columns of a long-format file.
    let overlay = |name: &str,
                   columns: [&str; 2],
                   caption: String,
                   labels: (&str, &str),
                   ordered_x: bool|
     -> Result<Lines> {
        let data = read_long(&file(name), &columns)?;
        Ok(Lines {
            caption,
            x_label: labels.0.into(),
            y_label: labels.1.into(),
            series: data
                .iter()
                .map(|(l, c)| series("", color_of(l), c[0].clone(), c[1].clone()))
                .collect(),
            ordered_x,
            ..Default::default()
        })
    };
    let mut steady = overlay(
        "steady",
        ["t_from_end", "lambda"],
        String::new(),
        ("t − t_end (s)", "λ"),
        true,
    )?;
    let window = steady
        .series
        .iter()
        .flat_map(|s| s.x.iter())
        .fold(0.0f64, |w, t| w.max(-t));
    steady.caption = format!("Steady-state detail (last {} s)", crate::plot::tick(window));
    let phase = overlay(
        "phase",
        ["lambda", "dlambda_dt"],
        "Phase diagram".into(),
        ("λ", "dλ/dt (1/s)"),
        false,
    )?;
    if !g.time {
        return Ok(vec![
            Panel::Lines(spectrum),
            Panel::Bars(bars),
            Panel::Lines(steady),
            Panel::Lines(phase),
        ]);
    }
    let time = overlay(
        "time",
        ["t", "lambda"],
        "Time-domain response".into(),
        ("t (s)", "λ"),
        true,
    )?;
    let transient = overlay(
        "transient",
        ["t", "lambda"],
        format!("Detail: first {TRANSIENT_WINDOW} s"),
        ("t (s)", "λ"),
        true,
    )?;
    Ok(vec![
        Panel::Lines(time),
        Panel::Lines(phase),
        Panel::Lines(transient),
        Panel::Lines(spectrum),
        Panel::Bars(bars),
    ])
}

/// A ranking CSV (`radar.csv`, `comprehensive.csv`, `ranking.csv`) as rows of
/// (group, value, normalised indicators, score).
struct Scored {
    group: String,
    value: String,
    norm: Vec<f64>,
    score: f64,
}

fn read_scored(path: &Path) -> Result<Vec<Scored>> {
    let mut r =
        csv::Reader::from_path(path).with_context(|| format!("cannot read {}", path.display()))?;
    let header = r.headers()?.clone();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .with_context(|| format!("{}: no column '{name}'", path.display()))
    };
    let (gi, vi, si) = (col("group")?, col("value")?, col("score")?);
    let ni: Vec<usize> = deasim::ranking::Indicator::ALL
        .iter()
        .map(|i| col(&format!("{}_norm", i.name())))
        .collect::<Result<_>>()?;
    let mut out = Vec::new();
    for (line, rec) in r.records().enumerate() {
        let rec = rec.with_context(|| format!("{}: bad row {}", path.display(), line + 2))?;
        let num = |j: usize| -> Result<f64> {
            rec.get(j)
                .unwrap_or("")
                .parse::<f64>()
                .with_context(|| format!("{}: row {}: not a number", path.display(), line + 2))
        };
        out.push(Scored {
            group: rec.get(gi).unwrap_or("").to_string(),
            value: rec.get(vi).unwrap_or("").to_string(),
            norm: ni.iter().map(|&j| num(j)).collect::<Result<_>>()?,
            score: num(si)?,
        });
    }
    Ok(out)
}

/// Radars per parameter, the ranking table, the comprehensive radar and the
/// parameter ranking of the study in `dir` (Figs. 10 and 11).
fn design_figures(dir: &Path, index: &FigureIndex, opts: &PlotOptions) -> Result<Vec<PathBuf>> {
    let fig = dir.join("figures");
    let mut files = Vec::new();
    let radar_path = dir.join("radar.csv");
    if !radar_path.exists() {
        return Ok(files);
    }
    let per_group = read_scored(&radar_path)?;
    let mut groups: Vec<String> = Vec::new();
    for s in &per_group {
        if !groups.contains(&s.group) {
            groups.push(s.group.clone());
        }
    }
    // Colours as in the group's other figures (order of its cases).
    let mut panels: Vec<Panel> = Vec::new();
    for (k, g) in groups.iter().enumerate() {
        let rows: Vec<&Scored> = per_group.iter().filter(|s| &s.group == g).collect();
        // A factorial group can hold thousands of cases: show its best few.
        let mut shown: Vec<usize> = (0..rows.len()).collect();
        let mut caption = format!("({}) {g}", panel_letter(k));
        if rows.len() > MAX_RADAR {
            shown.sort_by(|&a, &b| rows[b].score.total_cmp(&rows[a].score).then(a.cmp(&b)));
            shown.truncate(MAX_RADAR);
            caption = format!("{caption}: best {MAX_RADAR} of {}", rows.len());
        }
        panels.push(Panel::Radar(Radar {
            caption,
            axes: RADAR_AXES.iter().map(|s| s.to_string()).collect(),
            polygons: shown
                .iter()
                .enumerate()
                .map(|(pos, &i)| Polygon {
                    label: format!("{} ({:.2})", value_label(g, &rows[i].value), rows[i].score),
                    // The colours of the group's other figures (its case order).
                    color: if rows.len() > MAX_RADAR { pos } else { i },
                    values: rows[i].norm.clone(),
                })
                .collect(),
        }));
    }
    let ranking = read_scored(&dir.join("ranking.csv"))?;
    let table = Table {
        caption: format!(
            "({}) ranking of parameter values (top 10)",
            panel_letter(groups.len())
        ),
        header: ["rank", "parameter", "value", "score"]
            .iter()
            .chain(RADAR_AXES.iter())
            .map(|s| s.to_string())
            .collect(),
        rows: ranking
            .iter()
            .take(10)
            .enumerate()
            .map(|(i, s)| {
                let mut r = vec![
                    (i + 1).to_string(),
                    s.group.clone(),
                    s.value.clone(),
                    format!("{:.3}", s.score),
                ];
                r.extend(s.norm.iter().map(|v| format!("{v:.2}")));
                r
            })
            .collect(),
    };
    panels.push(Panel::Table(table));
    let name = if index.paper_numbers {
        "fig10_radar"
    } else {
        "radar"
    };
    let title = format!("Normalised performance per parameter — {}", index.study);
    let cols = if panels.len() > 4 { 4 } else { panels.len() };
    let mut f = Figure::grid(&title, panels, cols);
    f.panel_size = (620, 600);
    files.extend(f.save(&fig.join(name), opts.format)?);

    let comp = read_scored(&dir.join("comprehensive.csv"))?;
    let radar = Radar {
        caption: "Best value of each parameter".into(),
        axes: RADAR_AXES.iter().map(|s| s.to_string()).collect(),
        polygons: comp
            .iter()
            .enumerate()
            .map(|(i, s)| Polygon {
                label: match value_label(&s.group, &s.value) {
                    l if l == s.value => format!("{} = {}", s.group, s.value),
                    l => l,
                },
                color: i,
                values: s.norm.clone(),
            })
            .collect(),
    };
    let influence = read_influence(&dir.join("parameter_influence.csv"))?;
    let table = Table {
        caption: "Parameters ranked by influence".into(),
        header: ["rank", "parameter", "spread", "best value", "score"]
            .iter()
            .map(|s| s.to_string())
            .collect(),
        rows: influence,
    };
    let name = if index.paper_numbers {
        "fig11_comprehensive"
    } else {
        "comprehensive"
    };
    let mut f = Figure::grid(
        &format!("Comprehensive radar — {}", index.study),
        vec![Panel::Radar(radar), Panel::Table(table)],
        2,
    );
    f.panel_size = (720, 600);
    files.extend(f.save(&fig.join(name), opts.format)?);
    Ok(files)
}

fn read_influence(path: &Path) -> Result<Vec<Vec<String>>> {
    let mut r =
        csv::Reader::from_path(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut rows = Vec::new();
    for rec in r.records() {
        let rec = rec?;
        let cell = |j: usize| rec.get(j).unwrap_or("").to_string();
        let num = |j: usize| {
            rec.get(j)
                .and_then(|c| c.parse::<f64>().ok())
                .map_or(String::new(), |v| format!("{v:.3}"))
        };
        rows.push(vec![cell(0), cell(1), num(2), cell(3), num(4)]);
    }
    Ok(rows)
}

/// Radars and the comprehensive radar of a ranking folder (`deasim rank --plot`),
/// with a `figures/index.json` so that `deasim plot` redraws them.
pub fn ranking_figures(dir: &Path, name: &str, opts: &PlotOptions) -> Result<Vec<PathBuf>> {
    let index = FigureIndex {
        study: name.to_string(),
        ..Default::default()
    };
    let fig = dir.join("figures");
    std::fs::create_dir_all(&fig)?;
    write_index(&fig, &index)?;
    design_figures(dir, &index, opts)
}

/// The figures of a study folder (`figures/index.json` and the ranking files).
pub fn study_figures(dir: &Path, opts: &PlotOptions) -> Result<Vec<PathBuf>> {
    let fig = dir.join("figures");
    let index = read_index(&fig)?;
    let mut files = Vec::new();
    for g in &index.groups {
        let panels = group_panels(&fig, g, opts)?;
        let f = Figure::grid(&g.title, panels, 2);
        files.extend(f.save(&fig.join(&g.prefix), opts.format)?);
    }
    files.extend(design_figures(dir, &index, opts)?);
    let modulator = dir.join("modulator/influence_by_prestretch.csv");
    if modulator.is_file() {
        files.extend(modulator_figure(&modulator, &fig, &index, opts)?);
    }
    Ok(files)
}

/// Pre-stretch as a modulator: the influence (spread of score) of each parameter
/// against λp, from `modulator/influence_by_prestretch.csv`.
fn modulator_figure(
    csv_path: &Path,
    fig: &Path,
    index: &FigureIndex,
    opts: &PlotOptions,
) -> Result<Vec<PathBuf>> {
    let mut r = csv::Reader::from_path(csv_path)
        .with_context(|| format!("cannot read {}", csv_path.display()))?;
    let mut by_param: Vec<(String, Vec<f64>, Vec<f64>)> = Vec::new();
    for (line, rec) in r.records().enumerate() {
        let rec = rec.with_context(|| format!("{}: bad row {}", csv_path.display(), line + 2))?;
        let num = |j: usize| -> Result<f64> {
            rec.get(j)
                .unwrap_or("")
                .parse::<f64>()
                .with_context(|| format!("{}: row {}: not a number", csv_path.display(), line + 2))
        };
        let (lp, spread) = (num(0)?, num(2)?);
        let name = rec.get(1).unwrap_or("").to_string();
        match by_param.iter_mut().find(|p| p.0 == name) {
            Some(p) => {
                p.1.push(lp);
                p.2.push(spread);
            }
            None => by_param.push((name, vec![lp], vec![spread])),
        }
    }
    let lines = Lines {
        caption: "Influence of each parameter at each pre-stretch".into(),
        x_label: "pre-stretch λp".into(),
        y_label: "spread of its score".into(),
        series: by_param
            .into_iter()
            .enumerate()
            .map(|(i, (name, x, y))| series(&name, i, x, y))
            .collect(),
        ordered_x: true,
        ..Default::default()
    };
    // Not a figure of the paper (its Section 3.4 states the modulation in words).
    let name = "modulator_influence";
    Figure::single(
        &format!("Pre-stretch as a modulator — {}", index.study),
        Panel::Lines(lines),
    )
    .save(&fig.join(name), opts.format)
}

/// Checks that `value`, read from a file as the name of a file to write or read
/// next to it, is a plain file name: not empty, no `/`, `\\`, NUL, no `..` and not
/// absolute (an index.json prefix `/tmp/x` or `../x` would write outside the folder).
/// Refused as bad input (exit 2), naming `what` and the value.
pub fn plain_file_name(what: &str, value: &str) -> Result<()> {
    let bad = value.is_empty()
        || value.contains(['/', '\\', '\0'])
        || value.contains("..")
        || Path::new(value).is_absolute()
        || value.trim() != value
        || value.len() > 200;
    if bad {
        bail!(deasim::Error::invalid(
            what,
            &value.escape_debug().to_string(),
            "a plain file name (no '/', '\\', '..', NUL, absolute path, surrounding spaces or empty)"
        ));
    }
    Ok(())
}

/// Reads `figures/index.json`, refusing group prefixes that are not plain file names.
pub fn read_index(fig: &Path) -> Result<FigureIndex> {
    let p = fig.join("index.json");
    let t = deasim::input::read_text(&p, deasim::input::MAX_INPUT_BYTES).with_context(|| {
        format!(
            "cannot read {} (was the study run with --plot?)",
            p.display()
        )
    })?;
    let index: FigureIndex =
        serde_json::from_str(&t).with_context(|| format!("{}: not a figure index", p.display()))?;
    for g in &index.groups {
        plain_file_name("prefix", &g.prefix)
            .with_context(|| format!("{}: group '{}'", p.display(), g.group))?;
    }
    Ok(index)
}

/// `frequency_response.svg` (and/or .png) in `dir`, from frequency_response.csv and
/// .json: both sweeps against the drive frequency f, with fₙ/2 marked (the Maxwell
/// stress goes as V², so the film is forced at 2f).
pub fn frequency_response_figure(dir: &Path, format: Format) -> Result<Vec<PathBuf>> {
    let c = read_columns(
        &dir.join("frequency_response.csv"),
        &["drive_frequency_hz", "up_amplitude", "down_amplitude"],
    )?;
    let info = read_json(&dir.join("frequency_response.json"))?;
    let fnat = info
        .get("natural_frequency_hz")
        .and_then(Value::as_f64)
        .unwrap_or(f64::NAN);
    let finite = c[1].iter().chain(&c[2]).filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(*v), b.max(*v))
    });
    let mut series_list = vec![
        series("up-sweep", 0, c[0].clone(), c[1].clone()),
        series("down-sweep", 1, c[0].clone(), c[2].clone()),
    ];
    if fnat.is_finite() && lo <= hi {
        series_list.push(series(
            &format!("fn/2 = {:.1} Hz (linearised)", fnat / 2.0),
            7,
            vec![fnat / 2.0, fnat / 2.0],
            vec![lo, hi],
        ));
    }
    let x_range = match (c[0].first(), c[0].last()) {
        (Some(a), Some(b)) if b > a => Some((*a, *b)),
        _ => None,
    };
    let lines = Lines {
        caption: "Steady amplitude against drive frequency".into(),
        x_label: "drive frequency f (Hz); response at 2f".into(),
        y_label: "steady amplitude As".into(),
        series: series_list,
        x_range,
        ordered_x: true,
        ..Default::default()
    };
    let title = facts_title(&info, &["frequency"]);
    Figure::single(&title, Panel::Lines(lines)).save(&dir.join("frequency_response"), format)
}

/// The static curve of `deasim statics --curve FILE.csv` as FILE.svg (and/or .png):
/// thickness stretch against V0, stable and unstable branches told apart, each
/// change of stability (pull-in, snap-through) marked with its voltage.
pub fn statics_figure(curve: &Path, title: &str, format: Format) -> Result<Vec<PathBuf>> {
    let mut r = csv::Reader::from_path(curve)
        .with_context(|| format!("cannot read {}", curve.display()))?;
    let mut pts: Vec<(f64, f64, bool)> = Vec::new();
    for (line, rec) in r.records().enumerate() {
        let rec = rec.with_context(|| format!("{}: bad row {}", curve.display(), line + 2))?;
        let num = |j: usize| -> Result<f64> {
            rec.get(j)
                .unwrap_or("")
                .parse::<f64>()
                .with_context(|| format!("{}: row {}: not a number", curve.display(), line + 2))
        };
        pts.push((num(3)? / 1e3, num(0)?, rec.get(4) == Some("true")));
    }
    // Contiguous runs of one stability, each a curve.
    let mut curves: Vec<Series> = Vec::new();
    let mut marks = Vec::new();
    let (mut seen_stable, mut seen_unstable) = (false, false);
    let mut start = 0;
    for i in 1..=pts.len() {
        if i == pts.len() || pts[i].2 != pts[start].2 {
            let stable = pts[start].2;
            let label = match (stable, seen_stable, seen_unstable) {
                (true, false, _) => "stable",
                (false, _, false) => "unstable",
                _ => "",
            };
            seen_stable |= stable;
            seen_unstable |= !stable;
            // Overlap one point so the branches join.
            let end = (i + 1).min(pts.len());
            curves.push(series(
                label,
                if stable { 0 } else { 3 },
                pts[start..end].iter().map(|p| p.0).collect(),
                pts[start..end].iter().map(|p| p.1).collect(),
            ));
            if i < pts.len() {
                marks.push(Mark {
                    x: pts[i].0,
                    y: pts[i].1,
                    text: format!(" {} kV", crate::plot::tick(pts[i].0)),
                    color: 3,
                });
            }
            start = i;
        }
    }
    let vmax = pts.iter().map(|p| p.0).fold(0.0, f64::max);
    let lines = Lines {
        caption: "Static voltage–stretch curve (inertia dropped)".into(),
        // Room on the right for the label of the pull-in point.
        x_range: (vmax > 0.0).then_some((0.0, 1.15 * vmax)),
        x_label: "V0 (kV, one-eighth model; 2·V0 across the film)".into(),
        y_label: "thickness stretch λ".into(),
        series: curves,
        marks,
        ..Default::default()
    };
    Figure::single(title, Panel::Lines(lines)).save(&curve.with_extension(""), format)
}

/// What kind of result folder `dir` is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ResultKind {
    /// A `simulate` output.
    Simulation,
    /// A study (or one preload mode of `reproduce`) with figure data.
    Study,
    /// A `reproduce` output (both preload modes).
    Reproduce,
    /// A `frequency-response` output.
    FrequencyResponse,
}

/// Recognises a result folder by its files.
pub fn result_kind(dir: &Path) -> Result<ResultKind> {
    if dir.join("trajectory.csv").is_file() {
        Ok(ResultKind::Simulation)
    } else if dir.join("frequency_response.csv").is_file() {
        Ok(ResultKind::FrequencyResponse)
    } else if dir.join("figures/index.json").is_file() {
        Ok(ResultKind::Study)
    } else if crate::reproduce_cmd::MODES
        .iter()
        .all(|m| dir.join(m).join("figures/index.json").is_file())
    {
        Ok(ResultKind::Reproduce)
    } else if !dir.is_dir() {
        bail!(deasim::Error::invalid(
            "plot",
            &dir.display().to_string(),
            "no such folder"
        ))
    } else {
        bail!(deasim::Error::invalid(
            "plot",
            &dir.display().to_string(),
            "not a deasim result: expected trajectory.csv (simulate), frequency_response.csv (frequency-response), figures/index.json (study --plot) or dead-load/ and released/ (reproduce)"
        ))
    }
}

/// `deasim plot DIR`: redraws every figure of a result folder.
pub fn plot_dir(dir: &Path, opts: &PlotOptions) -> Result<Vec<PathBuf>> {
    match result_kind(dir)? {
        ResultKind::Simulation => simulation_figures(dir, opts),
        ResultKind::Study => study_figures(dir, opts),
        ResultKind::FrequencyResponse => frequency_response_figure(dir, opts.format),
        ResultKind::Reproduce => {
            let mut files = Vec::new();
            for m in crate::reproduce_cmd::MODES {
                files.extend(study_figures(&dir.join(m), opts)?);
            }
            Ok(files)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn temp(name: &str, bytes: &[u8]) -> PathBuf {
        let p = std::env::temp_dir().join(format!("deasim-fig-{}-{name}", std::process::id()));
        std::fs::write(&p, bytes).unwrap();
        p
    }

    #[test]
    fn long_files_group_by_value_in_order_of_appearance() {
        let p = temp("long.csv", b"value,t,lambda\nb,0,1\na,0,2\nb,1,3\na,1,\n");
        let l = read_long(&p, &["t", "lambda"]).unwrap();
        assert_eq!(l.len(), 2);
        assert_eq!(l[0].0, "b");
        assert_eq!(l[0].1[1], vec![1.0, 3.0]);
        assert!(l[1].1[1][1].is_nan(), "empty cell");
        let c = read_columns(&p, &["lambda"]).unwrap();
        assert_eq!(c[0].len(), 4);
    }

    #[test]
    fn bad_cells_and_missing_columns_name_the_file_and_row() {
        let p = temp("bad.csv", b"value,t,lambda\nb,0,1\nb,x,2\n");
        let e = format!("{:#}", read_long(&p, &["t", "lambda"]).unwrap_err());
        assert!(
            e.contains("row 3") && e.contains("'x' is not a number"),
            "{e}"
        );
        let e = format!("{:#}", read_long(&p, &["frequency_hz"]).unwrap_err());
        assert!(e.contains("no column 'frequency_hz'"), "{e}");
    }

    #[test]
    fn shared_facts_keep_only_what_is_fixed() {
        let a = serde_json::json!({"material": {"name": "VHB4910"}, "prestretch": 1.6, "length_m": 0.04, "waveform": "sine", "preload": "dead-load"});
        let mut b = a.clone();
        b["length_m"] = serde_json::json!(0.01);
        let t = shared_facts(&[a, b]);
        assert!(t.contains("VHB4910") && t.contains("λp = 1.6"), "{t}");
        assert!(!t.contains("L0"), "{t}");
    }

    #[test]
    fn prefixes_must_be_plain_file_names() {
        for ok in [
            "fig3_length",
            "factorial",
            "prestretch (Fig. 2 pair)",
            "a.b",
        ] {
            assert!(plain_file_name("prefix", ok).is_ok(), "{ok}");
        }
        for bad in [
            "", "/tmp/x", "../x", "..", "a/b", "a\\b", "x\0y", " x", "C:\\x",
        ] {
            let e = plain_file_name("prefix", bad).unwrap_err();
            assert!(e.downcast_ref::<deasim::Error>().is_some(), "{bad}: exit 2");
            let m = e.to_string();
            assert!(
                m.contains("prefix") && m.contains(&bad.escape_debug().to_string()),
                "{m}"
            );
        }
    }

    #[test]
    fn legends_name_the_parameter() {
        assert_eq!(value_label("prestretch", "1.2"), "λp = 1.2");
        assert_eq!(value_label("prestretch (Fig. 2 pair)", "1"), "λp = 1");
        assert_eq!(value_label("length", "5mm"), "L0 = 5 mm");
        assert_eq!(value_label("thickness", "0.2mm"), "H0 = 0.2 mm");
        assert_eq!(value_label("voltage", "10kV"), "V0 = 10 kV");
        assert_eq!(value_label("material", "VHB4910"), "material = VHB4910");
        assert_eq!(
            value_label("factorial", "voltage=2kV frequency=5Hz"),
            "V0 = 2 kV, f = 5 Hz"
        );
        assert_eq!(value_label("cases", "case 3"), "case 3");
    }

    #[test]
    fn group_titles_say_what_varies() {
        let labels = vec![
            "voltage=2kV frequency=5Hz".to_string(),
            "voltage=5kV frequency=5Hz".into(),
        ];
        assert_eq!(
            group_title("factorial", &labels, "VHB4910"),
            "Factorial over voltage × frequency — VHB4910"
        );
        assert_eq!(
            group_title("length", &["5mm".into()], ""),
            "Effect of length L0"
        );
        assert!(!group_title("factorial", &labels, "").contains("Effect of factorial"));
    }

    #[test]
    fn the_steady_window_holds_two_slowest_periods() {
        // Fig. 9, dead load: 20 ms asked, 10 Hz drive, responses at 20 Hz (50 ms).
        let periods = [Some(20.0), Some(20.0), None].map(|d| response_period(d, Some(10.0)));
        let w = steady_window(0.02, periods.into_iter().flatten());
        assert_eq!(w, 2.0 * 0.1, "{w}: no dominant peak → the drive period");
        let w = steady_window(0.02, [0.05, 0.05]);
        assert_eq!(w, 0.1);
        // A released film ringing at 274 Hz under a 10 Hz drive keeps the 20 ms asked.
        let w = steady_window(0.02, response_period(Some(274.2), Some(10.0)));
        assert_eq!(w, 0.02);
        assert_eq!(steady_window(0.5, [0.1]), 0.5, "a longer request stands");
        assert_eq!(steady_window(0.02, [f64::INFINITY, f64::NAN]), 0.02);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]
        #[test]
        fn figure_readers_never_panic(body in prop::collection::vec(any::<u8>(), 0..300)) {
            let p = temp("fuzz.csv", &body);
            let _ = read_long(&p, &["t", "lambda"]);
            let _ = read_columns(&p, &["t"]);
            let _ = read_scored(&p);
            let _ = read_influence(&p);
        }
    }
}
