//! The bifurcation diagram of `deasim bifurcation` and the regime map of
//! `deasim regime-map`, drawn from their folders
//! ([`deasim_study::regime_files`]).
//!
//! - [`bifurcation_figure`]: the stroboscopic λ(jT) of every point (small dots)
//!   against the varied key, and below it, sharing the x axis, the largest Lyapunov
//!   exponent λ₁ with its 95 % half-width and the zero line; every point coloured by
//!   its regime;
//! - [`regime_map_figure`]: the grid's cells coloured by regime (a k-cycle's k
//!   written in its cell where it fits).
//!
//! Both use one categorical palette ([`RegimeClass`]) and put their legend, naming
//! only the regimes present, in a band above the data, where it covers nothing.
//! The varied keys are shown in a unit with an SI prefix that suits their range
//! (kV, mm, Hz), their axes named after the key ("voltage amplitude V0 (kV)").

use super::facts_title;
use crate::plot::{fit, pt_size, text, tick, Drawing, Format, FONT, TICK_PT};
use crate::Result;
use deasim::base::math;
use deasim_study::regime_files::{
    read_bifurcation, read_regime_map, AxisRecord, RegimeCell, SweepJson,
};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontTransform;
use std::path::{Path, PathBuf};

/// The classes a figure colours its points by: the regimes, with the k-cycles
/// (k ≥ 2) told from the 1-cycles, and failed points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum RegimeClass {
    /// Attracted to an equilibrium.
    Steady,
    /// Locked to the drive (a 1-cycle of the stroboscopic map).
    Periodic,
    /// A k-cycle of the stroboscopic map, k ≥ 2.
    Subharmonic,
    /// λ₁ ≈ 0, not periodic.
    QuasiPeriodic,
    /// λ₁ > 0 with confidence.
    Chaotic,
    /// Attracted, but not yet locked when the run ends.
    Transient,
    /// Too few periods to tell.
    Undetermined,
    /// The point's analysis failed (its error is in the CSV's note).
    Failed,
}

impl RegimeClass {
    /// The class of a point read back from a CSV file.
    pub fn of(cell: &RegimeCell) -> RegimeClass {
        match cell.regime.as_str() {
            "steady" => RegimeClass::Steady,
            "periodic" if cell.multiple.is_some_and(|k| k > 1) => RegimeClass::Subharmonic,
            "periodic" => RegimeClass::Periodic,
            "quasi_periodic" => RegimeClass::QuasiPeriodic,
            "chaotic" => RegimeClass::Chaotic,
            "transient" => RegimeClass::Transient,
            "undetermined" => RegimeClass::Undetermined,
            _ => RegimeClass::Failed,
        }
    }

    /// The legend's words.
    pub fn label(self) -> &'static str {
        match self {
            RegimeClass::Steady => "steady",
            RegimeClass::Periodic => "periodic (1T)",
            RegimeClass::Subharmonic => "periodic (kT, k ≥ 2)",
            RegimeClass::QuasiPeriodic => "quasi-periodic",
            RegimeClass::Chaotic => "chaotic",
            RegimeClass::Transient => "transient",
            RegimeClass::Undetermined => "undetermined",
            RegimeClass::Failed => "failed",
        }
    }

    /// Its colour (after Okabe & Ito's palette, distinct for colour-blind readers;
    /// chaos a darker crimson than theirs, to stand apart from the orange).
    pub fn color(self) -> RGBColor {
        match self {
            RegimeClass::Steady => RGBColor(0, 158, 115),
            RegimeClass::Periodic => RGBColor(0, 114, 178),
            RegimeClass::Subharmonic => RGBColor(86, 180, 233),
            RegimeClass::QuasiPeriodic => RGBColor(230, 159, 0),
            RegimeClass::Chaotic => RGBColor(180, 20, 50),
            RegimeClass::Transient => RGBColor(204, 121, 167),
            RegimeClass::Undetermined => RGBColor(175, 175, 175),
            RegimeClass::Failed => RGBColor(50, 50, 50),
        }
    }
}

/// Words for a varied key on an axis ("voltage amplitude V0").
fn key_words(key: &str) -> String {
    match key {
        "voltage" => "voltage amplitude V0".into(),
        "frequency" => "drive frequency f".into(),
        "thickness" => "half-thickness H0".into(),
        "length" => "half-length L0".into(),
        "prestretch" => "pre-stretch λp".into(),
        "prestretch_y" => "pre-stretch along y λp,y".into(),
        "damping_ratio" => "damping ratio ζ".into(),
        "damping_coefficient" => "damping coefficient c".into(),
        "duration" => "simulated time".into(),
        "rtol" => "relative tolerance".into(),
        "atol" => "absolute tolerance".into(),
        other => other.replace('_', " "),
    }
}

/// How an axis shows a key's SI values: multiplied by `factor`, in `unit`.
#[derive(Debug, Clone)]
struct Shown {
    factor: f64,
    label: String,
    log: bool,
}

