//! Figure data: what a study writes under `figures/` for its figures to be drawn
//! later (by `deasim-plot`, from the folder alone): long-format CSVs per group of
//! overlaid cases (`{prefix}_indicators.csv`, `_spectrum.csv`, `_steady.csv`,
//! `_phase.csv`, and with the full record `_time.csv`, `_transient.csv`), and
//! `figures/index.json` ([`FigureIndex`]) naming the groups with their titles.
//!
//! Titles and legends name parameters by the paper's symbols (λp, L0, H0, V0, f, ζ).

use crate::cases::{design_rows, CaseRecord};
use crate::error::{io, Error, Result};
use crate::folder::write_atomic;
use crate::ranking_files::write_ranking;
use crate::records::case_json;
use deasim::design::ranking::DesignSettings;
use deasim::design::study::{CaseOutcome, PlannedCase, Study};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::path::Path;

/// Length of the early-transient detail, s (the paper's Fig. 2c).
pub const TRANSIENT_WINDOW: f64 = 0.2;

/// Groups with more cases than this get no overlaid trace figures (unreadable).
pub const MAX_OVERLAY: usize = 10;

/// The five indicators as (CSV column, axis name with unit).
pub const INDICATORS: [(&str, &str); 5] = [
    ("steady_amplitude", "As"),
    ("overshoot_percent", "Mp (%)"),
    ("settling_time", "Ts (s)"),
    ("lambda_max", "λmax"),
    ("lambda_min", "λmin"),
];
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
    let si = deasim::base::units::format_si;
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
        v.push(("length", deasim::base::units::both_views("length", x)));
    }
    if let Some(x) = num("thickness_m") {
        v.push(("thickness", deasim::base::units::both_views("thickness", x)));
    }
    if let Some(x) = num("voltage_v") {
        v.push(("voltage", deasim::base::units::both_views("voltage", x)));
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
        "film_length" => "film side",
        "film_thickness" => "film thickness",
        "film_voltage" => "film voltage",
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

/// The period of a case's dominant response, 1/f_dom, or the drive period when the
/// spectrum has no dominant peak (`None` for DC without one).
pub fn response_period(dominant_hz: Option<f64>, drive_hz: Option<f64>) -> Option<f64> {
    dominant_hz
        .filter(|f| *f > 0.0)
        .or(drive_hz.filter(|f| *f > 0.0))
        .map(|f| 1.0 / f)
}

/// The steady-state detail window: the requested length, or two periods of the
/// slowest response among the cases if that is longer. `periods` are the periods
/// 1/f_dom of each case's dominant response (see [`response_period`]): what the
/// reader sees — a released film rings at hundreds of Hz under a 10 Hz drive, and two
/// drive periods of that ring would be a solid band.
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
    let bad = |e| Error::encode("a CSV file", e);
    w.write_record(header).map_err(bad)?;
    for r in rows {
        w.write_record(&r).map_err(bad)?;
    }
    w.into_inner()
        .map_err(|e| Error::encode("a CSV file", e.into_error()))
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
    std::fs::create_dir_all(dir).map_err(io("cannot create", dir))?;
    let label = |o: &CaseOutcome| o.planned.label.clone();
    let sims: Vec<(&CaseOutcome, &deasim::run::simulate::Simulation)> = cases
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
    let mut t =
        serde_json::to_string_pretty(index).map_err(|e| Error::encode("figures/index.json", e))?;
    t.push('\n');
    write_atomic(&figures_dir.join("index.json"), t.as_bytes())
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
        return Err(Error::Input(deasim::Error::invalid(
            what,
            &value.escape_debug().to_string(),
            "a plain file name (no '/', '\\', '..', NUL, absolute path, surrounding spaces or empty)"
        )));
    }
    Ok(())
}

/// Reads `figures/index.json`, refusing group prefixes that are not plain file names.
pub fn read_index(fig: &Path) -> Result<FigureIndex> {
    let p = fig.join("index.json");
    let t =
        deasim::base::input::read_text(&p, deasim::base::input::MAX_INPUT_BYTES).map_err(|e| {
            Error::from(e).context(format!(
                "cannot read {} (was the study run with --plot?)",
                p.display()
            ))
        })?;
    let index: FigureIndex =
        serde_json::from_str(&t).map_err(|e| Error::malformed(&p, "not a figure index", e))?;
    for g in &index.groups {
        plain_file_name("prefix", &g.prefix)
            .map_err(|e| e.context(format!("{}: group '{}'", p.display(), g.group)))?;
    }
    Ok(index)
}

/// The cases whose trajectories a study keeps in memory: all with
/// `save_trajectories`; with `plot`, those of the main space in groups of at most
/// [`MAX_OVERLAY`] cases (the ones drawn).
pub fn figure_cases(
    plan: &[PlannedCase],
    save_trajectories: bool,
    plot: bool,
) -> impl Fn(&PlannedCase) -> bool + Sync {
    // Group sizes once: `keep` runs for every case, and a factorial has thousands.
    let mut sizes: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
    for p in plan {
        *sizes.entry(p.group.clone()).or_default() += 1;
    }
    move |p: &PlannedCase| {
        save_trajectories
            || (plot
                && p.modulator.is_none()
                && sizes.get(&p.group).copied().unwrap_or(0) <= MAX_OVERLAY)
    }
}

/// What a study run with `--plot` writes besides its cases, before anything is drawn:
/// the ranking files ([`crate::ranking_files::write_ranking`]) and the figure data of
/// every group of at most [`MAX_OVERLAY`] cases of the main space (traces of the cases
/// in `outcomes`, which must hold those groups' kept cases, see [`figure_cases`]), and
/// `figures/index.json`. The figures are then drawn from the folder alone
/// (`deasim_plot::figures::study_figures`). Returns the index.
pub fn write_study_figure_data(
    dir: &Path,
    study: &Study,
    outcomes: &[CaseOutcome],
    records: &[CaseRecord],
    settings: &DesignSettings,
    steady_window: f64,
) -> Result<FigureIndex> {
    let ranking = deasim::design::ranking::rank(&design_rows(records, None), settings)?;
    write_ranking(dir, &ranking)?;
    let fig = dir.join("figures");
    let mut index = FigureIndex {
        study: study.name.clone(),
        paper_numbers: false,
        groups: Vec::new(),
        baseline: case_json(&study.baseline_case()?),
    };
    let mut groups: Vec<&str> = Vec::new();
    for o in outcomes.iter().filter(|o| o.planned.modulator.is_none()) {
        if !groups.contains(&o.planned.group.as_str()) {
            groups.push(&o.planned.group);
        }
    }
    for g in groups {
        let cases: Vec<&deasim::design::study::CaseOutcome> =
            outcomes.iter().filter(|o| o.planned.group == g).collect();
        // The group's size in the study, not in this run (a resumed run holds fewer).
        if records.iter().filter(|r| r.group == g).count() > MAX_OVERLAY {
            continue;
        }
        let prefix: String = g
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '-' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        index.groups.push(write_group_data(
            &fig,
            &prefix,
            g,
            &cases,
            false,
            steady_window,
        )?);
    }
    std::fs::create_dir_all(&fig).map_err(io("cannot create", &fig))?;
    write_index(&fig, &index)?;
    Ok(index)
}

#[cfg(test)]
mod tests {
    use super::*;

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
            assert!(e.is_bad_input(), "{bad}: exit 2");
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
}
