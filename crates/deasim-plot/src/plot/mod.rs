//! Figures: line charts (time responses, phase portraits, spectra), indicator bars,
//! radar charts, stacked share bars and tables, drawn with plotters into SVG (always) and PNG (on request).
//!
//! A [`Figure`] is a grid of [`Panel`]s drawn on any plotters backend, so the SVG and
//! the PNG of a figure come from the same drawing code. Text uses the DejaVu Sans font
//! embedded in the binary: no system font or library is needed.

mod bars;
mod indices;
mod lines;
mod radar;
mod stacked;
mod table;
pub mod text;

pub use bars::Bars;
pub use indices::{IndexKind, Indices};
pub use lines::{Lines, Mark, Series, Style};
pub use radar::{Polygon, Radar};
pub use stacked::{sequential, Stacked};
pub use table::Table;

use crate::error::io;
use crate::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// The font family every text element uses: the embedded DejaVu Sans, which the PNG
/// is drawn with and every layout is measured in, so that an SVG viewer with that font
/// shows the same figure (others fall back to their sans-serif).
pub const FONT: &str = "DejaVu Sans, sans-serif";

static FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The embedded font is known to parse (tested); a failure would only lose text.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES);
        let _ = plotters::style::register_font(FONT, FontStyle::Bold, FONT_BYTES);
    });
}

/// Image formats of the figures (the CLI always adds SVG: [`Format::with_svg`]).
///
/// Parsed from `svg`, `png` or `both` (any case) by [`FromStr`], or, with the `clap`
/// feature, taken by a `clap` argument as a `ValueEnum`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
pub enum Format {
    /// SVG.
    Svg,
    /// PNG (the CLI writes the SVG too).
    Png,
    /// SVG and PNG.
    Both,
}

impl Format {
    /// Whether an SVG is written.
    pub fn svg(self) -> bool {
        matches!(self, Format::Svg | Format::Both)
    }
    /// This format with SVG added (reports inline the SVGs).
    pub fn with_svg(self) -> Self {
        match self {
            Format::Png => Format::Both,
            f => f,
        }
    }
    /// Whether a PNG is written.
    pub fn png(self) -> bool {
        matches!(self, Format::Png | Format::Both)
    }
}

impl FromStr for Format {
    type Err = deasim::Error;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "svg" => Ok(Format::Svg),
            "png" => Ok(Format::Png),
            "both" => Ok(Format::Both),
            _ => Err(deasim::Error::invalid(
                "format",
                s,
                "expected svg, png or both",
            )),
        }
    }
}

/// Colour `i` of the palette (Tableau 10), so that a parameter value has the same
/// colour in every panel of its figure.
pub fn color(i: usize) -> RGBColor {
    const P: [(u8, u8, u8); 10] = [
        (31, 119, 180),
        (255, 127, 14),
        (44, 160, 44),
        (214, 39, 40),
        (148, 103, 189),
        (140, 86, 75),
        (227, 119, 194),
        (127, 127, 127),
        (188, 189, 34),
        (23, 190, 207),
    ];
    let (r, g, b) = P[i % P.len()];
    RGBColor(r, g, b)
}

/// One panel of a figure.
#[derive(Debug, Clone)]
pub enum Panel {
    /// Curves against a common x axis.
    Lines(Lines),
    /// Indicator bars per parameter value.
    Bars(Bars),
    /// A radar chart.
    Radar(Radar),
    /// A table of text.
    Table(Table),
    /// Sensitivity indices per factor.
    Indices(Indices),
    /// Horizontal bars of shares stacked by segment (a rank distribution).
    Stacked(Stacked),
}

impl Panel {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        match self {
            Panel::Lines(p) => p.draw(area),
            Panel::Bars(p) => p.draw(area),
            Panel::Radar(p) => p.draw(area),
            Panel::Table(p) => p.draw(area),
            Panel::Indices(p) => p.draw(area),
            Panel::Stacked(p) => p.draw(area),
        }
    }
}

/// A titled grid of panels.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Title over the whole figure (may be empty).
    pub title: String,
    /// Panels, filled row by row.
    pub panels: Vec<Panel>,
    /// Panels per row.
    pub columns: usize,
    /// Size of one panel in pixels.
    pub panel_size: (u32, u32),
}

const TITLE_HEIGHT: u32 = 34;

