//! Sensitivity indices as horizontal bars: one row per factor (named at the left, so
//! long names never overlap), one bar per kind of index (S1, ST) with its 95 %
//! interval as a whisker.

use super::{color, err, font, pt_size, tick, TICK_PT};
use crate::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// One kind of index (S1, ST) over the factors.
#[derive(Debug, Clone, Default)]
pub struct IndexKind {
    /// Legend label.
    pub label: String,
    /// Palette index of its colour.
    pub color: usize,
    /// (value, 95 % half-width) per factor; a NaN value is not drawn.
    pub values: Vec<(f64, f64)>,
}

/// Indices of one output: factors × kinds of index.
#[derive(Debug, Clone, Default)]
pub struct Indices {
    /// Caption of the panel (the output).
    pub caption: String,
    /// x-axis label.
    pub x_label: String,
    /// Factor names, top to bottom.
    pub factors: Vec<String>,
    /// The kinds of index, drawn top to bottom within a factor's row.
    pub kinds: Vec<IndexKind>,
    /// Text drawn in the panel when nothing is defined (e.g. "no variance").
    pub note: Option<String>,
    /// The index axis, when the panels of a figure share one (default: this panel's
    /// values and whiskers, within [−1, 2], always covering [0, 1]).
    pub x_range: Option<(f64, f64)>,
}

impl Indices {
    pub(super) fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let (pw, ph) = area.dim_in_pixel();
        let tick_size = pt_size(TICK_PT, pw);
        let label_size = pt_size(9.0, pw);
        // The legend on a strip of its own under the caption: it never covers a bar.
        let caption_h = pt_size(9.5, pw) * 3 / 2 + 8;
        let (head, area) = area.split_vertically(caption_h + label_size * 3 / 2 + 6);
        let head_style = font(pt_size(9.5, pw))
            .into_text_style(&head)
            .pos(Pos::new(HPos::Center, VPos::Top));
        head.draw(&Text::new(
            self.caption.clone(),
            ((pw / 2) as i32, 6),
            head_style,
        ))
        .map_err(err)?;
        let swatch = (label_size * 2 / 3) as i32;
        let widths: Vec<f64> = self
            .kinds
            .iter()
            .map(|k| super::text::width(&k.label, f64::from(label_size)) + f64::from(swatch) + 26.0)
            .collect();
        let mut x = (f64::from(pw) - widths.iter().sum::<f64>()).max(0.0) as i32 / 2;
        let y = caption_h as i32 + (label_size / 2) as i32;
        for (kind, w) in self.kinds.iter().zip(&widths) {
            let (label, c) = (&kind.label, &kind.color);
            head.draw(&Rectangle::new(
                [(x, y - swatch / 2), (x + swatch, y + swatch / 2)],
                color(*c).filled(),
            ))
            .map_err(err)?;
            let style = font(label_size)
                .into_text_style(&head)
                .pos(Pos::new(HPos::Left, VPos::Center));
            head.draw(&Text::new(label.clone(), (x + swatch + 6, y), style))
                .map_err(err)?;
            x += *w as i32;
        }
        let _ = ph;
        let values = self
            .kinds
            .iter()
            .flat_map(|k| k.values.iter())
            .filter(|(v, _)| v.is_finite());
        // Indices live in [0, 1]; estimates stray outside by their error, so the axis
        // spans [min(0, lo), max(1, hi)] with the whiskers.
        let (lo, hi) = values.fold((0.0f64, 1.0f64), |(lo, hi), (v, c)| {
            let c = if c.is_finite() { *c } else { 0.0 };
            (lo.min(v - c), hi.max(v + c))
        });
        let (lo, hi) = self.x_range.unwrap_or((lo.max(-1.0), hi.min(2.0)));
        let pad = 0.04 * (hi - lo);
        let m = self.factors.len().max(1);
        let name_w = self
            .factors
            .iter()
            .map(|f| super::text::width(f, f64::from(tick_size)))
            .fold(0.0, f64::max);
        let mut chart = ChartBuilder::on(&area)
            .margin(8)
            .margin_right(18)
            .x_label_area_size(label_size * 2 + 10)
            .y_label_area_size((name_w + 14.0) as u32)
            .build_cartesian_2d((lo - pad)..(hi + pad), -0.5..(m as f64 - 0.5))
            .map_err(err)?;
        let names = self.factors.clone();
        chart
            .configure_mesh()
            .disable_y_mesh()
            .x_labels(6)
            .x_label_formatter(&|v| tick(*v))
            .y_labels(m)
            .y_label_formatter(&|v| {
                let i = v.round();
                if (v - i).abs() < 1e-6 && i >= 0.0 {
                    // Top to bottom: factor 0 at the top.
                    names.get(m - 1 - i as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .x_desc(&self.x_label)
            .axis_desc_style(font(label_size))
            .label_style(font(tick_size))
            .light_line_style(RGBColor(240, 240, 240))
            .bold_line_style(RGBColor(220, 220, 220))
            .draw()
            .map_err(err)?;
        let k = self.kinds.len().max(1) as f64;
        let band = 0.8 / k;
        for (j, kind) in self.kinds.iter().enumerate() {
            let c = &kind.color;
            for (i, (v, conf)) in kind.values.iter().enumerate() {
                if !v.is_finite() {
                    continue;
                }
                let row = (m - 1 - i) as f64;
                // The first kind on top within the row.
                let top = row + 0.4 - j as f64 * band;
                let bottom = top - band * 0.9;
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(0.0, bottom), (*v, top)],
                        color(*c).filled(),
                    )))
                    .map_err(err)?;
                if conf.is_finite() && *conf > 0.0 {
                    let y = 0.5 * (top + bottom);
                    let (a, b) = ((v - conf).max(lo - pad), (v + conf).min(hi + pad));
                    let cap = 0.3 * band;
                    let style = ShapeStyle::from(&BLACK).stroke_width(2);
                    for seg in [
                        [(a, y), (b, y)],
                        [(a, y - cap), (a, y + cap)],
                        [(b, y - cap), (b, y + cap)],
                    ] {
                        chart
                            .draw_series(std::iter::once(PathElement::new(seg.to_vec(), style)))
                            .map_err(err)?;
                    }
                }
            }
        }
        // Zero line.
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(0.0, -0.5), (0.0, m as f64 - 0.5)],
                ShapeStyle::from(&RGBColor(90, 90, 90)).stroke_width(1),
            )))
            .map_err(err)?;
        if let Some(note) = &self.note {
            let style = font(label_size)
                .color(&RGBColor(100, 100, 100))
                .pos(Pos::new(HPos::Center, VPos::Center));
            chart
                .draw_series(std::iter::once(Text::new(
                    note.clone(),
                    (0.5 * (lo + hi), 0.5 * (m as f64 - 1.0)),
                    style,
                )))
                .map_err(err)?;
        }
        Ok(())
    }
}
