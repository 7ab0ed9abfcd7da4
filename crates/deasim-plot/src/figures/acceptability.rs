//! The rank distribution of each parameter value over unknown weights
//! (`figures/acceptability.svg`, `deasim rank --weight-samples N --plot`), from
//! `rank_acceptability.csv` and `acceptability.json`: one panel per parameter, one
//! bar per value, stacked by rank (rank 1 darkest), the value's probability of
//! ranking first in its label.

use super::read::{read_json, read_rank_shares};
use super::PlotOptions;
use crate::plot::{Figure, Panel, Stacked};
use crate::Result;
use deasim_study::figure_data::value_label;
use std::path::{Path, PathBuf};

/// Most bars in one panel: a larger group shows the values most often first.
pub const MAX_BARS: usize = 12;

/// Most ranks named one by one: past them, the remaining ranks are one segment.
pub const MAX_RANKS: usize = 6;

/// A value and its shares by rank (rank 1 first).
type ValueRanks = (String, Vec<f64>);

/// Draws `figures/acceptability.{svg,png}` of the acceptability files in `dir` (the
/// title names `name`); nothing if `dir` has no `rank_acceptability.csv`.
pub fn acceptability_figure(dir: &Path, name: &str, opts: &PlotOptions) -> Result<Vec<PathBuf>> {
    let csv_path = dir.join("rank_acceptability.csv");
    if !csv_path.is_file() {
        return Ok(Vec::new());
    }
    let shares = read_rank_shares(&csv_path)?;
    let info = read_json(&dir.join("acceptability.json")).ok();
    // Per group (order of first appearance), per value (file order), the shares by rank.
    let mut groups: Vec<(String, Vec<ValueRanks>)> = Vec::new();
    for r in shares.iter().filter(|r| r.scope == "parameter") {
        let g = match groups.iter().position(|g| g.0 == r.group) {
            Some(i) => i,
            None => {
                groups.push((r.group.clone(), Vec::new()));
                groups.len() - 1
            }
        };
        let values = &mut groups[g].1;
        let v = match values.iter().position(|v| v.0 == r.value) {
            Some(i) => i,
            None => {
                values.push((r.value.clone(), Vec::new()));
                values.len() - 1
            }
        };
        let by_rank = &mut values[v].1;
        if by_rank.len() < r.rank {
            by_rank.resize(r.rank, 0.0);
        }
        by_rank[r.rank - 1] = r.acceptability;
    }
    let letter = |k: usize| {
        if k < 26 {
            char::from(b'a' + k as u8).to_string()
        } else {
            (k + 1).to_string()
        }
    };
    let mut panels = Vec::new();
    for (k, (group, values)) in groups.iter().enumerate() {
        let m = values.iter().map(|v| v.1.len()).max().unwrap_or(1);
        // Ranks 1 … MAX_RANKS − 1 one by one, the rest as one segment.
        let named = if m > MAX_RANKS { MAX_RANKS - 1 } else { m };
        let mut segments: Vec<String> = (1..=named).map(|r| format!("rank {r}")).collect();
        if named < m {
            segments.push(format!("rank {}–{m}", named + 1));
        }
        let mut order: Vec<usize> = (0..values.len()).collect();
        let mut caption = format!("({}) {group}", letter(k));
        if values.len() > MAX_BARS {
            let first = |i: usize| values[i].1.first().copied().unwrap_or(0.0);
            order.sort_by(|&a, &b| first(b).total_cmp(&first(a)).then(a.cmp(&b)));
            order.truncate(MAX_BARS);
            caption = format!(
                "{caption}: the {MAX_BARS} of {} most often first",
                values.len()
            );
        }
        panels.push(Panel::Stacked(Stacked {
            caption,
            categories: order
                .iter()
                .map(|&i| {
                    let (v, b) = &values[i];
                    let p = b.first().copied().unwrap_or(0.0);
                    // A share that is not zero is not written as one.
                    let p = if p > 0.0 && p < 0.005 {
                        "<0.01".to_string()
                    } else {
                        format!("{p:.2}")
                    };
                    format!("{} ({p})", value_label(group, v))
                })
                .collect(),
            shares: order
                .iter()
                .map(|&i| {
                    let b = &values[i].1;
                    let mut s: Vec<f64> = b.iter().take(named).copied().collect();
                    if named < m {
                        s.push(b.iter().skip(named).sum());
                    }
                    s
                })
                .collect(),
            segments,
            x_label: "share of weight draws".into(),
            scale: 0,
        }));
    }
    if panels.is_empty() {
        return Ok(Vec::new());
    }
    // One colour per rank across the panels.
    let scale = panels
        .iter()
        .map(|p| match p {
            Panel::Stacked(s) => s.segments.len(),
            _ => 0,
        })
        .max()
        .unwrap_or(1);
    for p in &mut panels {
        if let Panel::Stacked(s) = p {
            s.scale = scale;
        }
    }
    let samples = info
        .as_ref()
        .and_then(|j| j.get("samples"))
        .and_then(|v| v.as_u64());
    let noise = info
        .as_ref()
        .and_then(|j| j.get("indicator_noise"))
        .and_then(|v| v.as_f64());
    // Bounds other than [0, 1] on any indicator's weight, as `As 0.1–0.5`.
    let bounds: Vec<String> = info
        .as_ref()
        .and_then(|j| j.get("indicators"))
        .and_then(|v| v.as_array())
        .map(|a| {
            a.iter()
                .filter_map(|i| {
                    let lo = i.get("lo")?.as_f64()?;
                    let hi = i.get("hi")?.as_f64()?;
                    let name = i.get("indicator")?.as_str()?;
                    (lo > 0.0 || hi < 1.0).then(|| format!("{name} {lo}–{hi}"))
                })
                .collect()
        })
        .unwrap_or_default();
    let drawn = if bounds.is_empty() {
        "uniformly drawn weights".to_string()
    } else {
        format!("weights drawn uniformly within {}", bounds.join(", "))
    };
    let how = match (samples, noise) {
        (Some(n), Some(s)) => format!("{n} weight draws, indicator noise σ = {s}; "),
        (Some(n), None) => format!("{n} weight draws; "),
        _ => String::new(),
    };
    let bars = groups
        .iter()
        .map(|g| g.1.len().min(MAX_BARS))
        .max()
        .unwrap_or(1);
    let cols = if panels.len() > 1 { 2 } else { 1 };
    let mut f = Figure::grid(
        &format!("Rank of each value over {drawn} ({how}in brackets: P(first)) — {name}"),
        panels,
        cols,
    );
    f.panel_size = (620, 150 + 40 * bars as u32);
    f.save(&dir.join("figures/acceptability"), opts.format)
}
