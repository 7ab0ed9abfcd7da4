//! The figure of `deasim optimize --plot`, drawn from its folder
//! ([`deasim_study::optimize_files`]): `figures/pareto`.
//!
//! - Two objectives: every evaluation with its objectives known (feasible ones grey,
//!   infeasible ones cyan), and the Pareto front (`pareto.csv`) highlighted and
//!   joined in order of the first objective; axes in the objectives' natural sign
//!   and units.
//! - Three or more: the front in parallel coordinates, each objective scaled to
//!   [0, 1] over the front (0 its smallest, 1 its largest value).
//! - One: the objective of every evaluation against its case id, the best marked.

use super::read::read_json;
use crate::error::io;
use crate::plot::{Figure, Format, Lines, Panel, Series, Style};
use crate::Result;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The file stem of the figure, under `figures/`.
pub const PARETO_FIGURE: &str = "pareto";

/// An objective's axis label: `As, maximised`, `Mp (%), minimised`.
fn label(name: &str, sense: &str) -> String {
    let (unit, symbol) = deasim::design::optimize::indicator(name).unwrap_or(("—", name));
    let unit = if unit == "—" {
        String::new()
    } else {
        format!(" ({unit})")
    };
    let sense = if sense == "max" {
        "maximised"
    } else {
        "minimised"
    };
    // The symbol alone keeps the label within a panel's height (the column name is
    // in pareto.csv).
    let _ = name;
    format!("{symbol}{unit}, {sense}")
}

/// The named columns of a CSV file as numbers (NaN for empty or text cells), and
/// the text of column `text` when given.
fn columns(
    path: &Path,
    names: &[String],
    text: Option<&str>,
) -> Result<(Vec<Vec<f64>>, Vec<String>)> {
    let bad = |e: csv::Error| crate::Error::Csv {
        path: path.to_path_buf(),
        source: e,
    };
    let mut r = csv::Reader::from_path(path).map_err(bad)?;
    let header = r.headers().map_err(bad)?.clone();
    let find = |n: &str| {
        header
            .iter()
            .position(|h| h == n)
            .ok_or_else(|| crate::Error::MissingColumn {
                path: path.to_path_buf(),
                column: n.to_string(),
            })
    };
    let at: Vec<usize> = names.iter().map(|n| find(n)).collect::<Result<_>>()?;
    let t = text.map(find).transpose()?;
    let mut cols = vec![Vec::new(); names.len()];
    let mut texts = Vec::new();
    for row in r.records() {
        let row = row.map_err(bad)?;
        for (c, &i) in cols.iter_mut().zip(&at) {
            c.push(row.get(i).and_then(|s| s.parse().ok()).unwrap_or(f64::NAN));
        }
        if let Some(i) = t {
            texts.push(row.get(i).unwrap_or_default().to_string());
        }
    }
    Ok((cols, texts))
}

/// A number in four significant digits, for a label.
fn short(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if (1e-3..1e5).contains(&x.abs()) {
        format!("{}", (x * 1e4).round() / 1e4)
    } else {
        format!("{x:.3e}")
    }
}

fn markers(label: &str, color: usize, x: Vec<f64>, y: Vec<f64>) -> Series {
    Series {
        label: label.into(),
        color,
        x,
        y,
        style: Style::Markers,
    }
}

