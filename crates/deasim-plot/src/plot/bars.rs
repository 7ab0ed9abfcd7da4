//! Indicator bars (Figs. 2e–f, 3b–9b): one small bar chart per indicator, one bar
//! per parameter value, coloured as that value's curves.

use super::{color, err, font, pt_size, tick, TICK_PT};
use crate::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Bars of several indicators over the same categories.
#[derive(Debug, Clone, Default)]
pub struct Bars {
    /// Caption of the panel.
    pub caption: String,
    /// Category labels (parameter values), in colour order.
    pub categories: Vec<String>,
    /// (indicator name with unit, value per category; `None`: undefined).
    pub indicators: Vec<(String, Vec<Option<f64>>)>,
}

impl Bars {
    pub(super) fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let pw = area.dim_in_pixel().0;
        let body = area
            .titled(&self.caption, font(pt_size(9.5, pw)).color(&BLACK))
            .map_err(err)?;
        // Two rows of three cells: the indicators, then the legend in the last cell,
        // so that every chart is wide enough for tick labels at 9 pt and every
        // category is named, however many.
        let n = self.indicators.len().max(1);
        let rows = (n + 1).div_ceil(3);
        let cells = body.split_evenly((rows, 3));
        let k = self.categories.len().max(1);
        let tick_size = pt_size(TICK_PT, pw);
        for ((name, values), cell) in self.indicators.iter().zip(&cells) {
            let finite: Vec<f64> = values.iter().flatten().copied().collect();
            let lo = finite.iter().copied().fold(0.0, f64::min);
            let hi = finite.iter().copied().fold(0.0, f64::max);
            let (lo, hi) = if hi > lo {
                (
                    lo - 0.05 * (hi - lo).abs() * f64::from(lo < 0.0),
                    hi + 0.12 * (hi - lo),
                )
            } else {
                (0.0, 1.0)
            };
            let tick_w = (0..=4)
                .map(|j| {
                    let v = lo + (hi - lo) * f64::from(j) / 4.0;
                    super::text::width(&tick(v), f64::from(tick_size))
                })
                .fold(0.0, f64::max);
            let mut chart = ChartBuilder::on(cell)
                .caption(name, font(pt_size(9.5, pw)))
                .margin(6)
                .margin_top(6 + tick_size / 2)
                .x_label_area_size(4)
                .y_label_area_size((tick_w + 12.0) as u32)
                .build_cartesian_2d(-0.5..(k as f64 - 0.5), lo..hi)
                .map_err(err)?;
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(0)
                .y_labels(4)
                .y_label_formatter(&|v| tick(*v))
                .label_style(font(tick_size))
                .light_line_style(RGBColor(240, 240, 240))
                .bold_line_style(RGBColor(220, 220, 220))
                .draw()
                .map_err(err)?;
            for (i, v) in values.iter().enumerate() {
                let x = i as f64;
                match v {
                    Some(v) => {
                        chart
                            .draw_series(std::iter::once(Rectangle::new(
                                [(x - 0.35, 0.0), (x + 0.35, *v)],
                                color(i).filled(),
                            )))
                            .map_err(err)?;
                    }
                    None => {
                        // Undefined (e.g. Ts of a run that never settles): centred mark.
                        let style = font(pt_size(7.0, pw))
                            .color(&RGBColor(120, 120, 120))
                            .transform(FontTransform::Rotate270)
                            .pos(Pos::new(HPos::Left, VPos::Center));
                        chart
                            .draw_series(std::iter::once(Text::new(
                                "n/a",
                                (x, lo + 0.02 * (hi - lo)),
                                style,
                            )))
                            .map_err(err)?;
                    }
                }
            }
        }
        if let Some(cell) = cells.get(n) {
            self.legend(cell, pt_size(9.0, pw))?;
        }
        Ok(())
    }

    /// Colour swatches naming the categories, one per line (in columns if many),
    /// shrunk to fit the cell.
    fn legend<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, size: u32) -> Result<()> {
        let (w, h) = area.dim_in_pixel();
        let n = self.categories.len().max(1);
        let mut size = size;
        loop {
            let line = f64::from(size) / 1.24 * 1.35;
            let per_col = ((f64::from(h) - 16.0) / line).floor().max(1.0) as usize;
            let cols = n.div_ceil(per_col);
            let widest = self
                .categories
                .iter()
                .map(|c| super::text::width(c, f64::from(size)))
                .fold(0.0, f64::max)
                + 26.0;
            if (widest * cols as f64 <= f64::from(w) - 12.0) || size <= 12 {
                for (i, c) in self.categories.iter().enumerate() {
                    let x = 12 + ((i / per_col) as f64 * widest) as i32;
                    let y = 16 + ((i % per_col) as f64 * line) as i32;
                    let s = (line * 0.5) as i32;
                    area.draw(&Rectangle::new(
                        [(x, y - s / 2), (x + s, y + s / 2)],
                        color(i).filled(),
                    ))
                    .map_err(err)?;
                    let style = font(size)
                        .into_text_style(area)
                        .pos(Pos::new(HPos::Left, VPos::Center));
                    area.draw(&Text::new(c.clone(), (x + s + 6, y), style))
                        .map_err(err)?;
                }
                return Ok(());
            }
            size -= 1;
        }
    }
}
