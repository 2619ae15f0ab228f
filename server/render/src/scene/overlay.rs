//! The 2D overlay's primitives: quads in pixels from the top-left, and text
//! in the bitmap font as the quads of its lit pixels.

use super::{OverlayVertex, SceneBuilder};
use crate::color::Rgba;
use crate::font;

impl SceneBuilder {
    /// A quad from (`x0`, `y0`) to (`x1`, `y1`), px, colour `c0` on its left
    /// edge and `c1` on its right.
    pub(super) fn rect(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, c0: Rgba, c1: Rgba) {
        // c0 on the left edge, c1 on the right (horizontal gradients).
        let v = |x: f64, y: f64, c: Rgba| OverlayVertex {
            pos_px: [x as f32, y as f32],
            color: c,
        };
        self.overlay.extend_from_slice(&[
            v(x0, y0, c0),
            v(x1, y0, c1),
            v(x1, y1, c1),
            v(x0, y0, c0),
            v(x1, y1, c1),
            v(x0, y1, c0),
        ]);
    }

    /// `s` in the bitmap font, its top-left corner at (`x`, `y`), `px` pixels
    /// a font pixel, colour `c`.
    pub(super) fn text(&mut self, s: &str, x: f64, y: f64, px: f64, c: Rgba) {
        let rects = self.glyph_rects(s);
        for &(r0, r1, c0, c1) in &rects {
            let (x0, y0) = (x + f64::from(c0) * px, y + f64::from(r0) * px);
            let (x1, y1) = (x + f64::from(c1 + 1) * px, y + f64::from(r1 + 1) * px);
            self.rect(x0, y0, x1, y1, c, c);
        }
        self.text_rects = rects;
    }

    /// `s` turned 90° counter-clockwise (reading upwards, the tops of the
    /// letters to the left, as a vertical axis label), the bottom-left
    /// corner of its box at (`x`, `y`): `GLYPH_H · px` wide, its text width
    /// · `px` high.
    pub(super) fn text_up(&mut self, s: &str, x: f64, y: f64, px: f64, c: Rgba) {
        let rects = self.glyph_rects(s);
        for &(r0, r1, c0, c1) in &rects {
            let (x0, x1) = (x + f64::from(r0) * px, x + f64::from(r1 + 1) * px);
            let (y0, y1) = (y - f64::from(c1 + 1) * px, y - f64::from(c0) * px);
            self.rect(x0, y0, x1, y1, c, c);
        }
        self.text_rects = rects;
    }

    /// The rectangles of lit glyph pixels of `s` (first row, last row, first
    /// col, last col), in glyph pixels; give the vector back to
    /// `self.text_rects` when done (it is reused).
    fn glyph_rects(&mut self, s: &str) -> Vec<(u32, u32, u32, u32)> {
        // One quad per rectangle of lit glyph pixels: horizontal runs, merged
        // down while the run below spans the same columns (glyph columns never
        // overlap, so a match is always within the same glyph).
        let mut rects = std::mem::take(&mut self.text_rects);
        rects.clear();
        font::for_each_pixel(s, |col, row| match rects.last_mut() {
            Some(r) if r.1 == row && r.3 + 1 == col => r.3 = col,
            _ => rects.push((row, row, col, col)),
        });
        // (first row, last row, first col, last col), in row order per glyph.
        let mut merged = 0;
        for i in 0..rects.len() {
            let r = rects[i];
            match rects[..merged]
                .iter()
                .rposition(|m| m.1 + 1 == r.0 && m.2 == r.2 && m.3 == r.3)
            {
                Some(j) => rects[j].1 = r.1,
                None => {
                    rects[merged] = r;
                    merged += 1;
                }
            }
        }
        rects.truncate(merged);
        rects
    }

    /// A quadrilateral with corners `p` (in order around it), px, and a
    /// colour per corner (interpolated).
    pub(super) fn quad(&mut self, p: [[f64; 2]; 4], c: [Rgba; 4]) {
        let v = |k: usize| OverlayVertex {
            pos_px: [p[k][0] as f32, p[k][1] as f32],
            color: c[k],
        };
        self.overlay
            .extend_from_slice(&[v(0), v(1), v(2), v(0), v(2), v(3)]);
    }

    /// A straight line from `a` to `b`, px, `width` px wide, its square
    /// ends extended by half the width (so segments joined end to end leave
    /// no notch), antialiased: the core opaque, then a 1-px fringe on both
    /// long sides whose alpha falls linearly to 0 (the coverage of a pixel
    /// centre at that distance from the edge).
    pub(super) fn line(&mut self, a: [f64; 2], b: [f64; 2], width: f64, c: Rgba) {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len = dx.hypot(dy);
        if len.is_nan() || len <= 1e-9 || width.is_nan() || width <= 0.0 {
            return;
        }
        let (ux, uy) = (dx / len, dy / len);
        let (nx, ny) = (-uy, ux);
        let e = 0.5 * width;
        let (a, b) = (
            [a[0] - ux * e, a[1] - uy * e],
            [b[0] + ux * e, b[1] + uy * e],
        );
        let at = |p: [f64; 2], off: f64| [p[0] + nx * off, p[1] + ny * off];
        let core = (e - 0.5).max(0.0);
        let edge = [c[0], c[1], c[2], 0.0];
        // Narrower than a pixel: the coverage scales the opacity instead.
        let inner = if e < 0.5 {
            [c[0], c[1], c[2], c[3] * (2.0 * e) as f32]
        } else {
            c
        };
        if core > 0.0 {
            self.quad(
                [at(a, -core), at(b, -core), at(b, core), at(a, core)],
                [c; 4],
            );
        }
        for side in [-1.0, 1.0] {
            let (o0, o1) = (side * core, side * (core + 1.0));
            self.quad(
                [at(a, o0), at(b, o0), at(b, o1), at(a, o1)],
                [inner, inner, edge, edge],
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::RenderResult;

    #[test]
    fn text_quads_cover_exactly_the_glyph_pixels() -> RenderResult<()> {
        let text = "0123456789 -.E ALT M";
        let mut sb = SceneBuilder::new()?;
        sb.text(text, 0.0, 0.0, 1.0, [1.0; 4]);
        let mut want = std::collections::BTreeSet::new();
        let mut runs = 0;
        let mut last = None;
        font::for_each_pixel(text, |col, row| {
            want.insert((col, row));
            if last != Some((col.wrapping_sub(1), row)) {
                runs += 1;
            }
            last = Some((col, row));
        });
        let mut got = std::collections::BTreeSet::new();
        for quad in sb.overlay.chunks_exact(6) {
            let (x0, y0) = (quad[0].pos_px[0] as u32, quad[0].pos_px[1] as u32);
            let (x1, y1) = (quad[2].pos_px[0] as u32, quad[2].pos_px[1] as u32);
            for row in y0..y1 {
                for col in x0..x1 {
                    assert!(got.insert((col, row)), "quads overlap at {col},{row}");
                }
            }
        }
        assert_eq!(got, want);
        // Vertical strokes merged: fewer quads than horizontal runs.
        let quads = sb.overlay.len() / 6;
        assert!(quads * 10 < runs * 7, "{quads} quads for {runs} runs");
        Ok(())
    }
}