impl Shown {
    /// The unit with the SI prefix that puts the largest |value| of `a` in [1, 1000).
    fn of(a: &AxisRecord) -> Shown {
        let words = key_words(&a.key);
        let log = a.scale == "log";
        let plain = a.unit == "—" || a.unit.is_empty() || a.unit.contains('/');
        if plain {
            let label = if a.unit.contains('/') {
                format!("{words} ({})", a.unit)
            } else {
                words
            };
            return Shown {
                factor: 1.0,
                label,
                log,
            };
        }
        let m = a.from.abs().max(a.to.abs());
        let (factor, prefix) = [
            (1e6, 1e-6, "M"),
            (1e3, 1e-3, "k"),
            (1.0, 1.0, ""),
            (1e-3, 1e3, "m"),
            (1e-6, 1e6, "µ"),
        ]
        .into_iter()
        .find(|(lo, _, _)| m >= *lo)
        .map_or((1e9, "n"), |(_, f, p)| (f, p));
        let unit = format!("{prefix}{}", a.unit);
        Shown {
            factor,
            label: format!("{words} ({unit})"),
            log,
        }
    }
}

/// A linear or logarithmic map of a value range onto a pixel interval.
#[derive(Debug, Clone, Copy)]
struct Scale {
    lo: f64,
    hi: f64,
    log: bool,
    /// Pixel of `lo` and of `hi` (either may be the larger).
    px: (f64, f64),
}

impl Scale {
    fn t(&self, v: f64) -> f64 {
        if self.log {
            math::log10(v)
        } else {
            v
        }
    }
    fn at(&self, v: f64) -> f64 {
        let f = (self.t(v) - self.t(self.lo)) / (self.t(self.hi) - self.t(self.lo));
        self.px.0 + f * (self.px.1 - self.px.0)
    }
    fn length(&self) -> f64 {
        (self.px.1 - self.px.0).abs()
    }
    /// Tick values: multiples of a 1-2-5 step (log: 1, 2, 5 × 10^k) whose labels,
    /// each given 1.6 times the widest, fit the axis (`across`: the labels stack
    /// vertically, each taking `across` pixels).
    fn ticks(&self, size: f64, across: Option<f64>) -> Vec<f64> {
        let (lo, hi) = (self.lo.min(self.hi), self.lo.max(self.hi));
        let room = |values: &[f64]| {
            let each = across.unwrap_or_else(|| {
                values
                    .iter()
                    .map(|v| text::width(&tick(*v), size))
                    .fold(0.0, f64::max)
            });
            values.len() as f64 * 1.6 * each <= self.length()
        };
        if self.log {
            for mantissas in [&[1.0, 2.0, 5.0][..], &[1.0][..]] {
                let mut v = Vec::new();
                let (a, b) = (
                    math::log10(lo).floor() as i32,
                    math::log10(hi).ceil() as i32,
                );
                for k in a..=b {
                    for m in mantissas {
                        let x = m * 10f64.powi(k);
                        if x >= lo * (1.0 - 1e-9) && x <= hi * (1.0 + 1e-9) {
                            v.push(x);
                        }
                    }
                }
                if v.len() >= 2 && room(&v) {
                    return v;
                }
            }
            return vec![lo, hi];
        }
        for n in (2..=8usize).rev() {
            let v = nice_values(lo, hi, n);
            if room(&v) {
                return v;
            }
        }
        nice_values(lo, hi, 2)
    }
}

/// Multiples of the 1-2-5 step nearest (hi − lo)/n within [lo, hi].
fn nice_values(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) || n == 0 {
        return vec![lo];
    }
    let raw = span / n as f64;
    let e = math::log10(raw).floor() as i32;
    // k·m·10^e, computed as k·m / 10^−e for e < 0 so that 3·2·0.1 is 0.6.
    let scaled = |km: f64| {
        if e < 0 {
            km / 10f64.powi(-e)
        } else {
            km * 10f64.powi(e)
        }
    };
    let m = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .find(|m| scaled(*m) >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0);
    let step = scaled(m);
    let first = (lo / step - 1e-9).ceil() as i64;
    (0..60)
        .map(|k| scaled((first + k) as f64 * m))
        .take_while(|v| *v <= hi + 1e-9 * span)
        .collect()
}

/// A range padded by `margin` of its width on both sides (a degenerate one widened).
fn padded(lo: f64, hi: f64, margin: f64) -> (f64, f64) {
    let w = hi - lo;
    if w.is_nan() || w <= 1e-12 * hi.abs().max(lo.abs()).max(1e-300) {
        let d = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
        (lo - d, hi + d)
    } else {
        (lo - margin * w, hi + margin * w)
    }
}

/// The x range of a log or linear axis over `lo..hi` with a margin of `margin`
/// of its width (in log10 for a log axis).
fn padded_axis(lo: f64, hi: f64, margin: f64, log: bool) -> (f64, f64) {
    if log {
        let (a, b) = padded(math::log10(lo), math::log10(hi), margin);
        (math::pow(10f64, a), math::pow(10f64, b))
    } else {
        padded(lo, hi, margin)
    }
}

