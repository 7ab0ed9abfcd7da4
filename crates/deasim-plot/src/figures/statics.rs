//! The static voltage–stretch curve of `deasim statics --curve FILE.csv`, drawn from
//! that file (thickness stretch λ, voltage V0 of the one-eighth model and whether
//! the point is stable): λ against V0 in kV, the stable and unstable branches told
//! apart and each change of stability (pull-in, snap-through) marked.

use super::read::read_static_curve;
use super::series;
use crate::plot::{Figure, Format, Lines, Mark, Panel, Series};
use crate::Result;
use std::path::{Path, PathBuf};

/// The static curve of `deasim statics --curve FILE.csv` as FILE.svg (and/or .png):
/// thickness stretch against V0, stable and unstable branches told apart, each
/// change of stability (pull-in, snap-through) marked with its voltage.
pub fn statics_figure(curve: &Path, title: &str, format: Format) -> Result<Vec<PathBuf>> {
    // (V0 in kV, λ, stable)
    let pts: Vec<(f64, f64, bool)> = read_static_curve(curve)?
        .into_iter()
        .map(|p| (p.voltage_v / 1e3, p.lambda, p.stable == "true"))
        .collect();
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