impl Figure {
    /// A figure of one panel.
    pub fn single(title: &str, panel: Panel) -> Self {
        Figure {
            title: title.to_string(),
            panels: vec![panel],
            columns: 1,
            panel_size: (900, 540),
        }
    }

    /// A grid figure.
    pub fn grid(title: &str, panels: Vec<Panel>, columns: usize) -> Self {
        Figure {
            title: title.to_string(),
            panels,
            columns: columns.max(1),
            panel_size: (700, 460),
        }
    }

    /// Pixel size of the whole figure.
    pub fn size(&self) -> (u32, u32) {
        let cols = self.columns.min(self.panels.len()).max(1) as u32;
        let rows = self.panels.len().div_ceil(self.columns).max(1) as u32;
        let title = if self.title.is_empty() {
            0
        } else {
            TITLE_HEIGHT
        };
        (self.panel_size.0 * cols, self.panel_size.1 * rows + title)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<()> {
        register_font();
        root.fill(&WHITE).map_err(err)?;
        let body = if self.title.is_empty() {
            root
        } else {
            // 10 pt on a panel, shrunk to fit the width and the title band.
            let (w, _) = self.size();
            let mut size = pt_size(10.0, self.panel_size.0).min(TITLE_HEIGHT - 4);
            while size > 10 && text::width(&self.title, f64::from(size)) > f64::from(w) - 16.0 {
                size -= 1;
            }
            root.titled(&self.title, (FONT, size).into_font().color(&BLACK))
                .map_err(err)?
        };
        let cols = self.columns.min(self.panels.len()).max(1);
        let rows = self.panels.len().div_ceil(self.columns).max(1);
        let areas = body.split_evenly((rows, cols));
        for (panel, area) in self.panels.iter().zip(&areas) {
            panel.draw(area)?;
        }
        body.present().map_err(err)?;
        Ok(())
    }

    /// The figure as an SVG document.
    pub fn to_svg(&self) -> Result<String> {
        svg_of(self)
    }

    /// The figure as a PNG file's bytes.
    pub fn to_png(&self) -> Result<Vec<u8>> {
        png_of(self)
    }

    /// Writes `stem.svg` and/or `stem.png` atomically; returns the files written.
    pub fn save(&self, stem: &Path, format: Format) -> Result<Vec<PathBuf>> {
        save_drawing(self, stem, format)
    }
}

/// A figure that draws itself on any backend, at a fixed pixel size: what
/// [`svg_of`], [`png_of`] and [`save_drawing`] render ([`Figure`] and the regime
/// figures).
pub(crate) trait Drawing {
    /// Pixel size.
    fn size(&self) -> (u32, u32);
    /// Draws onto `root` (the whole figure).
    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<()>;
}

impl Drawing for Figure {
    fn size(&self) -> (u32, u32) {
        Figure::size(self)
    }
    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<()> {
        Figure::draw(self, root)
    }
}

/// `d` as an SVG document.
pub(crate) fn svg_of<D: Drawing>(d: &D) -> Result<String> {
    let mut s = String::new();
    {
        let root =
            text::Typeset::vector(SVGBackend::with_string(&mut s, d.size())).into_drawing_area();
        d.draw(root)?;
    }
    Ok(s)
}

/// `d` as a PNG file's bytes.
pub(crate) fn png_of<D: Drawing>(d: &D) -> Result<Vec<u8>> {
    let (w, h) = d.size();
    let mut rgb = vec![255u8; w as usize * h as usize * 3];
    {
        let root =
            text::Typeset::raster(BitMapBackend::with_buffer(&mut rgb, (w, h))).into_drawing_area();
        d.draw(root)?;
    }
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header()?;
        writer.write_image_data(&rgb)?;
    }
    Ok(out)
}

/// Writes `stem.svg` and/or `stem.png` of `d` atomically; returns the files written.
pub(crate) fn save_drawing<D: Drawing>(d: &D, stem: &Path, format: Format) -> Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    if let Some(parent) = stem.parent() {
        std::fs::create_dir_all(parent).map_err(io("cannot create", parent))?;
    }
    if format.svg() {
        let p = stem.with_extension("svg");
        deasim_study::folder::write_atomic(&p, svg_of(d)?.as_bytes())?;
        files.push(p);
    }
    if format.png() {
        let p = stem.with_extension("png");
        deasim_study::folder::write_atomic(&p, &png_of(d)?)?;
        files.push(p);
    }
    Ok(files)
}

