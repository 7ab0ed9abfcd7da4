//! Text metrics and the backend wrapper that makes the PNG of a figure look like its SVG.
//!
//! plotters writes SVG text as `<text font-size="s/1.24">`, so a font size `s` means an
//! em of e = s/1.24 px. Its own ab_glyph text drawing (used for bitmaps) scales the font
//! to a *line height* of s px instead (about 6 % larger) and places each glyph at the
//! pen position without its left side bearing, so PNG text came out with broken glyph
//! spacing ("len gth", "1 0kV"). [`Typeset`] wraps a backend and
//!
//! - measures text for layout as a browser does: the sum of the glyph advances at
//!   em e plus the pair kerning (the same numbers for SVG and PNG, so both get the same
//!   layout);
//! - on a raster backend, draws each glyph at pen position x_k = Σ_{i<k} (advance_i +
//!   kern_{i,i+1}) with its outline bounds (which include the side bearing), on the
//!   baseline SVG puts it: anchor + 0.76 em (top), + 0.5 ex (centre), − 0.5 ex (bottom),
//!   ex being the font's x-height; rotations turn about the anchor as SVG's `rotate`;
//! - on a raster backend, strokes wider than one pixel segment by segment with round
//!   joins, so that a path that turns back on itself (a degenerate radar polygon, a
//!   dense ring) grows no miter spike.

use ab_glyph::{Font, FontRef, GlyphId, PxScale, ScaleFont};
use deasim::base::math;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};
use std::sync::OnceLock;

/// The embedded font, parsed once.
fn face() -> &'static FontRef<'static> {
    static FACE: OnceLock<FontRef<'static>> = OnceLock::new();
    FACE.get_or_init(|| {
        FontRef::try_from_slice(super::FONT_BYTES).expect("the embedded font parses (tested)")
    })
}

/// The em in pixels of a plotters font size (what SVG's `font-size` gets).
pub fn em(size: f64) -> f32 {
    (size / 1.24) as f32
}

/// The ab_glyph scale (a line height) whose em is `em` pixels.
fn scale(em: f32) -> PxScale {
    let f = face();
    let upem = f.units_per_em().unwrap_or(2048.0);
    PxScale::from(em * f.height_unscaled() / upem)
}

/// The font's x-height as a fraction of the em (from the outline of "x").
fn x_height() -> f32 {
    static XH: OnceLock<f32> = OnceLock::new();
    *XH.get_or_init(|| {
        let f = face();
        let upem = f.units_per_em().unwrap_or(2048.0);
        // "x" stands on the baseline: its height is the x-height, whichever way
        // the outline's y axis points.
        f.outline(f.glyph_id('x'))
            .map_or(0.55, |o| (o.bounds.max.y - o.bounds.min.y).abs() / upem)
    })
}

/// Pen positions (glyph, x from the text's start) and the total advance of `text`
/// at font size `size`.
pub fn layout(text: &str, size: f64) -> (Vec<(GlyphId, f32)>, f32) {
    let f = face().as_scaled(scale(em(size)));
    let mut x = 0.0f32;
    let mut prev: Option<GlyphId> = None;
    let mut out = Vec::with_capacity(text.len());
    for c in text.chars() {
        let g = f.glyph_id(c);
        if let Some(p) = prev {
            x += f.kern(p, g);
        }
        out.push((g, x));
        x += f.h_advance(g);
        prev = Some(g);
    }
    (out, x)
}

/// Width in pixels of `text` at font size `size`.
pub fn width(text: &str, size: f64) -> f64 {
    f64::from(layout(text, size).1)
}

/// A backend whose text is measured (and, for a raster, drawn and stroked) as above.
pub struct Typeset<B> {
    inner: B,
    raster: bool,
}

impl<B> Typeset<B> {
    /// Wraps a vector backend (text drawn by it, measured here).
    pub fn vector(inner: B) -> Self {
        Typeset {
            inner,
            raster: false,
        }
    }
    /// Wraps a raster backend (text drawn and measured here).
    pub fn raster(inner: B) -> Self {
        Typeset {
            inner,
            raster: true,
        }
    }
}

/// The pixels (x, y relative to the anchor, coverage) of `text` drawn as SVG would.
pub fn raster_text(text: &str, size: f64, h: HPos, v: VPos) -> Vec<(i32, i32, f32)> {
    let e = em(size);
    let (glyphs, w) = layout(text, size);
    let dx = match h {
        HPos::Left => 0.0,
        HPos::Center => -w / 2.0,
        HPos::Right => -w,
    };
    let baseline = match v {
        VPos::Top => 0.76 * e,
        VPos::Center => 0.5 * x_height() * e,
        VPos::Bottom => -0.5 * x_height() * e,
    };
    let sc = scale(e);
    let mut out = Vec::new();
    for (g, x) in glyphs {
        let glyph = g.with_scale_and_position(sc, ab_glyph::point(dx + x, baseline));
        if let Some(o) = face().outline_glyph(glyph) {
            let b = o.px_bounds();
            o.draw(|px, py, c| {
                if c > 0.0 {
                    out.push((b.min.x as i32 + px as i32, b.min.y as i32 + py as i32, c));
                }
            });
        }
    }
    out
}

