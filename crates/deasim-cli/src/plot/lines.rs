//! Line charts: λ(t), dλ/dt against λ, amplitude spectra; an optional second y axis
//! (the drive voltage) and labelled marks (spectral peaks).

use super::{color, err, font, tick, FONT};
use anyhow::Result;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Points kept per series when drawing: beyond this a series is reduced to the
/// first, smallest, largest and last point of each x bucket (its envelope), so that
/// a 5 s record of a 300 Hz ring still shows every extreme.
const MAX_POINTS: usize = 4000;

/// One curve.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label (empty: no legend entry).
    pub label: String,
    /// Palette index of its colour.
    pub color: usize,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
}

/// A labelled point (e.g. a spectral peak).
#[derive(Debug, Clone)]
pub struct Mark {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// Text drawn next to the point.
    pub text: String,
    /// Palette index of its colour.
    pub color: usize,
}

/// A line chart.
#[derive(Debug, Clone, Default)]
pub struct Lines {
    /// Caption of the panel.
    pub caption: String,
    /// x-axis label, with unit.
    pub x_label: String,
    /// y-axis label, with unit.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// Plot log10 of the (positive) ordinates, labelled as powers of ten.
    pub log_y: bool,
    /// A curve on a second y axis at the right, with its label.
    pub secondary: Option<(String, Series)>,
    /// Labelled points.
    pub marks: Vec<Mark>,
    /// x range (default: the data's).
    pub x_range: Option<(f64, f64)>,
    /// Whether x is ordered (time, frequency) so that envelope decimation applies;
    /// phase portraits are not.
    pub ordered_x: bool,
}

/// Reduces a series to at most about `MAX_POINTS` points.
fn decimate(x: &[f64], y: &[f64], ordered: bool) -> Vec<(f64, f64)> {
    let n = x.len().min(y.len());
    if n <= MAX_POINTS {
        return (0..n).map(|i| (x[i], y[i])).collect();
    }
    if !ordered {
        let every = n.div_ceil(MAX_POINTS);
        return (0..n).step_by(every).map(|i| (x[i], y[i])).collect();
    }
    let buckets = MAX_POINTS / 4;
    let per = n.div_ceil(buckets);
    let mut out = Vec::with_capacity(4 * buckets);
    for start in (0..n).step_by(per) {
        let end = (start + per).min(n);
        let (mut lo, mut hi) = (start, start);
        for i in start..end {
            if y[i] < y[lo] {
                lo = i;
            }
            if y[i] > y[hi] {
                hi = i;
            }
        }
        let (a, b) = if lo < hi { (lo, hi) } else { (hi, lo) };
        for i in [start, a, b, end - 1] {
            if out.last() != Some(&(x[i], y[i])) {
                out.push((x[i], y[i]));
            }
        }
    }
    out
}

fn finite_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    (lo <= hi).then_some((lo, hi))
}

/// Widens a range by a margin; a degenerate range gets a width.
fn padded((lo, hi): (f64, f64), margin: f64) -> (f64, f64) {
    let w = hi - lo;
    if w <= f64::EPSILON * hi.abs().max(1e-300) {
        let d = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
        (lo - d, hi + d)
    } else {
        (lo - margin * w, hi + margin * w)
    }
}

impl Lines {
    fn transform(&self, y: f64) -> f64 {
        if self.log_y {
            if y > 0.0 {
                y.log10()
            } else {
                f64::NAN
            }
        } else {
            y
        }
    }

