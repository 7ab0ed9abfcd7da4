//! Radar charts (Figs. 10a–g, 11), drawn from plotters' primitives: for m axes at
//! angles θ_j = π/2 − 2πj/m, a normalised value r ∈ [0, 1] sits at
//! (cx + R r cos θ_j, cy − R r sin θ_j); rings mark r = 0.2, 0.4, …, 1.

use super::{color, err, font, pt_size};
use crate::Result;
use deasim::base::math;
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
        center.0 + (radius * r * math::cos(th)).round() as i32,
        center.1 - (radius * r * math::sin(th)).round() as i32,
    )
}

impl Radar {
    pub(super) fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let pw = area.dim_in_pixel().0;
        let body = area
            .titled(&self.caption, font(pt_size(9.5, pw)).color(&BLACK))
            .map_err(err)?;
        let (w, h) = body.dim_in_pixel();
        // The legend goes below the radar, in as many columns as fit the width.
        let legend_size = pt_size(9.0, pw);
        let widest = self
            .polygons
            .iter()
            .map(|p| super::text::width(&p.label, f64::from(legend_size)))
            .fold(0.0, f64::max)
            + 40.0;
        let legend_line = (f64::from(legend_size) / 1.24 * 1.4).round() as i32;
        let legend_cols = ((f64::from(w) - 16.0) / widest).floor().max(1.0) as usize;
        let legend_rows = self.polygons.len().div_ceil(legend_cols) as i32;
        let legend_h = legend_rows * legend_line + 8;
        let plot_w = w as i32;
        let plot_h = (h as i32 - legend_h).max(100);
        let axis_size = pt_size(9.5, pw);
        let axis_em = f64::from(axis_size) / 1.24;
        let center = (plot_w / 2, plot_h / 2);
        // Room for the axis names: an em above and below, their width at the sides.
        let name_w = self
            .axes
            .iter()
            .map(|a| super::text::width(a, f64::from(axis_size)))
            .fold(0.0, f64::max);
        let radius = (f64::from(plot_h) / 2.0 - 1.7 * axis_em - 4.0)
            .min(f64::from(plot_w) / 2.0 - name_w - 0.6 * axis_em - 4.0)
            .max(20.0);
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
                font(pt_size(7.5, pw)).color(&RGBColor(130, 130, 130)),
            ))
            .map_err(err)?;
        }
        for (j, name) in self.axes.iter().enumerate() {
            body.draw(&PathElement::new(
                vec![center, vertex(center, radius, j, m, 1.0)],
                grey.stroke_width(1),
            ))
            .map_err(err)?;
            // Beyond the axis end, anchored on the side facing the centre.
            let p = vertex(center, radius + 0.5 * axis_em, j, m, 1.0);
            let h = match p.0 - center.0 {
                d if d > 4 => HPos::Left,
                d if d < -4 => HPos::Right,
                _ => HPos::Center,
            };
            let v = match p.1 - center.1 {
                d if d < -(radius as i32) / 2 => VPos::Bottom,
                d if d > (radius as i32) / 2 => VPos::Top,
                _ => VPos::Center,
            };
            let style = font(axis_size).into_text_style(&body).pos(Pos::new(h, v));
            body.draw(&Text::new(name.clone(), p, style)).map_err(err)?;
        }
        for poly in &self.polygons {
            let c = color(poly.color);
            let mut pts: Vec<(i32, i32)> = (0..m)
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
            pts.dedup();
            body.draw(&plotters::element::Polygon::new(
                pts.clone(),
                c.mix(0.12).filled(),
            ))
            .map_err(err)?;
            let mut closed = pts;
            closed.push(closed[0]);
            closed.dedup();
            body.draw(&PathElement::new(closed, c.stroke_width(2)))
                .map_err(err)?;
        }
        // Legend below the radar, filled row by row.
        let col_w = (f64::from(w) - 16.0) / legend_cols as f64;
        for (i, poly) in self.polygons.iter().enumerate() {
            let x0 = 8 + ((i % legend_cols) as f64 * col_w) as i32;
            let y = plot_h + legend_line / 2 + legend_line * (i / legend_cols) as i32;
            let c = color(poly.color);
            let s = legend_line / 3;
            body.draw(&Rectangle::new(
                [(x0, y - s), (x0 + 2 * s, y + s)],
                c.filled(),
            ))
            .map_err(err)?;
            let style = font(legend_size)
                .into_text_style(&body)
                .pos(Pos::new(HPos::Left, VPos::Center));
            body.draw(&Text::new(poly.label.clone(), (x0 + 2 * s + 8, y), style))
                .map_err(err)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_polygon_of_one_nonzero_value_grows_no_spike_in_png() {
        // Fig. 11's "L0 = 5 mm": 1 on Mp (upper right), about 0 elsewhere. Its outline
        // goes centre → Mp → centre; a mitred thick stroke spiked past the centre.
        let radar = Radar {
            caption: String::new(),
            axes: ["As", "Mp", "Ts", "λmax", "λmin"]
                .iter()
                .map(|s| s.to_string())
                .collect(),
            polygons: vec![Polygon {
                label: String::new(),
                color: 1,
                values: vec![0.005, 1.0, 0.0, 0.004, 0.0098],
            }],
        };
        let f = super::super::Figure::single("", super::super::Panel::Radar(radar));
        let (w, h) = f.size();
        let png = f.to_png().unwrap();
        let mut r = png::Decoder::new(std::io::Cursor::new(png))
            .read_info()
            .unwrap();
        let mut buf = vec![0; r.output_buffer_size()];
        r.next_frame(&mut buf).unwrap();
        let orange =
            |i: usize| buf[i] > 200 && buf[i + 1] > 90 && buf[i + 1] < 160 && buf[i + 2] < 80;
        let mut xs = Vec::new();
        // Above the legend row (its swatch is orange too).
        for y in 0..(h as usize * 4 / 5) {
            for x in 0..w as usize {
                if orange(3 * (y * w as usize + x)) {
                    xs.push(x);
                }
            }
        }
        assert!(!xs.is_empty(), "the outline is drawn");
        // The centre sits at w/2: nothing of the polygon lies left of it.
        let min = *xs.iter().min().unwrap();
        assert!(
            min + 4 >= w as usize / 2,
            "orange at x = {min}, centre {}",
            w / 2
        );
    }

    #[test]
    fn first_axis_points_up_and_axes_go_clockwise() {
        assert_eq!(vertex((100, 100), 50.0, 0, 4, 1.0), (100, 50));
        assert_eq!(vertex((100, 100), 50.0, 1, 4, 1.0), (150, 100));
        assert_eq!(vertex((100, 100), 50.0, 2, 4, 0.5), (100, 125));
        assert_eq!(vertex((100, 100), 50.0, 3, 4, 0.0), (100, 100));
    }
}