/// A drawing error as this crate's error.
fn err<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> crate::Error {
    crate::Error::Draw(e.to_string())
}

fn font(size: u32) -> FontDesc<'static> {
    (FONT, size).into_font()
}

/// Text sizes of a figure `w` pixels wide printed at a single-column width.
#[derive(Debug, Clone, Copy)]
struct Sizes {
    tick: u32,
    label: u32,
    legend: u32,
    title: u32,
}

impl Sizes {
    fn of(w: u32) -> Sizes {
        Sizes {
            tick: pt_size(TICK_PT, w),
            label: pt_size(9.0, w),
            legend: pt_size(8.5, w),
            title: pt_size(9.0, w),
        }
    }
}

/// The em of a plotters size, pixels.
fn em(size: u32) -> f64 {
    f64::from(size) / 1.24
}

/// Where each legend entry goes (flowed into rows of `width` pixels) and the band's
/// height.
fn legend_layout(classes: &[RegimeClass], size: u32, width: f64) -> (Vec<(f64, f64)>, f64) {
    let row = 1.5 * em(size);
    let (mut x, mut y) = (0.0, 0.0);
    let mut at = Vec::new();
    for c in classes {
        let w = 1.2 * em(size) + text::width(c.label(), f64::from(size)) + 1.2 * em(size);
        if x > 0.0 && x + w > width {
            x = 0.0;
            y += row;
        }
        at.push((x, y));
        x += w;
    }
    let rows = if classes.is_empty() { 0.0 } else { y + row };
    (at, rows)
}

/// Draws the legend of `classes` flowed from (x0, y0) over `width` pixels: a filled
/// square (`square`) or dot of each colour and its name.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    classes: &[RegimeClass],
    (x0, y0): (f64, f64),
    width: f64,
    size: u32,
    square: bool,
) -> Result<()> {
    let (at, _) = legend_layout(classes, size, width);
    // Centre the rows: the widest row's width.
    let row = 1.5 * em(size);
    for (c, (dx, dy)) in classes.iter().zip(&at) {
        let cy = (y0 + dy + 0.5 * row).round() as i32;
        let cx = (x0 + dx + 0.45 * em(size)).round() as i32;
        let r = (0.3 * em(size)).round() as i32;
        if square {
            area.draw(&Rectangle::new(
                [(cx - r, cy - r), (cx + r, cy + r)],
                c.color().filled(),
            ))
            .map_err(err)?;
        } else {
            area.draw(&Circle::new((cx, cy), r as u32, c.color().filled()))
                .map_err(err)?;
        }
        let style = font(size)
            .into_text_style(area)
            .pos(Pos::new(HPos::Left, VPos::Center));
        area.draw(&Text::new(
            c.label().to_string(),
            ((x0 + dx + 1.2 * em(size)).round() as i32, cy),
            style,
        ))
        .map_err(err)?;
    }
    Ok(())
}

/// The title band: `title` centred at `y`, shrunk to fit `w`.
fn draw_title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    w: u32,
    y: i32,
    size: u32,
) -> Result<()> {
    for (k, line) in title_lines(title, size, w).iter().enumerate() {
        let style = font(size)
            .color(&BLACK)
            .into_text_style(area)
            .pos(Pos::new(HPos::Center, VPos::Top));
        let dy = (k as f64 * 1.3 * em(size)).round() as i32;
        area.draw(&Text::new(line.clone(), ((w / 2) as i32, y + dy), style))
            .map_err(err)?;
    }
    Ok(())
}

/// `title` in lines that fit `w` pixels at `size`, broken after commas.
fn title_lines(title: &str, size: u32, w: u32) -> Vec<String> {
    let room = f64::from(w) - 32.0;
    let mut lines: Vec<String> = Vec::new();
    for part in title.split(", ") {
        match lines.last_mut() {
            Some(l) if text::width(&format!("{l}, {part}"), f64::from(size)) <= room => {
                l.push_str(", ");
                l.push_str(part);
            }
            Some(l) => {
                l.push(',');
                lines.push(part.to_string());
            }
            None => lines.push(part.to_string()),
        }
    }
    lines.retain(|l| !l.is_empty());
    lines
}

/// A plot frame in pixels with its two scales.
#[derive(Debug, Clone, Copy)]
struct Frame {
    x: Scale,
    y: Scale,
}

impl Frame {
    fn left(&self) -> i32 {
        self.x.px.0.round() as i32
    }
    fn right(&self) -> i32 {
        self.x.px.1.round() as i32
    }
    fn top(&self) -> i32 {
        self.y.px.1.round() as i32
    }
    fn bottom(&self) -> i32 {
        self.y.px.0.round() as i32
    }
    fn px(&self, x: f64, y: f64) -> (i32, i32) {
        (self.x.at(x).round() as i32, self.y.at(y).round() as i32)
    }
}

/// What [`draw_axes`] draws of each axis.
struct AxisText<'a> {
    /// x tick values and whether they are labelled.
    x_ticks: &'a [f64],
    x_labels: bool,
    x_label: &'a str,
    y_ticks: &'a [f64],
    y_label: &'a str,
    grid: bool,
}