    pub(super) fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let window = self.x_range;
        let curves: Vec<(&Series, Vec<(f64, f64)>)> = self
            .series
            .iter()
            .map(|s| {
                // Points outside a set x range would be drawn clipped onto its edge.
                let (x, y): (Vec<f64>, Vec<f64>) = match window {
                    Some((lo, hi)) => {
                        s.x.iter()
                            .zip(&s.y)
                            .filter(|(x, _)| **x >= lo && **x <= hi)
                            .map(|(x, y)| (*x, *y))
                            .unzip()
                    }
                    None => (s.x.clone(), s.y.clone()),
                };
                let pts: Vec<(f64, f64)> = decimate(&x, &y, self.ordered_x)
                    .into_iter()
                    .map(|(x, y)| (x, self.transform(y)))
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
                    .collect();
                (s, pts)
            })
            .collect();
        let x_range = self
            .x_range
            .or_else(|| finite_range(curves.iter().flat_map(|(_, p)| p.iter().map(|q| q.0))))
            .unwrap_or((0.0, 1.0));
        let x_range = if self.x_range.is_some() {
            x_range
        } else {
            padded(x_range, 0.0)
        };
        let in_x = |x: f64| x >= x_range.0 && x <= x_range.1;
        let y_range = finite_range(
            curves
                .iter()
                .flat_map(|(_, p)| p.iter().filter(|q| in_x(q.0)).map(|q| q.1)),
        )
        .unwrap_or((0.0, 1.0));
        let y_range = padded(y_range, 0.05);
        let secondary = self.secondary.as_ref().map(|(label, s)| {
            let pts = decimate(&s.x, &s.y, true);
            let r =
                finite_range(pts.iter().filter(|q| in_x(q.0)).map(|q| q.1)).unwrap_or((0.0, 1.0));
            (label, s, pts, padded(r, 0.05))
        });
        let mut builder = ChartBuilder::on(area);
        builder
            .caption(&self.caption, font(17))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(72);
        if secondary.is_some() {
            builder.right_y_label_area_size(72);
        }
        let chart = builder
            .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)
            .map_err(err)?;
        match secondary {
            None => {
                let mut chart = chart;
                self.primary(&mut chart, &curves, in_x)?;
                self.legend(&mut chart)
            }
            Some((label, s, pts, r)) => {
                // The secondary coordinate takes the right label area: set it before
                // the primary mesh, or that mesh would draw its labels there too.
                let mut chart = chart.set_secondary_coord(x_range.0..x_range.1, r.0..r.1);
                self.primary(&mut chart, &curves, in_x)?;
                chart
                    .configure_secondary_axes()
                    .y_desc(label.as_str())
                    .y_labels(8)
                    .y_label_formatter(&|v| tick(*v))
                    .label_style(font(13))
                    .axis_desc_style(font(15))
                    .draw()
                    .map_err(err)?;
                let c = color(s.color).mix(0.6);
                let drawn = chart
                    .draw_secondary_series(LineSeries::new(pts, c.stroke_width(1)))
                    .map_err(err)?;
                if !s.label.is_empty() {
                    drawn.label(&s.label).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 22, y)], c.stroke_width(3))
                    });
                }
                self.legend(&mut chart)
            }
        }
    }

    fn primary<'a, DB: DrawingBackend + 'a>(
        &self,
        chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
        curves: &[(&Series, Vec<(f64, f64)>)],
        in_x: impl Fn(f64) -> bool,
    ) -> Result<()> {
        let log = self.log_y;
        let y_fmt = move |v: &f64| {
            if log {
                format!("1e{}", tick(*v))
            } else {
                tick(*v)
            }
        };
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .x_labels(8)
            .y_labels(8)
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&y_fmt)
            .label_style(font(13))
            .axis_desc_style(font(15))
            .light_line_style(RGBColor(235, 235, 235))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()
            .map_err(err)?;
        for (s, pts) in curves {
            let c = color(s.color);
            // Thick strokes of dense, sharply turning curves grow miter spikes.
            let width = if pts.len() > 600 { 1 } else { 2 };
            let drawn = chart
                .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(width)))
                .map_err(err)?;
            if !s.label.is_empty() {
                drawn.label(&s.label).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 22, y)], c.stroke_width(3))
                });
            }
        }
        for m in &self.marks {
            let y = self.transform(m.y);
            if !(y.is_finite() && in_x(m.x)) {
                continue;
            }
            let c = color(m.color);
            chart
                .draw_series(std::iter::once(Circle::new((m.x, y), 4, c.filled())))
                .map_err(err)?;
            chart
                .draw_series(std::iter::once(Text::new(
                    m.text.clone(),
                    (m.x, y),
                    (FONT, 13).into_font().color(&c),
                )))
                .map_err(err)?;
        }
        Ok(())
    }

    fn legend<'a, DB: DrawingBackend + 'a>(
        &self,
        chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    ) -> Result<()> {
        let any = self.series.iter().any(|s| !s.label.is_empty())
            || self
                .secondary
                .as_ref()
                .is_some_and(|s| !s.1.label.is_empty());
        if any {
            chart
                .configure_series_labels()
                .label_font(font(13))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.4))
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(err)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_every_extreme_of_a_fast_oscillation() {
        // 300 Hz over 5 s at 1e-4 s: 50,001 points, 1,500 periods.
        let x: Vec<f64> = (0..=50_000).map(|i| i as f64 * 1e-4).collect();
        let y: Vec<f64> = x
            .iter()
            .map(|t| (1.0 + t) * (2.0 * std::f64::consts::PI * 300.0 * t).sin())
            .collect();
        let d = decimate(&x, &y, true);
        assert!(d.len() <= MAX_POINTS + 4, "{}", d.len());
        let max = |v: &[f64]| v.iter().copied().fold(f64::MIN, f64::max);
        let dy: Vec<f64> = d.iter().map(|p| p.1).collect();
        assert_eq!(max(&dy), max(&y));
        assert_eq!(
            dy.iter().copied().fold(f64::MAX, f64::min),
            y.iter().copied().fold(f64::MAX, f64::min)
        );
        assert!(d.windows(2).all(|w| w[0].0 <= w[1].0), "stays ordered");
        assert_eq!(d.first(), Some(&(x[0], y[0])));
        assert_eq!(d.last(), Some(&(x[50_000], y[50_000])));
    }

    #[test]
    fn short_series_are_kept_whole() {
        let x = [0.0, 1.0, 2.0];
        assert_eq!(decimate(&x, &x, true).len(), 3);
    }

    #[test]
    fn degenerate_ranges_get_a_width() {
        let (a, b) = padded((2.0, 2.0), 0.05);
        assert!(a < 2.0 && b > 2.0);
        let (a, b) = padded((0.0, 0.0), 0.05);
        assert!(a < 0.0 && b > 0.0);
    }
}
