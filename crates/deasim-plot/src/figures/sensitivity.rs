//! The figure of a global sensitivity study (`[vary] mode = "sobol"` or `"morris"`),
//! drawn from its `sensitivity.csv` ([`deasim_study::sensitivity_files`]):
//! `figures/sensitivity`, one panel per output —
//! - Sobol': the first-order S1 and total ST index of each factor as bars with their
//!   95 % bootstrap intervals (ST − S1 is the share of the variance the factor
//!   explains through interactions);
//! - Morris: each factor in the μ*–σ plane (μ*, mean |elementary effect|: its
//!   importance; σ, their spread: non-linearity or interactions), with the line
//!   σ = μ* (above it, the effects change sign or size strongly across the range).

use super::read::{read_sensitivity, SensitivityRow};
use crate::error::io;
use crate::plot::{Figure, IndexKind, Indices, Lines, Panel, Series, Style};
use crate::Result;
use std::path::{Path, PathBuf};

/// The file stem of the figure, under `figures/`.
pub const SENSITIVITY_FIGURE: &str = "sensitivity";

/// How an output is named on the figure: its symbol and unit.
fn output_title(name: &str) -> &str {
    match name {
        "steady_amplitude" => "steady amplitude As",
        "overshoot_percent" => "overshoot Mp (%)",
        "settling_time" => "settling time Ts (s)",
        "lambda_max" => "largest stretch λmax",
        "lambda_min" => "smallest stretch λmin",
        "dominant_frequency_hz" => "dominant frequency (Hz)",
        "natural_frequency_hz" => "natural frequency (Hz)",
        "score" => "design score S",
        other => other,
    }
}

/// The outputs of the rows, in file order, each with its rows.
fn by_output(rows: Vec<SensitivityRow>) -> Vec<(String, Vec<SensitivityRow>)> {
    let mut out: Vec<(String, Vec<SensitivityRow>)> = Vec::new();
    for r in rows {
        match out.iter_mut().find(|o| o.0 == r.indicator) {
            Some(o) => o.1.push(r),
            None => out.push((r.indicator.clone(), vec![r])),
        }
    }
    out
}

/// Draws `figures/sensitivity` of the study in `dir` from its `sensitivity.csv`.
pub fn sensitivity_figure(
    dir: &Path,
    title: &str,
    format: crate::plot::Format,
) -> Result<Vec<PathBuf>> {
    let (sobol, rows) = read_sensitivity(&dir.join("sensitivity.csv"))?;
    let nan = |x: Option<f64>| x.unwrap_or(f64::NAN);
    // One index axis for every panel, so that bars compare across outputs: [0, 1]
    // widened to the estimates and their whiskers, within [−1, 2].
    let (lo, hi) = rows
        .iter()
        .flat_map(|r| [(r.s1, r.s1_conf), (r.st, r.st_conf)])
        .filter_map(|(v, c)| v.map(|v| (v, c.filter(|c| c.is_finite()).unwrap_or(0.0))))
        .fold((0.0f64, 1.0f64), |(lo, hi), (v, c)| {
            (lo.min(v - c), hi.max(v + c))
        });
    let shared = Some((lo.max(-1.0), hi.min(2.0)));
    let panels: Vec<Panel> = by_output(rows)
        .into_iter()
        .map(|(name, rows)| {
            // What the panel rests on, when a missing output left part of the design out.
            let used = rows
                .iter()
                .filter_map(|r| r.samples_used.or(r.effects_used))
                .min();
            let of = rows
                .iter()
                .filter_map(|r| r.samples.or(r.trajectories))
                .max();
            let caption = match (used, of) {
                (Some(u), Some(n)) if u < n => format!(
                    "{} — on {u} of {n} {}",
                    output_title(&name),
                    if sobol { "samples" } else { "effects" }
                ),
                _ => output_title(&name).to_string(),
            };
            if sobol {
                let undefined = rows.iter().all(|r| r.st.is_none() && r.s1.is_none());
                Panel::Indices(Indices {
                    caption,
                    x_label: "Sobol' index".into(),
                    factors: rows.iter().map(|r| r.parameter.clone()).collect(),
                    kinds: vec![
                        IndexKind {
                            label: "S1 first order".into(),
                            color: 0,
                            values: rows.iter().map(|r| (nan(r.s1), nan(r.s1_conf))).collect(),
                        },
                        IndexKind {
                            label: "ST total".into(),
                            color: 3,
                            values: rows.iter().map(|r| (nan(r.st), nan(r.st_conf))).collect(),
                        },
                    ],
                    note: undefined.then(|| "no variance over the runs".to_string()),
                    x_range: shared,
                })
            } else {
                let top = rows
                    .iter()
                    .flat_map(|r| [nan(r.mu_star), nan(r.sigma)])
                    .filter(|x| x.is_finite())
                    .fold(0.0, f64::max);
                let mut series: Vec<Series> = rows
                    .iter()
                    .enumerate()
                    .map(|(i, r)| Series {
                        label: r.parameter.clone(),
                        color: i,
                        x: vec![nan(r.mu_star)],
                        y: vec![nan(r.sigma)],
                        style: Style::Markers,
                    })
                    .collect();
                if top > 0.0 {
                    series.push(Series {
                        label: "σ = μ*".into(),
                        color: 7,
                        x: vec![0.0, 1.05 * top],
                        y: vec![0.0, 1.05 * top],
                        style: Style::Dashed,
                    });
                }
                Panel::Lines(Lines {
                    caption: if top > 0.0 {
                        caption
                    } else {
                        format!("{caption} — no variance over the runs")
                    },
                    x_label: "μ*, mean |elementary effect|".into(),
                    y_label: "σ of the effects".into(),
                    series,
                    x_range: (top > 0.0).then_some((0.0, 1.08 * top)),
                    ..Default::default()
                })
            }
        })
        .collect();
    let fig = dir.join("figures");
    std::fs::create_dir_all(&fig).map_err(io("cannot create", &fig))?;
    let method = if sobol {
        "Sobol' indices with 95 % bootstrap intervals"
    } else {
        "Morris screening: importance μ* and spread σ of the elementary effects"
    };
    Figure::grid(&format!("{method} — {title}"), panels, 2)
        .save(&fig.join(SENSITIVITY_FIGURE), format)
}