/// The frame's box, ticks (outward), tick labels, grid lines and axis labels.
fn draw_axes<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    f: &Frame,
    t: &AxisText,
    sz: &Sizes,
) -> Result<()> {
    let grid = RGBColor(228, 228, 228);
    let ink = RGBColor(40, 40, 40);
    let tick_len = 8;
    if t.grid {
        for &v in t.x_ticks {
            let x = f.x.at(v).round() as i32;
            area.draw(&PathElement::new(
                vec![(x, f.top()), (x, f.bottom())],
                grid.stroke_width(1),
            ))
            .map_err(err)?;
        }
        for &v in t.y_ticks {
            let y = f.y.at(v).round() as i32;
            area.draw(&PathElement::new(
                vec![(f.left(), y), (f.right(), y)],
                grid.stroke_width(1),
            ))
            .map_err(err)?;
        }
    }
    area.draw(&Rectangle::new(
        [(f.left(), f.top()), (f.right(), f.bottom())],
        ink.stroke_width(2),
    ))
    .map_err(err)?;
    let tick_style = |h, v| {
        font(sz.tick)
            .color(&ink)
            .into_text_style(area)
            .pos(Pos::new(h, v))
    };
    for &v in t.x_ticks {
        let x = f.x.at(v).round() as i32;
        area.draw(&PathElement::new(
            vec![(x, f.bottom()), (x, f.bottom() + tick_len)],
            ink.stroke_width(2),
        ))
        .map_err(err)?;
        if t.x_labels {
            area.draw(&Text::new(
                tick(v),
                (x, f.bottom() + tick_len + 4),
                tick_style(HPos::Center, VPos::Top),
            ))
            .map_err(err)?;
        }
    }
    let mut widest = 0.0f64;
    for &v in t.y_ticks {
        let y = f.y.at(v).round() as i32;
        area.draw(&PathElement::new(
            vec![(f.left() - tick_len, y), (f.left(), y)],
            ink.stroke_width(2),
        ))
        .map_err(err)?;
        widest = widest.max(text::width(&tick(v), f64::from(sz.tick)));
        area.draw(&Text::new(
            tick(v),
            (f.left() - tick_len - 6, y),
            tick_style(HPos::Right, VPos::Center),
        ))
        .map_err(err)?;
    }
    if t.x_labels && !t.x_label.is_empty() {
        let s = fit(t.x_label, sz.label, f.x.length() + 60.0);
        let style = font(s)
            .color(&BLACK)
            .into_text_style(area)
            .pos(Pos::new(HPos::Center, VPos::Top));
        let y = f.bottom() + tick_len + 4 + (1.35 * em(sz.tick)).round() as i32;
        area.draw(&Text::new(
            t.x_label.to_string(),
            ((f.left() + f.right()) / 2, y),
            style,
        ))
        .map_err(err)?;
    }
    if !t.y_label.is_empty() {
        let s = fit(t.y_label, sz.label, f.y.length() + 20.0);
        let style = font(s)
            .color(&BLACK)
            .transform(FontTransform::Rotate270)
            .into_text_style(area)
            .pos(Pos::new(HPos::Center, VPos::Bottom));
        let x = f.left() - tick_len - 14 - widest.ceil() as i32;
        area.draw(&Text::new(
            t.y_label.to_string(),
            (x, (f.top() + f.bottom()) / 2),
            style,
        ))
        .map_err(err)?;
    }
    Ok(())
}

/// The width of the widest tick label of `values`.
fn widest(values: &[f64], size: u32) -> f64 {
    values
        .iter()
        .map(|v| text::width(&tick(*v), f64::from(size)))
        .fold(0.0, f64::max)
}

/// Writes `stem.svg` and/or `stem.png` of `d` atomically; returns the files written.
fn save<D: Drawing>(d: &D, stem: &Path, format: Format) -> Result<Vec<PathBuf>> {
    crate::plot::save_drawing(d, stem, format)
}

/// The title of a sweep's figure: the case's facts without the varied keys.
fn title(info: &SweepJson) -> String {
    let skip: Vec<&str> = info.axes.iter().map(|a| a.key.as_str()).collect();
    let mut t = facts_title(&serde_json::json!({ "case": info.case }), &skip);
    // The regime depends on how long the run is followed.
    if let Some(d) = info
        .case
        .get("duration_s")
        .and_then(serde_json::Value::as_f64)
    {
        t.push_str(&format!(", {} run", deasim::base::units::format_si(d, "s")));
    }
    t
}

/// The height of the title band of `title`.
fn title_band(title: &str, size: u32) -> f64 {
    let n = title_lines(title, size, WIDTH).len() as f64;
    14.0 + 1.3 * em(size) * n
}

/// The classes present in `cells`, in legend order.
fn present(classes: impl Iterator<Item = RegimeClass>) -> Vec<RegimeClass> {
    let mut v: Vec<RegimeClass> = classes.collect();
    v.sort_unstable();
    v.dedup();
    v
}

