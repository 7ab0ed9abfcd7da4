//! Indicator bars (Figs. 2e–f, 3b–9b): one small bar chart per indicator, one bar
//! per parameter value, coloured as that value's curves.

use super::{color, err, font, tick};
use anyhow::Result;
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
        let body = area
            .titled(&self.caption, font(17).color(&BLACK))
            .map_err(err)?;
        let h = body.dim_in_pixel().1;
        let (charts, legend) = body.split_vertically(h.saturating_sub(30));
        self.legend(&legend)?;
        let n = self.indicators.len().max(1);
        let cells = charts.split_evenly((1, n));
        let k = self.categories.len().max(1);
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
            let mut chart = ChartBuilder::on(cell)
                .caption(name, font(14))
                .margin(6)
                .x_label_area_size(8)
                .y_label_area_size(52)
                .build_cartesian_2d(-0.5..(k as f64 - 0.5), lo..hi)
                .map_err(err)?;
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(0)
                .y_labels(6)
                .y_label_formatter(&|v| tick(*v))
                .label_style(font(11))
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
                        let style = font(10)
                            .color(&RGBColor(120, 120, 120))
                            .pos(Pos::new(HPos::Center, VPos::Bottom));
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
        Ok(())
    }

    /// One row of colour swatches naming the categories (instead of crowded ticks).
    fn legend<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let mut x = 16i32;
        for (i, c) in self.categories.iter().enumerate() {
            area.draw(&Rectangle::new([(x, 9), (x + 14, 21)], color(i).filled()))
                .map_err(err)?;
            let style = font(13)
                .into_text_style(area)
                .pos(Pos::new(HPos::Left, VPos::Center));
            area.draw(&Text::new(c.clone(), (x + 18, 15), style))
                .map_err(err)?;
            x += 30 + 8 * c.chars().count() as i32;
        }
        Ok(())
    }
}