impl<B: DrawingBackend> DrawingBackend for Typeset<B> {
    type ErrorType = B::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }
    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.ensure_prepared()
    }
    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.present()
    }
    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_pixel(point, color)
    }
    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_line(from, to, style)
    }
    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }
    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let w = style.stroke_width();
        if !self.raster || w <= 1 {
            return self.inner.draw_path(path, style);
        }
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let mut pts: Vec<BackendCoord> = path.into_iter().collect();
        pts.dedup();
        let r = f64::from(w) / 2.0;
        for s in pts.windows(2) {
            let (a, b) = (s[0], s[1]);
            let (dx, dy) = (f64::from(b.0 - a.0), f64::from(b.1 - a.1));
            let len = math::hypot(dx, dy);
            let (nx, ny) = (-dy / len * r, dx / len * r);
            let off = |p: BackendCoord, k: f64| {
                (
                    (f64::from(p.0) + k * nx).round() as i32,
                    (f64::from(p.1) + k * ny).round() as i32,
                )
            };
            self.inner.fill_polygon(
                [off(a, 1.0), off(b, 1.0), off(b, -1.0), off(a, -1.0)],
                &color,
            )?;
        }
        if w > 2 {
            for p in pts.iter().skip(1).take(pts.len().saturating_sub(2)) {
                self.inner
                    .draw_circle(*p, (w / 2).saturating_sub(1), &color, true)?;
            }
        }
        Ok(())
    }
    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_circle(center, radius, style, fill)
    }
    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.fill_polygon(vert, style)
    }
    fn draw_text<T: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &T,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        if !self.raster {
            return self.inner.draw_text(text, style, pos);
        }
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let anchor = style.anchor();
        let trans = style.transform();
        let (w, h) = self.get_size();
        for (x, y, c) in raster_text(text, style.size(), anchor.h_pos, anchor.v_pos) {
            let (x, y) = trans.transform(x, y);
            let (x, y) = (pos.0 + x, pos.1 + y);
            if x >= 0 && y >= 0 && (x as u32) < w && (y as u32) < h {
                let px = BackendColor {
                    alpha: color.alpha * f64::from(c.min(1.0)),
                    rgb: color.rgb,
                };
                self.inner.draw_pixel((x, y), px)?;
            }
        }
        Ok(())
    }
    fn estimate_text_size<T: BackendTextStyle>(
        &self,
        text: &str,
        style: &T,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        Ok((
            width(text, style.size()).ceil() as u32,
            em(style.size()) as u32,
        ))
    }
    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.blit_bitmap(pos, size, src)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Columns holding ink of a raster text.
    fn ink_columns(px: &[(i32, i32, f32)]) -> Vec<i32> {
        let mut c: Vec<i32> = px.iter().filter(|p| p.2 > 0.3).map(|p| p.0).collect();
        c.sort_unstable();
        c.dedup();
        c
    }

    #[test]
    fn each_glyph_keeps_its_side_bearing() {
        // At a large size the bearing is many pixels: "l" then "0" must leave the
        // gap the font designs (advance of "l" + bearing of "0" − ink end of "l"),
        // which plotters' own drawing loses ("1 0kV").
        let size = 124.0; // em = 100 px
        let f = face().as_scaled(scale(em(size)));
        let (l, zero) = (f.glyph_id('l'), f.glyph_id('0'));
        let lsb0 = f.h_side_bearing(zero);
        let lsb_l = f.h_side_bearing(l);
        let px = raster_text("l0", size, HPos::Left, VPos::Top);
        let cols = ink_columns(&px);
        let first = *cols.first().unwrap();
        assert!((first as f32 - lsb_l).abs() <= 1.5, "{first} vs {lsb_l}");
        // The first ink column of "0": after the gap.
        let gap_start = cols.windows(2).find(|w| w[1] > w[0] + 1).unwrap();
        let zero_start = gap_start[1] as f32;
        let expected = f.h_advance(l) + f.kern(l, zero) + lsb0;
        assert!(
            (zero_start - expected).abs() <= 1.5,
            "0 starts at {zero_start}, expected {expected}"
        );
    }

    #[test]
    fn text_is_measured_at_the_svg_em() {
        // SVG draws font size s with an em of s/1.24: DejaVu's "0" advances 0.636 em.
        let w = width("0000000000", 124.0);
        assert!((w - 10.0 * 0.636 * 100.0).abs() < 1.0, "{w}");
        // The ink of a centred raster text is centred on the anchor.
        let px = raster_text("VHB4910", 40.0, HPos::Center, VPos::Center);
        let cols = ink_columns(&px);
        let (a, b) = (cols[0], *cols.last().unwrap());
        assert!((a + b).abs() <= 3, "{a}..{b}");
    }

    #[test]
    fn centred_text_is_centred_on_the_anchor_vertically() {
        // SVG's dy = 0.5ex for a centred anchor: the ink of "x" spans the x-height
        // with its middle on the anchor.
        assert!((x_height() - 0.545).abs() < 0.02, "{}", x_height());
        let px = raster_text("xxxx", 124.0, HPos::Left, VPos::Center);
        let (lo, hi) = px
            .iter()
            .filter(|p| p.2 > 0.5)
            .fold((i32::MAX, i32::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
        assert!((lo + hi).abs() <= 3, "{lo}..{hi}");
    }

    #[test]
    fn x_advance_is_monotone_and_sums_advances() {
        let (g, w) = layout("len gth VHB4910 10kV", 16.0);
        assert!(g.windows(2).all(|p| p[1].1 > p[0].1));
        assert!(w > g.last().unwrap().1);
    }
}