/// Width of the legend band, pixels (no wider than any plot, so that the band's
/// rows are those drawn).
const LEGEND_WIDTH: f64 = 700.0;

/// Figure width, pixels (a single-column figure: text sizes from [`pt_size`]).
const WIDTH: u32 = 900;

/// The bifurcation diagram.
struct Bifurcation {
    title: String,
    x: Shown,
    /// (x shown, λ, class) of every stroboscopic sample.
    strobes: Vec<(f64, f64, RegimeClass)>,
    /// (x shown, class, λ₁, h) of every point.
    points: Vec<(f64, RegimeClass, Option<f64>, Option<f64>)>,
    x_range: (f64, f64),
    sizes: Sizes,
    classes: Vec<RegimeClass>,
    /// Heights: title band, legend band, upper and lower plots.
    bands: (f64, f64, f64, f64),
}

/// Left margin of a figure's plots for y tick labels of `width` and a rotated label.
fn left_margin(label_w: f64, sz: &Sizes) -> f64 {
    12.0 + 1.4 * em(sz.label) + 14.0 + label_w + 8.0
}

impl Drawing for Bifurcation {
    fn size(&self) -> (u32, u32) {
        let (t, l, a, b) = self.bands;
        let bottom = 8.0 + 4.0 + 1.35 * em(self.sizes.tick) + 1.5 * em(self.sizes.label) + 10.0;
        (WIDTH, (t + l + a + 28.0 + b + bottom).ceil() as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<()> {
        root.fill(&WHITE).map_err(err)?;
        let sz = &self.sizes;
        let (t_h, l_h, a_h, b_h) = self.bands;
        draw_title(&root, &self.title, WIDTH, 10, sz.title)?;
        // The y ranges and ticks first: the left margin fits their labels.
        let lam: Vec<f64> = self
            .strobes
            .iter()
            .map(|s| s.1)
            .filter(|v| v.is_finite())
            .collect();
        let (l0, l1) = lam
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(*v), b.max(*v))
            });
        let (l0, l1) = if l0 <= l1 {
            padded(l0, l1, 0.04)
        } else {
            (0.0, 1.0)
        };
        let (e0, e1) = self
            .points
            .iter()
            .filter_map(|p| Some((p.2?, p.3.unwrap_or(0.0))))
            .filter(|(e, h)| e.is_finite() && h.is_finite())
            .fold((0.0f64, 0.0f64), |(a, b), (e, h)| {
                (a.min(e - h), b.max(e + h))
            });
        let (e0, e1) = padded(e0, e1, 0.06);
        let probe = |lo, hi, len| Scale {
            lo,
            hi,
            log: false,
            px: (len, 0.0),
        };
        let up_ticks = probe(l0, l1, a_h).ticks(f64::from(sz.tick), Some(1.2 * em(sz.tick)));
        let low_ticks = probe(e0, e1, b_h).ticks(f64::from(sz.tick), Some(1.2 * em(sz.tick)));
        let label_w = widest(&up_ticks, sz.tick).max(widest(&low_ticks, sz.tick));
        let left = left_margin(label_w, sz);
        let right = f64::from(WIDTH) - 16.0 - 0.5 * text::width("0000", f64::from(sz.tick));
        let x = Scale {
            lo: self.x_range.0,
            hi: self.x_range.1,
            log: self.x.log,
            px: (left, right),
        };
        let x_ticks = x.ticks(f64::from(sz.tick), None);
        // The legend, in its band above the upper plot.
        let legend_top = t_h + 4.0;
        draw_legend(
            &root,
            &self.classes,
            (left, legend_top),
            LEGEND_WIDTH,
            sz.legend,
            false,
        )?;
        let top = t_h + l_h;
        let upper = Frame {
            x,
            y: Scale {
                lo: l0,
                hi: l1,
                log: false,
                px: (top + a_h, top),
            },
        };
        draw_axes(
            &root,
            &upper,
            &AxisText {
                x_ticks: &x_ticks,
                x_labels: false,
                x_label: "",
                y_ticks: &up_ticks,
                y_label: "stroboscopic λ(jT)",
                grid: true,
            },
            sz,
        )?;
        let plot = root.clone().shrink(
            (upper.left() + 1, upper.top() + 1),
            (
                (upper.right() - upper.left() - 1).max(1) as u32,
                (upper.bottom() - upper.top() - 1).max(1) as u32,
            ),
        );
        let (ox, oy) = (upper.left() + 1, upper.top() + 1);
        let r = if self.points.len() > 200 { 1 } else { 2 };
        // Chaotic clouds first and locked branches last, so that the narrow
        // branches stay visible on top; one dot a pixel and class.
        let priority = |c: RegimeClass| match c {
            RegimeClass::Chaotic => 0,
            RegimeClass::QuasiPeriodic => 1,
            RegimeClass::Transient | RegimeClass::Undetermined | RegimeClass::Failed => 2,
            _ => 3,
        };
        let mut dots: Vec<(u8, i32, i32, RegimeClass)> = self
            .strobes
            .iter()
            .filter(|s| s.1.is_finite())
            .map(|(xv, l, c)| {
                let (px, py) = upper.px(*xv, *l);
                (priority(*c), px, py, *c)
            })
            .collect();
        dots.sort_unstable();
        dots.dedup();
        for (_, px, py, c) in dots {
            plot.draw(&Circle::new((px - ox, py - oy), r, c.color().filled()))
                .map_err(err)?;
        }
        let low_top = top + a_h + 28.0;
        let lower = Frame {
            x,
            y: Scale {
                lo: e0,
                hi: e1,
                log: false,
                px: (low_top + b_h, low_top),
            },
        };
        draw_axes(
            &root,
            &lower,
            &AxisText {
                x_ticks: &x_ticks,
                x_labels: true,
                x_label: &self.x.label,
                y_ticks: &low_ticks,
                y_label: "λ₁ (1/s)",
                grid: true,
            },
            sz,
        )?;
        // The zero line, dashed.
        if e0 < 0.0 && e1 > 0.0 {
            let y = lower.y.at(0.0).round() as i32;
            let mut xp = lower.left() + 2;
            while xp < lower.right() - 2 {
                let to = (xp + 10).min(lower.right() - 2);
                root.draw(&PathElement::new(
                    vec![(xp, y), (to, y)],
                    BLACK.mix(0.7).stroke_width(2),
                ))
                .map_err(err)?;
                xp += 16;
            }
        }
        let mr = if self.points.len() > 200 { 2 } else { 4 };
        for (xv, c, e, h) in &self.points {
            let Some(e) = e.filter(|e| e.is_finite()) else {
                continue;
            };
            let (px, py) = lower.px(*xv, e);
            if let Some(h) = h.filter(|h| h.is_finite() && *h > 0.0) {
                let (_, a) = lower.px(*xv, e - h);
                let (_, b) = lower.px(*xv, e + h);
                root.draw(&PathElement::new(
                    vec![(px, a), (px, b)],
                    c.color().mix(0.55).stroke_width(2),
                ))
                .map_err(err)?;
            }
            root.draw(&Circle::new((px, py), mr, c.color().filled()))
                .map_err(err)?;
        }
        // Failed points: a cross on the lower plot's bottom edge.
        for (xv, c, _, _) in &self.points {
            if *c != RegimeClass::Failed {
                continue;
            }
            let px = lower.x.at(*xv).round() as i32;
            let y = lower.bottom() - 8;
            for (a, b) in [((-5, -5), (5, 5)), ((-5, 5), (5, -5))] {
                root.draw(&PathElement::new(
                    vec![(px + a.0, y + a.1), (px + b.0, y + b.1)],
                    c.color().stroke_width(2),
                ))
                .map_err(err)?;
            }
        }
        root.present().map_err(err)?;
        Ok(())
    }
}