/// A drawing error as this crate's error.
fn err<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> crate::Error {
    crate::Error::Draw(e.to_string())
}

/// A label font of `size` pixels.
fn font(size: u32) -> FontDesc<'static> {
    (FONT, size).into_font()
}

/// `size`, or smaller (down to 70 % of it) until `text` fits `room` pixels: a long
/// caption or axis label stays whole inside its panel.
pub fn fit(text: &str, size: u32, room: f64) -> u32 {
    let floor = (f64::from(size) * 0.7) as u32;
    let mut s = size;
    while s > floor && text::width(text, f64::from(s)) > room {
        s -= 1;
    }
    s
}

/// Width in pixels of one panel printed at a journal's single-column width (85 mm =
/// 241 pt): the scale of every text size.
pub const COLUMN_PT: f64 = 241.0;

/// Smallest text (tick labels), in points at a single-column width.
pub const TICK_PT: f64 = 9.0;

/// The plotters font size of `pt` points on a panel `panel_width` pixels wide printed
/// at a single-column width (plotters' size s gives an em of s/1.24 px).
pub fn pt_size(pt: f64, panel_width: u32) -> u32 {
    (pt * f64::from(panel_width) / COLUMN_PT * 1.24).round() as u32
}

/// Compact number for axis ticks.
pub fn tick(v: f64) -> String {
    // Key points accumulated in floating point land near, not on, zero (−2.8e-17).
    if v.abs() < 1e-12 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        format!("{v:.1e}")
    } else {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_font_parses() {
        assert!(plotters::style::register_font("test-font", FontStyle::Normal, FONT_BYTES).is_ok());
    }

    /// Columns of a PNG holding dark ink in rows `rows`.
    fn ink_extent(png: &[u8], rows: std::ops::Range<usize>) -> (usize, usize) {
        let mut r = png::Decoder::new(std::io::Cursor::new(png))
            .read_info()
            .unwrap();
        let mut buf = vec![0; r.output_buffer_size()];
        let info = r.next_frame(&mut buf).unwrap();
        let w = info.width as usize;
        let (mut lo, mut hi) = (usize::MAX, 0);
        for y in rows {
            for x in 0..w {
                if buf[3 * (y * w + x)] < 128 {
                    lo = lo.min(x);
                    hi = hi.max(x);
                }
            }
        }
        (lo, hi)
    }

    #[test]
    fn png_text_is_as_wide_as_svg_text() {
        // The SVG's title is centred with the width a browser gives it (advances at
        // em = size/1.24); the PNG's ink must span the same columns, within the
        // side bearings of the first and last glyph.
        let title = "Effect of length L0 — VHB4910, λp = 1.6, H0 = 1 mm, V0 = 10 kV";
        let f = Figure::single(
            title,
            Panel::Table(Table {
                caption: String::new(),
                header: vec![],
                rows: vec![],
            }),
        );
        let (w, _) = f.size();
        let svg = f.to_svg().unwrap();
        let size: f64 = svg
            .split("font-size=\"")
            .nth(1)
            .and_then(|s| s.split('"').next())
            .and_then(|s| s.parse().ok())
            .unwrap();
        let expected = text::width(title, size * 1.24);
        let (lo, hi) = ink_extent(&f.to_png().unwrap(), 0..TITLE_HEIGHT as usize);
        let ink = (hi - lo) as f64;
        assert!(
            (ink - expected).abs() < 0.02 * expected + 3.0,
            "PNG ink {ink} px, SVG {expected} px"
        );
        let centre = (lo + hi) as f64 / 2.0;
        assert!((centre - f64::from(w) / 2.0).abs() < 4.0, "{centre}");
    }

    #[test]
    fn format_parses_and_rejects() {
        assert_eq!("SVG".parse::<Format>().unwrap(), Format::Svg);
        assert_eq!("both".parse::<Format>().unwrap(), Format::Both);
        let e = "jpeg".parse::<Format>().unwrap_err().to_string();
        assert!(e.contains("svg, png or both"), "{e}");
    }

    #[test]
    fn ticks_are_compact() {
        assert_eq!(tick(0.25), "0.25");
        assert_eq!(tick(2.0), "2");
        assert_eq!(tick(1.5e-5), "1.5e-5");
        assert_eq!(tick(0.0), "0");
        assert_eq!(tick(-2.8e-17), "0");
    }
}