/// Draws `figures/pareto` of the optimisation in `dir` (see the module
/// documentation).
pub fn pareto_figure(dir: &Path, format: Format) -> Result<Vec<PathBuf>> {
    let info = read_json(&dir.join("optimize.json"))?;
    let objectives: Vec<(String, String)> = info
        .get("objectives")
        .and_then(Value::as_array)
        .map(|a| {
            a.iter()
                .map(|o| {
                    let s = |k: &str| o.get(k).and_then(Value::as_str).unwrap_or("").to_string();
                    (s("name"), s("sense"))
                })
                .collect()
        })
        .unwrap_or_default();
    let names: Vec<String> = objectives.iter().map(|o| o.0.clone()).collect();
    let (all, feasible) = columns(&dir.join("evaluations.csv"), &names, Some("feasible"))?;
    let (front, _) = columns(&dir.join("pareto.csv"), &names, None)?;
    let name = info.get("name").and_then(Value::as_str).unwrap_or("");
    let evaluations = all.first().map_or(0, Vec::len);
    let n = front.first().map_or(0, Vec::len);
    let title = format!(
        "optimize '{name}': {n} Pareto-optimal design{} of {evaluations} evaluations",
        if n == 1 { "" } else { "s" }
    );
    let lines = match objectives.len() {
        0 => Lines::default(),
        1 => {
            let x: Vec<f64> = (0..evaluations).map(|i| i as f64).collect();
            Lines {
                caption: "Objective of every evaluation".into(),
                x_label: "evaluation (case id = generation × population + design)".into(),
                y_label: label(&objectives[0].0, &objectives[0].1),
                series: vec![markers("evaluations", 7, x, all[0].clone())],
                ..Default::default()
            }
        }
        2 => {
            let pick = |want: bool| -> (Vec<f64>, Vec<f64>) {
                (0..evaluations)
                    .filter(|&i| (feasible[i] == "true") == want)
                    .filter(|&i| all[0][i].is_finite() && all[1][i].is_finite())
                    .map(|i| (all[0][i], all[1][i]))
                    .unzip()
            };
            let (fx, fy) = pick(true);
            let (ix, iy) = pick(false);
            let mut order: Vec<usize> = (0..front[0].len()).collect();
            order.sort_by(|&a, &b| front[0][a].total_cmp(&front[0][b]));
            let px: Vec<f64> = order.iter().map(|&i| front[0][i]).collect();
            let py: Vec<f64> = order.iter().map(|&i| front[1][i]).collect();
            let mut series = Vec::new();
            if !ix.is_empty() {
                series.push(markers(&format!("infeasible ({})", ix.len()), 9, ix, iy));
            }
            series.push(markers(&format!("feasible ({})", fx.len()), 7, fx, fy));
            series.push(Series {
                label: format!("Pareto front ({})", px.len()),
                color: 3,
                x: px.clone(),
                y: py.clone(),
                style: Style::Solid,
            });
            series.push(markers("", 3, px.clone(), py.clone()));
            // The front zoomed: its box with a margin, and the evaluations inside.
            let span = |v: &[f64]| {
                let (lo, hi) = v
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                        (a.min(*x), b.max(*x))
                    });
                let m = if hi > lo {
                    0.15 * (hi - lo)
                } else {
                    0.01 * lo.abs().max(1e-12)
                };
                (lo - m, hi + m)
            };
            let ((x0, x1), (y0, y1)) = (span(&px), span(&py));
            let inside = |x: f64, y: f64| (x0..=x1).contains(&x) && (y0..=y1).contains(&y);
            let mut zoom: Vec<Series> = series
                .iter()
                .map(|s| {
                    let (x, y): (Vec<f64>, Vec<f64>) =
                        s.x.iter()
                            .zip(&s.y)
                            .filter(|(x, y)| {
                                s.style != Style::Markers || s.color == 3 || inside(**x, **y)
                            })
                            .map(|(x, y)| (*x, *y))
                            .unzip();
                    Series { x, y, ..s.clone() }
                })
                .filter(|s| !s.x.is_empty())
                .collect();
            for s in &mut zoom {
                if s.color != 3 {
                    s.label = format!("{} in view", s.label.split(' ').next().unwrap_or(""));
                }
            }
            let whole = Lines {
                caption: "Every evaluation and the Pareto front".into(),
                x_label: label(&objectives[0].0, &objectives[0].1),
                y_label: label(&objectives[1].0, &objectives[1].1),
                series,
                ..Default::default()
            };
            let zoomed = Lines {
                caption: "The front, zoomed to its range".into(),
                x_range: Some((x0, x1)),
                series: zoom,
                ..whole.clone()
            };
            let figures = dir.join("figures");
            std::fs::create_dir_all(&figures).map_err(io("cannot create", &figures))?;
            if px.len() < 2 {
                // A front of one design has no range to zoom to: the legend names it.
                let mut whole = whole;
                let symbol = |k: usize| {
                    deasim::design::optimize::indicator(&objectives[k].0)
                        .map_or(objectives[k].0.clone(), |u| u.1.to_string())
                };
                if let (Some(&x), Some(&y)) = (px.first(), py.first()) {
                    for s in whole
                        .series
                        .iter_mut()
                        .filter(|s| s.color == 3 && !s.label.is_empty())
                    {
                        s.label = format!(
                            "Pareto-optimal: {} {}, {} {}",
                            symbol(0),
                            short(x),
                            symbol(1),
                            short(y)
                        );
                    }
                }
                whole.caption = "Every evaluation: one design dominates all".into();
                let mut f = Figure::single(&title, Panel::Lines(whole));
                f.panel_size = (900, 640);
                return f.save(&figures.join(PARETO_FIGURE), format);
            }
            let mut f = Figure::grid(&title, vec![Panel::Lines(whole), Panel::Lines(zoomed)], 2);
            f.panel_size = (760, 560);
            return f.save(&figures.join(PARETO_FIGURE), format);
        }
        m => {
            let scaled: Vec<Vec<f64>> = front
                .iter()
                .map(|c| {
                    let (lo, hi) = c
                        .iter()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                            (a.min(*v), b.max(*v))
                        });
                    c.iter()
                        .map(|v| if hi > lo { (v - lo) / (hi - lo) } else { 0.5 })
                        .collect()
                })
                .collect();
            let series = (0..front[0].len())
                .map(|d| Series {
                    label: String::new(),
                    color: d % 10,
                    x: (0..m).map(|k| k as f64).collect(),
                    y: scaled.iter().map(|c| c[d]).collect(),
                    style: Style::Solid,
                })
                .collect();
            let axes: Vec<String> = objectives
                .iter()
                .enumerate()
                .map(|(k, (n, s))| {
                    let symbol = deasim::design::optimize::indicator(n).map_or(n.as_str(), |u| u.1);
                    format!("{k}: {symbol} ({s})")
                })
                .collect();
            Lines {
                caption: "The Pareto front in parallel coordinates".into(),
                x_label: format!("objective  {}", axes.join(", ")),
                y_label: "scaled over the front (0: smallest, 1: largest)".into(),
                series,
                x_range: Some((0.0, (m - 1) as f64)),
                ..Default::default()
            }
        }
    };
    let figures = dir.join("figures");
    std::fs::create_dir_all(&figures).map_err(io("cannot create", &figures))?;
    Figure::single(&title, Panel::Lines(lines)).save(&figures.join(PARETO_FIGURE), format)
}