/// `bifurcation.svg` (and/or .png) in `dir`, from bifurcation.csv,
/// bifurcation_points.csv and bifurcation.json: the stroboscopic λ(jT) of every
/// point against the varied key, and below it λ₁ ± its half-width with the zero
/// line, coloured by regime.
pub fn bifurcation_figure(dir: &Path, format: Format) -> Result<Vec<PathBuf>> {
    let data = read_bifurcation(dir)?;
    let axis =
        data.info.axes.first().cloned().ok_or_else(|| {
            deasim::Error::invalid("bifurcation.json", "axes", "names no varied key")
        })?;
    let x = Shown::of(&axis);
    // The class of each value (the strobes of a value share its point's class).
    let classes_by_value: Vec<(f64, RegimeClass)> = data
        .points
        .iter()
        .map(|(v, c)| (*v, RegimeClass::of(c)))
        .collect();
    let class_of = |v: f64| {
        classes_by_value
            .iter()
            .find(|(w, _)| *w == v)
            .map_or(RegimeClass::Failed, |(_, c)| *c)
    };
    let strobes = data
        .strobes
        .iter()
        .map(|(v, l)| (v * x.factor, *l, class_of(*v)))
        .collect();
    let points = data
        .points
        .iter()
        .map(|(v, c)| (v * x.factor, RegimeClass::of(c), c.exponent, c.half_width))
        .collect::<Vec<_>>();
    let (lo, hi) = (
        axis.from.min(axis.to) * x.factor,
        axis.from.max(axis.to) * x.factor,
    );
    let sizes = Sizes::of(WIDTH);
    let classes = present(classes_by_value.iter().map(|c| c.1));
    let (_, legend_h) = legend_layout(&classes, sizes.legend, LEGEND_WIDTH);
    let title_text = title(&data.info);
    let title_h = title_band(&title_text, sizes.title);
    let fig = Bifurcation {
        title: title_text,
        x_range: padded_axis(lo, hi, 0.02, x.log),
        x,
        strobes,
        points,
        sizes,
        classes,
        bands: (
            title_h,
            legend_h + 10.0 + 0.6 * em(sizes.tick),
            470.0,
            250.0,
        ),
    };
    save(&fig, &dir.join("bifurcation"), format)
}

