//! Line charts: λ(t), dλ/dt against λ, amplitude spectra, measured points against a
//! fitted curve; an optional second y axis (the drive voltage) and labelled marks
//! (spectral peaks).

use super::{color, err, fit, font, pt_size, tick, TICK_PT};
use crate::Result;
use deasim::base::math;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Points kept per series when drawing: beyond this a series is reduced to the
/// first, smallest, largest and last point of each x bucket (its envelope), so that
/// a 5 s record of a 300 Hz ring still shows every extreme.
const MAX_POINTS: usize = 4000;

/// How a [`Series`] is drawn.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Style {
    /// A solid line through the points.
    #[default]
    Solid,
    /// A dashed line through the points (a prediction where nothing was measured).
    Dashed,
    /// A filled circle at each point, unjoined (measured data), drawn over every line.
    Markers,
}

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
    /// Line, dashed line or markers.
    pub style: Style,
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

/// A box in pixels: (left, top, right, bottom).
pub type PxBox = (f64, f64, f64, f64);

fn overlaps(a: PxBox, b: PxBox) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

fn inside(outer: PxBox, b: PxBox) -> bool {
    b.0 >= outer.0 && b.1 >= outer.1 && b.2 <= outer.2 && b.3 <= outer.3
}

/// Whether the segment p–q passes through box `b` (Liang–Barsky clipping).
pub fn segment_hits(p: (f64, f64), q: (f64, f64), b: PxBox) -> bool {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (pk, qk) in [
        (-dx, p.0 - b.0),
        (dx, b.2 - p.0),
        (-dy, p.1 - b.1),
        (dy, b.3 - p.1),
    ] {
        if pk == 0.0 {
            if qk < 0.0 {
                return false;
            }
        } else {
            let r = qk / pk;
            if pk < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// How many segments of the polylines `curves` (pixels) cross box `b`.
fn hits(curves: &[Vec<(f64, f64)>], b: PxBox) -> usize {
    curves
        .iter()
        .map(|c| {
            if c.len() == 1 {
                let p = c[0];
                usize::from(p.0 >= b.0 && p.0 <= b.2 && p.1 >= b.1 && p.1 <= b.3)
            } else {
                c.windows(2).filter(|w| segment_hits(w[0], w[1], b)).count()
            }
        })
        .sum()
}

/// Where a legend of `size` goes: the first corner or edge middle of the plot `rect`
/// that no curve crosses, else `None` (then it goes outside the plot area).
pub fn place_legend(rect: PxBox, size: (f64, f64), curves: &[Vec<(f64, f64)>]) -> Option<PxBox> {
    let inset = 6.0;
    let (w, h) = size;
    if w + 2.0 * inset > rect.2 - rect.0 || h + 2.0 * inset > rect.3 - rect.1 {
        return None;
    }
    let (l, r) = (rect.0 + inset, rect.2 - inset - w);
    let (t, b) = (rect.1 + inset, rect.3 - inset - h);
    let cx = (rect.0 + rect.2 - w) / 2.0;
    [(r, t), (l, t), (r, b), (l, b), (cx, t), (cx, b)]
        .into_iter()
        .map(|(x, y)| (x, y, x + w, y + h))
        .find(|bx| hits(curves, *bx) == 0)
}

/// A point label to place: anchor pixel, text, its size in pixels.
#[derive(Debug, Clone)]
pub struct LabelReq {
    /// The labelled point, pixels.
    pub at: (f64, f64),
    /// The text.
    pub text: String,
    /// Width and height of the text, pixels.
    pub size: (f64, f64),
}

/// Places point labels without overlaps: labels with the same text at (nearly) the
/// same x are merged into one at the highest point; each label then takes the first
/// of right, left, above, below and the four diagonals of its point whose box stays in `bounds` and meets no
/// placed label nor an `obstacle`; a label with no free place is left out (its point
/// is still drawn). Returns the top-left corner of each request's label, or `None`.
pub fn place_labels(
    reqs: &[LabelReq],
    bounds: PxBox,
    obstacles: &[PxBox],
) -> Vec<Option<(f64, f64)>> {
    let mut out = vec![None; reqs.len()];
    // Highest points first, so merged labels sit on the top one.
    let mut order: Vec<usize> = (0..reqs.len()).collect();
    order.sort_by(|&a, &b| reqs[a].at.1.total_cmp(&reqs[b].at.1).then(a.cmp(&b)));
    let mut placed: Vec<PxBox> = Vec::new();
    let mut merged: Vec<(f64, &str)> = Vec::new();
    for i in order {
        let q = &reqs[i];
        if merged
            .iter()
            .any(|(x, t)| *t == q.text && (x - q.at.0).abs() <= 4.0)
        {
            continue;
        }
        merged.push((q.at.0, q.text.as_str()));
        let (w, h) = q.size;
        let (x, y) = q.at;
        let gap = 6.0;
        let spots = [
            (x + gap, y - h / 2.0),
            (x - gap - w, y - h / 2.0),
            (x - w / 2.0, y - gap - h),
            (x - w / 2.0, y + gap),
            (x + gap, y - gap - h),
            (x + gap, y + gap),
            (x - gap - w, y - gap - h),
            (x - gap - w, y + gap),
        ];
        for (sx, sy) in spots {
            let bx = (sx, sy, sx + w, sy + h);
            if inside(bounds, bx)
                && !placed.iter().any(|p| overlaps(*p, bx))
                && !obstacles.iter().any(|p| overlaps(*p, bx))
            {
                placed.push(bx);
                out[i] = Some((sx, sy));
                break;
            }
        }
    }
    out
}

/// Multiples of the 1-2-5 step nearest (hi − lo)/n within [lo, hi].
pub fn nice_values(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) || n == 0 {
        return vec![lo];
    }
    let raw = span / n as f64;
    let mag = math::pow(10f64, math::log10(raw).floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    (0..50)
        .map(|k| (first + k) as f64 * step)
        .take_while(|v| *v <= hi + 1e-9 * span)
        .collect()
}

/// The largest tick count n ≤ 8 (at least 2) whose labels — multiples of the 1-2-5
/// step nearest (hi − lo)/n, as `tick` writes them — each get 1.5 times the width of
/// the widest within `width` pixels.
pub fn nice_tick_count(lo: f64, hi: f64, width: f64, text_w: impl Fn(&str) -> f64) -> usize {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return 2;
    }
    for n in (2..=8usize).rev() {
        let values = nice_values(lo, hi, n);
        let widest = values.iter().map(|v| text_w(&tick(*v))).fold(0.0, f64::max);
        if values.len() as f64 * 1.5 * widest <= width {
            return n;
        }
    }
    2
}

/// A legend entry: label, palette index, whether on the secondary axis, style.
type Entry = (String, usize, bool, Style);

/// Radius in pixels of a [`Style::Markers`] point.
const MARKER_RADIUS: i32 = 4;

/// Text sizes of a line chart on a panel `w` pixels wide.
struct Sizes {
    tick: u32,
    desc: u32,
    caption: u32,
    legend: u32,
    mark: u32,
}

impl Sizes {
    fn of(w: u32) -> Self {
        Sizes {
            tick: pt_size(TICK_PT, w),
            desc: pt_size(9.0, w),
            caption: pt_size(9.5, w),
            legend: pt_size(9.0, w),
            mark: pt_size(9.0, w),
        }
    }
}

impl Lines {
    fn transform(&self, y: f64) -> f64 {
        if self.log_y {
            if y > 0.0 {
                math::log10(y)
            } else {
                f64::NAN
            }
        } else {
            y
        }
    }

    /// The legend entries: (label, colour, secondary, style).
    fn legend_entries(&self) -> Vec<Entry> {
        let mut v: Vec<Entry> = self
            .series
            .iter()
            .filter(|s| !s.label.is_empty())
            .map(|s| (s.label.clone(), s.color, false, s.style))
            .collect();
        if let Some((_, s)) = &self.secondary {
            if !s.label.is_empty() {
                v.push((s.label.clone(), s.color, true, s.style));
            }
        }
        v
    }

    pub(super) fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let sz = Sizes::of(area.dim_in_pixel().0);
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
        // Closed curves (phase portraits) get room on every side, not only above.
        let x_range = match (self.x_range, self.ordered_x) {
            (Some(_), _) => x_range,
            (None, true) => padded(x_range, 0.0),
            (None, false) => padded(x_range, 0.05),
        };
        let in_x = |x: f64| x >= x_range.0 && x <= x_range.1;
        let y_range = finite_range(
            curves
                .iter()
                .flat_map(|(_, p)| p.iter().filter(|q| in_x(q.0)).map(|q| q.1)),
        )
        .unwrap_or((0.0, 1.0));
        let y_range = padded(y_range, 0.05);
        // Room above the highest labelled point for its label.
        let y_range = if self.marks.is_empty() {
            y_range
        } else {
            (y_range.0, y_range.1 + 0.1 * (y_range.1 - y_range.0))
        };
        let secondary = self.secondary.as_ref().map(|(label, s)| {
            let pts = decimate(&s.x, &s.y, true);
            let r =
                finite_range(pts.iter().filter(|q| in_x(q.0)).map(|q| q.1)).unwrap_or((0.0, 1.0));
            (label, s, pts, padded(r, 0.05))
        });

        // Layout, in pixels of the area: the caption, then the chart.
        let caption_size = fit(
            &self.caption,
            sz.caption,
            f64::from(area.dim_in_pixel().0) - 8.0,
        );
        let body = area
            .titled(&self.caption, font(caption_size).color(&BLACK))
            .map_err(err)?;
        let (bw, bh) = body.dim_in_pixel();
        let margin = 12u32;
        let x_area = (1.55 * f64::from(sz.tick) / 1.24 + 1.35 * f64::from(sz.desc) / 1.24) as u32;
        // Widest label among the ticks plotters will draw (about 6 nice values).
        let tick_w = |lo: f64, hi: f64, log: bool| {
            nice_values(lo, hi, 6)
                .into_iter()
                .map(|v| {
                    let t = if log {
                        format!("1e{}", tick(v))
                    } else {
                        tick(v)
                    };
                    super::text::width(&t, f64::from(sz.tick))
                })
                .fold(0.0, f64::max)
        };
        let desc_h = 1.6 * f64::from(sz.desc) / 1.24;
        let y_area = (tick_w(y_range.0, y_range.1, self.log_y) + 10.0 + desc_h) as u32;
        let right_area = secondary.as_ref().map_or(0, |(_, _, _, r)| {
            (tick_w(r.0, r.1, false) + 10.0 + desc_h) as u32
        });
        let entries = self.legend_entries();
        let legend_font = f64::from(sz.legend);
        let row_h = 1.45 * legend_font / 1.24;
        let legend_size = (
            entries
                .iter()
                .map(|e| super::text::width(&e.0, legend_font))
                .fold(0.0, f64::max)
                + 22.0
                + 6.0
                + 16.0,
            row_h * entries.len() as f64 + 10.0,
        );
        let rect_for = |right_extra: u32, top_extra: u32| -> PxBox {
            (
                f64::from(margin + y_area),
                f64::from(margin + top_extra),
                f64::from(bw.saturating_sub(
                    margin.max((tick_w(x_range.0, x_range.1, false) / 2.0) as u32 + 2)
                        + right_area
                        + right_extra,
                )),
                f64::from(bh.saturating_sub(margin + x_area)),
            )
        };
        let to_px = |rect: PxBox, yr: (f64, f64), (x, y): (f64, f64)| {
            (
                rect.0 + (x - x_range.0) / (x_range.1 - x_range.0) * (rect.2 - rect.0),
                rect.3 - (y - yr.0) / (yr.1 - yr.0) * (rect.3 - rect.1),
            )
        };
        let obstacles_px = |rect: PxBox| -> Vec<Vec<(f64, f64)>> {
            let mut v: Vec<Vec<(f64, f64)>> = Vec::new();
            for (s, p) in &curves {
                let px = p.iter().map(|q| to_px(rect, y_range, *q));
                if s.style == Style::Markers {
                    // Each marker is its outline, so that nothing covers any of it.
                    let r = f64::from(MARKER_RADIUS) + 1.0;
                    v.extend(px.map(|(x, y)| {
                        vec![
                            (x - r, y - r),
                            (x + r, y - r),
                            (x + r, y + r),
                            (x - r, y + r),
                            (x - r, y - r),
                        ]
                    }));
                } else {
                    v.push(px.collect());
                }
            }
            if let Some((_, _, pts, r)) = &secondary {
                v.push(
                    pts.iter()
                        .filter(|q| in_x(q.0))
                        .map(|q| to_px(rect, *r, *q))
                        .collect(),
                );
            }
            for m in &self.marks {
                let y = self.transform(m.y);
                if y.is_finite() && in_x(m.x) {
                    v.push(vec![to_px(rect, y_range, (m.x, y))]);
                }
            }
            v
        };
        let mut legend_box = None;
        let mut top_extra = 0;
        let mut flow: Vec<(f64, f64)> = (0..entries.len())
            .map(|k| (0.0, row_h * k as f64))
            .collect();
        if !entries.is_empty() {
            let rect = rect_for(0, 0);
            legend_box = place_legend(rect, legend_size, &obstacles_px(rect));
            if legend_box.is_none() {
                // No free corner: outside, in rows above the plot area.
                let room = rect.2 - rect.0;
                let (mut x, mut y) = (0.0, 0.0);
                let mut widest_row = 0.0f64;
                for (k, e) in entries.iter().enumerate() {
                    let w = 22.0 + 6.0 + super::text::width(&e.0, legend_font) + 18.0;
                    if x > 0.0 && x + w > room - 16.0 {
                        x = 0.0;
                        y += row_h;
                    }
                    flow[k] = (x, y);
                    x += w;
                    widest_row = widest_row.max(x);
                }
                let h = y + row_h + 10.0;
                top_extra = h as u32 + 6;
                let left = rect.0 + (room - widest_row - 16.0).max(0.0) / 2.0;
                legend_box = Some((
                    left,
                    f64::from(margin),
                    left + widest_row + 16.0,
                    f64::from(margin) + h,
                ));
            }
        }
        let rect = rect_for(0, top_extra);

        let mut builder = ChartBuilder::on(&body);
        builder
            .margin_top(margin + top_extra)
            .margin_bottom(margin)
            .margin_left(margin)
            // Room for half the last x tick label beyond the plot's right edge.
            .margin_right(margin.max((tick_w(x_range.0, x_range.1, false) / 2.0) as u32 + 2))
            .x_label_area_size(x_area)
            .y_label_area_size(y_area);
        if secondary.is_some() {
            builder.right_y_label_area_size(right_area);
        }
        let chart = builder
            .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)
            .map_err(err)?;
        match secondary {
            None => {
                let mut chart = chart;
                self.primary(&mut chart, &curves, in_x, &sz)?;
            }
            Some((label, s, pts, r)) => {
                // The secondary coordinate takes the right label area: set it before
                // the primary mesh, or that mesh would draw its labels there too.
                let mut chart = chart.set_secondary_coord(x_range.0..x_range.1, r.0..r.1);
                self.primary(&mut chart, &curves, in_x, &sz)?;
                chart
                    .configure_secondary_axes()
                    .y_desc(label.as_str())
                    .y_labels(8)
                    .y_label_formatter(&|v| tick(*v))
                    .label_style(font(sz.tick))
                    .axis_desc_style(font(sz.desc))
                    .draw()
                    .map_err(err)?;
                let c = color(s.color).mix(0.6);
                chart
                    .draw_secondary_series(LineSeries::new(pts, c.stroke_width(1)))
                    .map_err(err)?;
            }
        }
        // Point labels, clear of each other and of the legend.
        let reqs: Vec<(usize, LabelReq)> = self
            .marks
            .iter()
            .enumerate()
            .filter_map(|(i, m)| {
                let y = self.transform(m.y);
                (y.is_finite() && in_x(m.x)).then(|| {
                    (
                        i,
                        LabelReq {
                            at: to_px(rect, y_range, (m.x, y)),
                            text: m.text.trim().to_string(),
                            size: (
                                super::text::width(m.text.trim(), f64::from(sz.mark)),
                                f64::from(sz.mark) / 1.24 * 1.15,
                            ),
                        },
                    )
                })
            })
            .collect();
        let only: Vec<LabelReq> = reqs.iter().map(|r| r.1.clone()).collect();
        let obstacles: Vec<PxBox> = legend_box.into_iter().collect();
        let spots = place_labels(&only, rect, &obstacles);
        for ((i, q), spot) in reqs.iter().zip(spots) {
            let Some((x, y)) = spot else { continue };
            let m = &self.marks[*i];
            // A label merged from several points names them all: neutral colour.
            let shared = only
                .iter()
                .filter(|o| o.text == q.text && (o.at.0 - q.at.0).abs() <= 4.0)
                .count()
                > 1;
            let c = if shared {
                RGBColor(60, 60, 60)
            } else {
                color(m.color)
            };
            body.draw(&Text::new(
                q.text.clone(),
                (x.round() as i32, y.round() as i32),
                font(sz.mark).color(&c),
            ))
            .map_err(err)?;
        }
        if let Some(b) = legend_box {
            self.draw_legend(&body, b, &entries, &flow, legend_font, row_h)?;
        }
        Ok(())
    }

    fn draw_legend<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        b: PxBox,
        entries: &[Entry],
        flow: &[(f64, f64)],
        size: f64,
        row_h: f64,
    ) -> Result<()> {
        let (x0, y0) = (b.0.round() as i32, b.1.round() as i32);
        let (x1, y1) = (b.2.round() as i32, b.3.round() as i32);
        area.draw(&Rectangle::new(
            [(x0, y0), (x1, y1)],
            WHITE.mix(0.9).filled(),
        ))
        .map_err(err)?;
        area.draw(&Rectangle::new([(x0, y0), (x1, y1)], BLACK.mix(0.4)))
            .map_err(err)?;
        for ((label, c, secondary, style), (dx, dy)) in entries.iter().zip(flow) {
            let y = y0 + 5 + (dy + row_h * 0.5).round() as i32;
            let x = x0 + dx.round() as i32;
            let col = color(*c).mix(if *secondary { 0.6 } else { 1.0 });
            match style {
                Style::Solid => area
                    .draw(&PathElement::new(
                        vec![(x + 8, y), (x + 30, y)],
                        col.stroke_width(3),
                    ))
                    .map_err(err)?,
                Style::Dashed => {
                    for (a, b) in [(6, 15), (21, 30)] {
                        area.draw(&PathElement::new(
                            vec![(x + a, y), (x + b, y)],
                            col.stroke_width(3),
                        ))
                        .map_err(err)?;
                    }
                }
                Style::Markers => area
                    .draw(&Circle::new((x + 19, y), MARKER_RADIUS, col.filled()))
                    .map_err(err)?,
            }
            let style = font(size as u32)
                .into_text_style(area)
                .pos(Pos::new(HPos::Left, VPos::Center));
            area.draw(&Text::new(label.clone(), (x + 36, y), style))
                .map_err(err)?;
        }
        Ok(())
    }

    /// How many x tick labels fit the plot width at the tick size (each label given
    /// 1.8 times the width of the widest).
    fn x_ticks<'a, DB: DrawingBackend + 'a>(
        &self,
        chart: &ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
        sz: &Sizes,
    ) -> usize {
        let (lo, hi) = (chart.x_range().start, chart.x_range().end);
        let w = f64::from(chart.plotting_area().dim_in_pixel().0);
        nice_tick_count(lo, hi, w, |t| super::text::width(t, f64::from(sz.tick)))
    }

    fn primary<'a, DB: DrawingBackend + 'a>(
        &self,
        chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
        curves: &[(&Series, Vec<(f64, f64)>)],
        in_x: impl Fn(f64) -> bool,
        sz: &Sizes,
    ) -> Result<()> {
        let log = self.log_y;
        let nx = self.x_ticks(chart, sz);
        let (pw, ph) = chart.plotting_area().dim_in_pixel();
        let x_desc = fit(&self.x_label, sz.desc, f64::from(pw) + 40.0);
        let y_desc = fit(&self.y_label, sz.desc, f64::from(ph) + 20.0);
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
            .x_labels(nx)
            .y_labels(6)
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&y_fmt)
            .label_style(font(sz.tick))
            .x_label_style(font(sz.tick))
            .y_label_style(font(sz.tick))
            .axis_desc_style(font(x_desc.min(y_desc)))
            .light_line_style(RGBColor(240, 240, 240))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()
            .map_err(err)?;
        // Largest swing first, so that a small trace is not hidden under a large one;
        // markers (measured points) after every line, so that no line covers them.
        let mut order: Vec<usize> = (0..curves.len()).collect();
        let span =
            |p: &[(f64, f64)]| finite_range(p.iter().map(|q| q.1)).map_or(0.0, |(a, b)| b - a);
        let markers = |i: usize| curves[i].0.style == Style::Markers;
        order.sort_by(|&a, &b| {
            markers(a)
                .cmp(&markers(b))
                .then(span(&curves[b].1).total_cmp(&span(&curves[a].1)))
                .then(a.cmp(&b))
        });
        for i in order {
            let (s, pts) = &curves[i];
            let c = color(s.color);
            // Thick strokes of dense, sharply turning curves grow miter spikes in SVG.
            let width = if pts.len() > 600 { 1 } else { 2 };
            match s.style {
                Style::Solid => chart
                    .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(width)))
                    .map_err(err)?,
                Style::Dashed => chart
                    .draw_series(DashedLineSeries::new(
                        pts.iter().copied(),
                        12,
                        8,
                        c.stroke_width(width),
                    ))
                    .map_err(err)?,
                Style::Markers => chart
                    .draw_series(
                        pts.iter()
                            .map(|p| Circle::new(*p, MARKER_RADIUS, c.filled())),
                    )
                    .map_err(err)?,
            };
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
            .map(|t| (1.0 + t) * math::sin(2.0 * std::f64::consts::PI * 300.0 * t))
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
    fn the_legend_goes_where_no_curve_is() {
        let rect = (0.0, 0.0, 400.0, 300.0);
        // A curve across the top half: the legend must go to a lower corner.
        let top: Vec<(f64, f64)> = (0..=400)
            .map(|i| (f64::from(i), 20.0 + f64::from(i % 50)))
            .collect();
        let b = place_legend(rect, (120.0, 60.0), std::slice::from_ref(&top)).unwrap();
        assert!(b.1 > 150.0, "{b:?}");
        assert_eq!(hits(&[top], b), 0);
        // A sparse curve (two points) crossing the upper right still counts.
        let diag = vec![(200.0, 0.0), (400.0, 100.0)];
        let b = place_legend(rect, (120.0, 60.0), std::slice::from_ref(&diag)).unwrap();
        assert_eq!(hits(&[diag], b), 0, "{b:?}");
        // Data everywhere: no place inside.
        let fill: Vec<(f64, f64)> = (0..=40)
            .flat_map(|i| [(0.0, f64::from(i) * 7.5), (400.0, f64::from(i) * 7.5)])
            .collect();
        assert!(place_legend(rect, (120.0, 60.0), &[fill]).is_none());
    }

    #[test]
    fn equal_labels_merge_and_no_two_labels_overlap() {
        // Nine peaks at 20 Hz (one x) and a few nearby: the factorial spectrum.
        let mut reqs: Vec<LabelReq> = (0..9)
            .map(|k| LabelReq {
                at: (100.0, 40.0 + 25.0 * f64::from(k)),
                text: "20 Hz".into(),
                size: (60.0, 16.0),
            })
            .collect();
        for (x, t) in [(104.0, "10 Hz"), (110.0, "30 Hz"), (300.0, "60 Hz")] {
            reqs.push(LabelReq {
                at: (x, 45.0),
                text: t.into(),
                size: (60.0, 16.0),
            });
        }
        let bounds = (0.0, 0.0, 500.0, 300.0);
        let legend = (380.0, 0.0, 500.0, 80.0);
        let spots = place_labels(&reqs, bounds, &[legend]);
        let twenty = spots[..9].iter().filter(|s| s.is_some()).count();
        assert_eq!(twenty, 1, "one '20 Hz' label for nine equal peaks");
        assert!(spots[0].is_some(), "on the highest peak");
        let boxes: Vec<PxBox> = spots
            .iter()
            .zip(&reqs)
            .filter_map(|(s, q)| s.map(|(x, y)| (x, y, x + q.size.0, y + q.size.1)))
            .collect();
        for (i, a) in boxes.iter().enumerate() {
            assert!(inside(bounds, *a) && !overlaps(*a, legend), "{a:?}");
            for b in &boxes[i + 1..] {
                assert!(!overlaps(*a, *b), "{a:?} overlaps {b:?}");
            }
        }
        assert!(spots[11].is_some(), "a lone peak keeps its label");
    }

    #[test]
    fn tick_labels_are_spaced_by_their_width() {
        // 0.38 … 0.391 at 26 px per digit-ish: few labels fit 500 px.
        let w = |t: &str| 16.0 * t.chars().count() as f64;
        let n = nice_tick_count(0.386, 0.3912, 500.0, w);
        assert!((2..8).contains(&n), "{n}");
        assert_eq!(nice_tick_count(0.0, 5.0, 2000.0, w), 8);
    }

    fn figure_svg(lines: Lines) -> String {
        super::super::Figure::single("", super::super::Panel::Lines(lines))
            .to_svg()
            .unwrap()
    }

    /// (stroke, points) of each polyline, in drawing order.
    fn polylines(svg: &str) -> Vec<(String, Vec<(f64, f64)>)> {
        let doc = roxmltree::Document::parse(svg).unwrap();
        doc.descendants()
            .filter(|n| n.has_tag_name("polyline"))
            .map(|n| {
                let pts = n
                    .attribute("points")
                    .unwrap_or("")
                    .split_whitespace()
                    .filter_map(|p| {
                        let (x, y) = p.split_once(',')?;
                        Some((x.parse().ok()?, y.parse().ok()?))
                    })
                    .collect();
                (n.attribute("stroke").unwrap_or("").to_uppercase(), pts)
            })
            .collect()
    }

    #[test]
    fn a_small_trace_is_drawn_over_a_large_one() {
        // Fig. 2: λp = 1.0 (small swing, colour 0) under λp = 1.2 (large, colour 1).
        let t: Vec<f64> = (0..500).map(|i| f64::from(i) * 1e-3).collect();
        let small = t.iter().map(|t| 1.0 + 0.01 * math::sin(60.0 * t)).collect();
        let large = t.iter().map(|t| 1.0 + 0.3 * math::sin(900.0 * t)).collect();
        let svg = figure_svg(Lines {
            series: vec![
                Series {
                    label: "λp = 1".into(),
                    color: 0,
                    x: t.clone(),
                    y: small,
                    style: Style::Solid,
                },
                Series {
                    label: "λp = 1.2".into(),
                    color: 1,
                    x: t,
                    y: large,
                    style: Style::Solid,
                },
            ],
            ordered_x: true,
            ..Default::default()
        });
        let order: Vec<String> = polylines(&svg)
            .into_iter()
            .filter(|(_, p)| p.len() > 2)
            .map(|(c, _)| c)
            .collect();
        assert_eq!(
            order,
            ["#FF7F0E", "#1F77B4"],
            "the small trace last (on top)"
        );
        assert!(svg.contains(">λp = 1\n") || svg.contains("λp = 1"));
    }

    #[test]
    fn closed_curves_are_not_cut_at_the_axes() {
        // A phase ellipse: every point stays inside the grid, off its edges.
        let th: Vec<f64> = (0..=400)
            .map(|i| f64::from(i) * std::f64::consts::TAU / 400.0)
            .collect();
        let svg = figure_svg(Lines {
            series: vec![Series {
                label: String::new(),
                color: 0,
                x: th.iter().map(|t| 0.5 + 0.01 * math::cos(*t)).collect(),
                y: th.iter().map(|t| math::sin(*t)).collect(),
                style: Style::Solid,
            }],
            ..Default::default()
        });
        let doc = roxmltree::Document::parse(&svg).unwrap();
        // The plot area: the extent of the mesh lines.
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for n in doc.descendants().filter(|n| n.has_tag_name("line")) {
            for (a, b) in [("x1", "y1"), ("x2", "y2")] {
                let x: f64 = n.attribute(a).unwrap().parse().unwrap();
                let y: f64 = n.attribute(b).unwrap().parse().unwrap();
                (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
            }
        }
        let curve = &polylines(&svg)
            .into_iter()
            .find(|(_, p)| p.len() > 100)
            .unwrap()
            .1;
        for &(x, y) in curve {
            assert!(
                x > x0 + 3.0 && x < x1 - 3.0 && y > y0 + 3.0 && y < y1 - 3.0,
                "({x}, {y}) in {x0}..{x1} × {y0}..{y1}"
            );
        }
    }

    #[test]
    fn degenerate_ranges_get_a_width() {
        let (a, b) = padded((2.0, 2.0), 0.05);
        assert!(a < 2.0 && b > 2.0);
        let (a, b) = padded((0.0, 0.0), 0.05);
        assert!(a < 0.0 && b > 0.0);
    }
}
