//! The figures of a study folder (`study --plot`, each preload mode of `reproduce`,
//! `rank --plot`):
//! - per parameter group, the paper's panel set (Figs. 2–9) from the long-format
//!   files `figures/PREFIX_{indicators,spectrum,steady,phase[,time,transient]}.csv`
//!   listed in `figures/index.json`: spectrum, indicator bars, steady-state detail,
//!   phase portrait (with the full record, the 5 s response and the early transient);
//! - the radar of each parameter's values and the ranking table (Fig. 10) from
//!   `radar.csv` and `ranking.csv`; the comprehensive radar of each parameter's best
//!   value and the parameters ranked by influence (Fig. 11) from `comprehensive.csv`
//!   and `parameter_influence.csv`;
//! - the pre-stretch modulator (the influence of each parameter at each λp; not a
//!   figure of the paper) from `modulator/influence_by_prestretch.csv`.
//!
//! A parameter value has one colour in every panel of its group's figure (its case
//! order in the study).

use super::read::{read_influence, read_long, read_modulator, read_scored, Scored};
use super::{series, spectrum_top, PlotOptions};
use crate::error::io;
use crate::plot::{Bars, Figure, Lines, Mark, Panel, Polygon, Radar, Table};
use crate::Result;
use deasim_study::figure_data::{
    read_index, value_label, write_index, FigureIndex, GroupEntry, INDICATORS, TRANSIENT_WINDOW,
};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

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

/// Radar axis names, in the order of the ranking files' `*_norm` columns.
const RADAR_AXES: [&str; 5] = ["As", "Mp", "Ts", "λmax", "λmin"];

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
    let num = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.3}"));
    let influence = read_influence(&dir.join("parameter_influence.csv"))?
        .into_iter()
        .map(|i| {
            vec![
                i.rank,
                i.parameter,
                num(i.spread),
                i.best_value,
                num(i.comprehensive_score),
            ]
        })
        .collect();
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

/// Radars and the comprehensive radar of a ranking folder (`deasim rank --plot`),
/// and the rank distribution over drawn weights if it has `rank_acceptability.csv`,
/// with a `figures/index.json` so that `deasim plot` redraws them.
pub fn ranking_figures(dir: &Path, name: &str, opts: &PlotOptions) -> Result<Vec<PathBuf>> {
    let index = FigureIndex {
        study: name.to_string(),
        ..Default::default()
    };
    let fig = dir.join("figures");
    std::fs::create_dir_all(&fig).map_err(io("cannot create", &fig))?;
    write_index(&fig, &index)?;
    let mut files = design_figures(dir, &index, opts)?;
    // The acceptability analysis, if `rank` ran one.
    files.extend(super::acceptability_figure(dir, name, opts)?);
    Ok(files)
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
    // `deasim plot` on a `rank` folder with an acceptability analysis.
    files.extend(super::acceptability_figure(dir, &index.study, opts)?);
    let modulator = dir.join("modulator/influence_by_prestretch.csv");
    if modulator.is_file() {
        files.extend(modulator_figure(&modulator, &fig, &index, opts)?);
    }
    // The regime map of a factorial study over two keys (its data written with the
    // figure data, `deasim_study::regime_files::write_study_regime_map`).
    if fig.join("regime_map.json").is_file() {
        files.extend(super::regime_map_figure(&fig, opts.format)?);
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
    let mut by_param: Vec<(String, Vec<f64>, Vec<f64>)> = Vec::new();
    for row in read_modulator(csv_path)? {
        match by_param.iter_mut().find(|p| p.0 == row.parameter) {
            Some(p) => {
                p.1.push(row.prestretch);
                p.2.push(row.spread);
            }
            None => by_param.push((row.parameter, vec![row.prestretch], vec![row.spread])),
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