/// The regime map.
struct RegimeMap {
    title: String,
    x: Shown,
    y: Shown,
    /// The shown x and y values of the grid, ascending.
    xs: Vec<f64>,
    ys: Vec<f64>,
    /// (x index, y index, class, k).
    cells: Vec<(usize, usize, RegimeClass, Option<usize>)>,
    sizes: Sizes,
    classes: Vec<RegimeClass>,
    /// Heights: title band, legend band, plot.
    bands: (f64, f64, f64),
}

/// Cell edges of ascending centres `v` on a scale (midpoints, the ends half a step
/// out), in the scale's own values.
fn edges(v: &[f64], log: bool) -> Vec<f64> {
    let t = |x: f64| if log { math::log10(x) } else { x };
    let u = |x: f64| if log { math::pow(10f64, x) } else { x };
    let n = v.len();
    let mut e = Vec::with_capacity(n + 1);
    e.push(u(t(v[0]) - 0.5 * (t(v[1]) - t(v[0]))));
    for w in v.windows(2) {
        e.push(u(0.5 * (t(w[0]) + t(w[1]))));
    }
    e.push(u(t(v[n - 1]) + 0.5 * (t(v[n - 1]) - t(v[n - 2]))));
    e
}

impl Drawing for RegimeMap {
    fn size(&self) -> (u32, u32) {
        let (t, l, p) = self.bands;
        let bottom = 8.0 + 4.0 + 1.35 * em(self.sizes.tick) + 1.5 * em(self.sizes.label) + 10.0;
        (WIDTH, (t + l + p + bottom).ceil() as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<()> {
        root.fill(&WHITE).map_err(err)?;
        let sz = &self.sizes;
        let (t_h, l_h, p_h) = self.bands;
        draw_title(&root, &self.title, WIDTH, 10, sz.title)?;
        let xe = edges(&self.xs, self.x.log);
        let ye = edges(&self.ys, self.y.log);
        let top = t_h + l_h;
        let probe = Scale {
            lo: ye[0],
            hi: ye[ye.len() - 1],
            log: self.y.log,
            px: (top + p_h, top),
        };
        // Ticks within the grid's values (not out to the cells' outer edges).
        let within = |values: &[f64], s: &Scale| Scale {
            lo: values[0],
            hi: values[values.len() - 1],
            px: (s.at(values[0]), s.at(values[values.len() - 1])),
            ..*s
        };
        let y_inner = within(&self.ys, &probe);
        let y_ticks = y_inner.ticks(f64::from(sz.tick), Some(1.2 * em(sz.tick)));
        let left = left_margin(widest(&y_ticks, sz.tick), sz);
        let right = f64::from(WIDTH) - 16.0 - 0.5 * text::width("0000", f64::from(sz.tick));
        let f = Frame {
            x: Scale {
                lo: xe[0],
                hi: xe[xe.len() - 1],
                log: self.x.log,
                px: (left, right),
            },
            y: probe,
        };
        let x_inner = within(&self.xs, &f.x);
        let x_ticks = x_inner.ticks(f64::from(sz.tick), None);
        draw_legend(
            &root,
            &self.classes,
            (left, t_h + 4.0),
            LEGEND_WIDTH,
            sz.legend,
            true,
        )?;
        let k_size = pt_size(7.0, WIDTH);
        for &(i, j, c, k) in &self.cells {
            let (x0, y0) = f.px(xe[i], ye[j + 1]);
            let (x1, y1) = f.px(xe[i + 1], ye[j]);
            root.draw(&Rectangle::new([(x0, y0), (x1, y1)], c.color().filled()))
                .map_err(err)?;
            if let (RegimeClass::Subharmonic, Some(k)) = (c, k) {
                let label = format!("{k}T");
                let fits = text::width(&label, f64::from(k_size)) + 6.0 < f64::from(x1 - x0)
                    && em(k_size) + 4.0 < f64::from(y1 - y0);
                if fits {
                    let style = font(k_size)
                        .color(&BLACK)
                        .into_text_style(&root)
                        .pos(Pos::new(HPos::Center, VPos::Center));
                    root.draw(&Text::new(label, ((x0 + x1) / 2, (y0 + y1) / 2), style))
                        .map_err(err)?;
                }
            }
        }
        // On an unevenly spaced grid (a study's own values) a cell spans more than its
        // point: a dot marks where each case was run.
        let uneven = |px: Vec<f64>| {
            let d: Vec<f64> = px.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
            let (lo, hi) = d.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), x| {
                (lo.min(*x), hi.max(*x))
            });
            !d.is_empty() && hi > 1.05 * lo
        };
        if uneven(self.xs.iter().map(|x| f.x.at(*x)).collect())
            || uneven(self.ys.iter().map(|y| f.y.at(*y)).collect())
        {
            let r = (0.35 * em(sz.tick)).max(2.0) as i32;
            for &x in &self.xs {
                for &y in &self.ys {
                    let (px, py) = f.px(x, y);
                    root.draw(&Circle::new((px, py), r, WHITE.filled()))
                        .map_err(err)?;
                    root.draw(&Circle::new((px, py), r, BLACK.stroke_width(1)))
                        .map_err(err)?;
                }
            }
        }
        // Thin white lines between the cells.
        for e in &xe[1..xe.len() - 1] {
            let x = f.x.at(*e).round() as i32;
            root.draw(&PathElement::new(
                vec![(x, f.top()), (x, f.bottom())],
                WHITE.stroke_width(1),
            ))
            .map_err(err)?;
        }
        for e in &ye[1..ye.len() - 1] {
            let y = f.y.at(*e).round() as i32;
            root.draw(&PathElement::new(
                vec![(f.left(), y), (f.right(), y)],
                WHITE.stroke_width(1),
            ))
            .map_err(err)?;
        }
        draw_axes(
            &root,
            &f,
            &AxisText {
                x_ticks: &x_ticks,
                x_labels: true,
                x_label: &self.x.label,
                y_ticks: &y_ticks,
                y_label: &self.y.label,
                grid: false,
            },
            sz,
        )?;
        root.present().map_err(err)?;
        Ok(())
    }
}

