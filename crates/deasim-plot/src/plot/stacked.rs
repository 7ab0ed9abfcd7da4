//! Horizontal stacked bars of shares (each bar sums to 1): the rank distribution of
//! each parameter value over the weight draws of an acceptability analysis, one bar
//! per value, one segment per rank, a legend naming the segments below the chart.

use super::{err, font, pt_size, tick, TICK_PT};
use crate::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Bars of shares, one per category, drawn top to bottom in order.
#[derive(Debug, Clone, Default)]
pub struct Stacked {
    /// Caption of the panel.
    pub caption: String,
    /// Label of each bar (top to bottom).
    pub categories: Vec<String>,
    /// Per bar, the share of each segment (in `segments` order; sums to 1).
    pub shares: Vec<Vec<f64>>,
    /// Names of the segments, for the legend (`rank 1`, `rank 2`, …).
    pub segments: Vec<String>,
    /// Label of the share axis.
    pub x_label: String,
    /// Length of the colour scale the segments take their colours from (0: as many
    /// as segments), so that panels with fewer segments colour rank r as the others.
    pub scale: usize,
}

/// Colour of segment `i` of `n`: a sequential scale (viridis) from dark (the first,
/// rank 1) to light, so that the order of the ranks reads from the colours alone.
pub fn sequential(i: usize, n: usize) -> RGBColor {
    const V: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if n > 1 {
        i as f64 / (n - 1) as f64
    } else {
        0.0
    };
    let x = t * (V.len() - 1) as f64;
    let k = (x.floor() as usize).min(V.len() - 2);
    let f = x - k as f64;
    let mix = |a: f64, b: f64| (a + (b - a) * f).round() as u8;
    let (a, b) = (V[k], V[k + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

impl Stacked {
    pub(super) fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let pw = area.dim_in_pixel().0;
        let body = area
            .titled(&self.caption, font(pt_size(9.5, pw)).color(&BLACK))
            .map_err(err)?;
        let (w, h) = body.dim_in_pixel();
        let n = self.segments.len().max(1);
        let scale = self.scale.max(n);
        let k = self.categories.len().max(1);
        let tick_size = pt_size(TICK_PT, pw);
        let label_size = pt_size(9.0, pw);
        // Legend below: swatch and name, in as many columns as fit the width.
        let legend_size = label_size;
        let widest = self
            .segments
            .iter()
            .map(|s| super::text::width(s, f64::from(legend_size)))
            .fold(0.0, f64::max)
            + f64::from(legend_size)
            + 18.0;
        let legend_cols = ((f64::from(w) - 16.0) / widest)
            .floor()
            .clamp(1.0, n as f64) as usize;
        let legend_rows = n.div_ceil(legend_cols) as i32;
        let line = (f64::from(legend_size) / 1.24 * 1.45).round() as i32;
        let legend_h = legend_rows * line + 10;
        let (chart_area, legend_area) = body.split_vertically((h as i32 - legend_h).max(60));
        let label_w = self
            .categories
            .iter()
            .map(|c| super::text::width(c, f64::from(label_size)))
            .fold(0.0, f64::max);
        let mut chart = ChartBuilder::on(&chart_area)
            .margin(8)
            .margin_right(18)
            .x_label_area_size(tick_size * 2 + 10)
            .y_label_area_size((label_w + 14.0) as u32)
            .build_cartesian_2d(0.0..1.0, -0.5..(k as f64 - 0.5))
            .map_err(err)?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .y_labels(0)
            .x_labels(5)
            .x_label_formatter(&|v| tick(*v))
            .x_desc(&self.x_label)
            .axis_desc_style(font(super::fit(
                &self.x_label,
                label_size,
                f64::from(w) - label_w - 40.0,
            )))
            .label_style(font(tick_size))
            .light_line_style(RGBColor(240, 240, 240))
            .bold_line_style(RGBColor(220, 220, 220))
            .draw()
            .map_err(err)?;
        // Bar i at y = k − 1 − i: the first category on top.
        let y_of = |i: usize| (k - 1 - i) as f64;
        for (i, shares) in self.shares.iter().enumerate() {
            let y = y_of(i);
            let mut x0 = 0.0;
            for (j, s) in shares.iter().enumerate() {
                if *s <= 0.0 {
                    continue;
                }
                let x1 = (x0 + s).min(1.0);
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x0, y - 0.36), (x1, y + 0.36)],
                        sequential(j, scale).filled(),
                    )))
                    .map_err(err)?;
                x0 = x1;
            }
        }
        // Category labels, right-aligned left of the axis (drawn on the panel: the
        // chart clips to its plotting area).
        let base = chart_area.get_base_pixel();
        let style = font(label_size)
            .into_text_style(&chart_area)
            .pos(Pos::new(HPos::Right, VPos::Center));
        for (i, c) in self.categories.iter().enumerate() {
            let (px, py) = chart.backend_coord(&(0.0, y_of(i)));
            chart_area
                .draw(&Text::new(
                    c.clone(),
                    (px - base.0 - 6, py - base.1),
                    style.clone(),
                ))
                .map_err(err)?;
        }
        let (lw, _) = legend_area.dim_in_pixel();
        let col_w = (f64::from(lw) - 16.0) / legend_cols as f64;
        let s = (f64::from(legend_size) / 1.24 * 0.8) as i32;
        let text = font(legend_size)
            .into_text_style(&legend_area)
            .pos(Pos::new(HPos::Left, VPos::Center));
        for (j, name) in self.segments.iter().enumerate() {
            let x = 12 + ((j % legend_cols) as f64 * col_w) as i32;
            let y = 4 + (j / legend_cols) as i32 * line + line / 2;
            legend_area
                .draw(&Rectangle::new(
                    [(x, y - s / 2), (x + s, y + s / 2)],
                    sequential(j, scale).filled(),
                ))
                .map_err(err)?;
            legend_area
                .draw(&Text::new(name.clone(), (x + s + 6, y), text.clone()))
                .map_err(err)?;
        }
        Ok(())
    }
}
