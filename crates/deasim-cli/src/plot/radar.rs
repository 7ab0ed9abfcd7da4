//! Radar charts (Figs. 10a–g, 11), drawn from plotters' primitives: for m axes at
//! angles θ_j = π/2 − 2πj/m, a normalised value r ∈ [0, 1] sits at
//! (cx + R r cos θ_j, cy − R r sin θ_j); rings mark r = 0.2, 0.4, …, 1.

use super::{color, err, font};
use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// One polygon of a radar chart.
#[derive(Debug, Clone)]
pub struct Polygon {
    /// Legend label.
    pub label: String,
    /// Palette index of its colour.
    pub color: usize,
    /// One value in [0, 1] per axis (clamped when drawn).
    pub values: Vec<f64>,
}

/// A radar chart.
#[derive(Debug, Clone, Default)]
pub struct Radar {
    /// Caption of the panel.
    pub caption: String,
    /// Axis names.
    pub axes: Vec<String>,
    /// The polygons.
    pub polygons: Vec<Polygon>,
}

/// Pixel position of value `r` on axis `j` of `m`.
pub fn vertex(center: (i32, i32), radius: f64, j: usize, m: usize, r: f64) -> (i32, i32) {
    let th = std::f64::consts::FRAC_PI_2 - std::f64::consts::TAU * j as f64 / m as f64;
    (
        center.0 + (radius * r * th.cos()).round() as i32,
        center.1 - (radius * r * th.sin()).round() as i32,
    )
}

impl Radar {
    pub(super) fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let body = area
            .titled(&self.caption, font(17).color(&BLACK))
            .map_err(err)?;
        let (w, h) = body.dim_in_pixel();
        let legend_w = 170i32;
        let plot_w = (w as i32 - legend_w).max(100);
        let center = (plot_w / 2, h as i32 / 2);
        let radius = (f64::from(plot_w.min(h as i32)) / 2.0 - 48.0).max(20.0);
        let m = self.axes.len().max(3);
        let grey = RGBColor(200, 200, 200);
        for ring in 1..=5 {
            let r = f64::from(ring) / 5.0;
            let mut pts: Vec<(i32, i32)> =
                (0..m).map(|j| vertex(center, radius, j, m, r)).collect();
            pts.push(pts[0]);
            body.draw(&PathElement::new(pts, grey.stroke_width(1)))
                .map_err(err)?;
            body.draw(&Text::new(
                format!("{r:.1}"),
                (center.0 + 3, center.1 - (radius * r) as i32),
                font(10).color(&RGBColor(130, 130, 130)),
            ))
            .map_err(err)?;
        }
        for (j, name) in self.axes.iter().enumerate() {
            body.draw(&PathElement::new(
                vec![center, vertex(center, radius, j, m, 1.0)],
                grey.stroke_width(1),
            ))
            .map_err(err)?;
            let p = vertex(center, radius, j, m, 1.14);
            let style = font(14)
                .into_text_style(&body)
                .pos(Pos::new(HPos::Center, VPos::Center));
            body.draw(&Text::new(name.clone(), p, style)).map_err(err)?;
        }
        for poly in &self.polygons {
            let c = color(poly.color);
            let pts: Vec<(i32, i32)> = (0..m)
                .map(|j| {
                    let v = poly.values.get(j).copied().unwrap_or(0.0);
                    let v = if v.is_finite() {
                        v.clamp(0.0, 1.0)
                    } else {
                        0.0
                    };
                    vertex(center, radius, j, m, v)
                })
                .collect();
            body.draw(&plotters::element::Polygon::new(
                pts.clone(),
                c.mix(0.12).filled(),
            ))
            .map_err(err)?;
            let mut closed = pts;
            closed.push(closed[0]);
            body.draw(&PathElement::new(closed, c.stroke_width(2)))
                .map_err(err)?;
        }
        // Legend to the right of the radar.
        let x0 = plot_w + 4;
        for (i, poly) in self.polygons.iter().enumerate() {
            let y = 30 + 22 * i as i32;
            let c = color(poly.color);
            body.draw(&Rectangle::new([(x0, y - 6), (x0 + 18, y + 6)], c.filled()))
                .map_err(err)?;
            let style = font(13)
                .into_text_style(&body)
                .pos(Pos::new(HPos::Left, VPos::Center));
            body.draw(&Text::new(poly.label.clone(), (x0 + 24, y), style))
                .map_err(err)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_axis_points_up_and_axes_go_clockwise() {
        assert_eq!(vertex((100, 100), 50.0, 0, 4, 1.0), (100, 50));
        assert_eq!(vertex((100, 100), 50.0, 1, 4, 1.0), (150, 100));
        assert_eq!(vertex((100, 100), 50.0, 2, 4, 0.5), (100, 125));
        assert_eq!(vertex((100, 100), 50.0, 3, 4, 0.0), (100, 100));
    }
}