/// `regime_map.svg` (and/or .png) in `dir`, from regime_map.csv and .json: the
/// grid's cells coloured by regime, the x key across and the y key up.
pub fn regime_map_figure(dir: &Path, format: Format) -> Result<Vec<PathBuf>> {
    let data = read_regime_map(dir)?;
    let bad = || deasim::Error::invalid("regime_map.json", "axes", "names fewer than two keys");
    let ax = data.info.axes.first().cloned().ok_or_else(bad)?;
    let ay = data.info.axes.get(1).cloned().ok_or_else(bad)?;
    let (x, y) = (Shown::of(&ax), Shown::of(&ay));
    let sorted = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    };
    let xs_si = sorted(data.cells.iter().map(|c| c.0).collect());
    let ys_si = sorted(data.cells.iter().map(|c| c.1).collect());
    if xs_si.len() < 2 || ys_si.len() < 2 {
        return Err(deasim::Error::invalid(
            "regime_map.csv",
            &dir.display().to_string(),
            "needs at least 2 values of each key",
        )
        .into());
    }
    let index = |v: &[f64], w: f64| v.iter().position(|u| *u == w).unwrap_or(0);
    let cells = data
        .cells
        .iter()
        .map(|(a, b, c)| {
            (
                index(&xs_si, *a),
                index(&ys_si, *b),
                RegimeClass::of(c),
                c.multiple,
            )
        })
        .collect::<Vec<_>>();
    let sizes = Sizes::of(WIDTH);
    let classes = present(cells.iter().map(|c| c.2));
    let (_, legend_h) = legend_layout(&classes, sizes.legend, LEGEND_WIDTH);
    let title_text = title(&data.info);
    let fig = RegimeMap {
        bands: (
            title_band(&title_text, sizes.title),
            legend_h + 10.0 + 0.6 * em(sizes.tick),
            620.0,
        ),
        title: title_text,
        xs: xs_si.iter().map(|v| v * x.factor).collect(),
        ys: ys_si.iter().map(|v| v * y.factor).collect(),
        x,
        y,
        cells,
        sizes,
        classes,
    };
    save(&fig, &dir.join("regime_map"), format)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_suit_the_range() {
        let a = |key: &str, unit: &str, from: f64, to: f64| AxisRecord {
            key: key.into(),
            column: String::new(),
            unit: unit.into(),
            from,
            to,
            points: 2,
            scale: "linear".into(),
        };
        let v = Shown::of(&a("voltage", "V", 1e3, 12e3));
        assert_eq!(
            (v.factor, v.label.as_str()),
            (1e-3, "voltage amplitude V0 (kV)")
        );
        let h = Shown::of(&a("thickness", "m", 2e-4, 1e-3));
        assert_eq!(h.label, "half-thickness H0 (mm)");
        assert_eq!(
            Shown::of(&a("prestretch", "—", 1.0, 2.0)).label,
            "pre-stretch λp"
        );
        assert_eq!(Shown::of(&a("frequency", "Hz", 5.0, 30.0)).factor, 1.0);
    }

    #[test]
    fn ticks_are_round_and_edges_enclose_the_centres() {
        assert_eq!(nice_values(0.1, 1.0, 5), [0.2, 0.4, 0.6, 0.8, 1.0]);
        let e = edges(&[1.0, 2.0, 3.0], false);
        assert_eq!(e, [0.5, 1.5, 2.5, 3.5]);
        let l = edges(&[1.0, 10.0], true);
        assert!((l[1] - 10f64.sqrt()).abs() < 1e-12);
        let s = Scale {
            lo: 1.0,
            hi: 1000.0,
            log: true,
            px: (0.0, 600.0),
        };
        assert_eq!(s.ticks(20.0, None)[0], 1.0);
    }
}
