//! Text tables drawn as figures (the ranking of Fig. 10h and Fig. 11).

use super::{err, font, pt_size};
use crate::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

/// A table: header and rows of text cells.
#[derive(Debug, Clone, Default)]
pub struct Table {
    /// Caption of the panel.
    pub caption: String,
    /// Column headers.
    pub header: Vec<String>,
    /// Rows of cells.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    pub(super) fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let pw = area.dim_in_pixel().0;
        let body = area
            .titled(&self.caption, font(pt_size(9.5, pw)).color(&BLACK))
            .map_err(err)?;
        let (w, h) = body.dim_in_pixel();
        let cols = self.header.len().max(1);
        // Column widths in proportion to the longest cell of each column.
        let widths: Vec<usize> = (0..cols)
            .map(|j| {
                std::iter::once(&self.header)
                    .chain(&self.rows)
                    .filter_map(|r| r.get(j))
                    .map(|c| c.chars().count())
                    .max()
                    .unwrap_or(1)
                    .max(3)
            })
            .collect();
        let total: usize = widths.iter().sum();
        let usable = f64::from(w.saturating_sub(24));
        let mut xs = vec![12i32];
        for wj in &widths {
            let last = *xs.last().expect("non-empty");
            xs.push(last + (usable * *wj as f64 / total as f64) as i32);
        }
        // 9 pt text, smaller only when the rows or the widest column would not fit.
        let mut text_size = pt_size(9.0, pw);
        let fits = |size: u32| {
            let line = f64::from(size) / 1.24 * 1.5;
            let rows_fit = line * (self.rows.len() + 1) as f64 + 14.0 <= f64::from(h);
            let cols_fit = (0..cols).all(|j| {
                let room = f64::from(xs[j + 1] - xs[j]) - 8.0;
                std::iter::once(&self.header)
                    .chain(&self.rows)
                    .filter_map(|r| r.get(j))
                    .all(|c| super::text::width(c, f64::from(size)) <= room)
            });
            rows_fit && cols_fit
        };
        while text_size > 12 && !fits(text_size) {
            text_size -= 1;
        }
        let line_h = (f64::from(text_size) / 1.24 * 1.5).round() as i32;
        let mut y = 10;
        for (j, cell) in self.header.iter().enumerate() {
            body.draw(&Text::new(
                cell.clone(),
                (xs[j], y),
                // Not bold: the PNG has the regular face only, and SVG and PNG must match.
                font(text_size),
            ))
            .map_err(err)?;
        }
        y += line_h;
        body.draw(&PathElement::new(
            vec![(12, y - 4), (w as i32 - 12, y - 4)],
            BLACK.stroke_width(1),
        ))
        .map_err(err)?;
        for (i, row) in self.rows.iter().enumerate() {
            if i % 2 == 1 {
                body.draw(&Rectangle::new(
                    [(12, y - 3), (w as i32 - 12, y + line_h - 5)],
                    RGBColor(244, 244, 244).filled(),
                ))
                .map_err(err)?;
            }
            for (j, cell) in row.iter().enumerate().take(cols) {
                body.draw(&Text::new(cell.clone(), (xs[j], y), font(text_size)))
                    .map_err(err)?;
            }
            y += line_h;
        }
        Ok(())
    }
}
