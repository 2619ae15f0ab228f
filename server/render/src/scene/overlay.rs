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
        for &(r0, r1, c0, c1) in &rects[..merged] {
            let (x0, y0) = (x + f64::from(c0) * px, y + f64::from(r0) * px);
            let (x1, y1) = (x + f64::from(c1 + 1) * px, y + f64::from(r1 + 1) * px);
            self.rect(x0, y0, x1, y1, c, c);
        }
        self.text_rects = rects;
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
