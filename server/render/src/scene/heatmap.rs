//! The overlay of a heat map figure (`crate::figure`): white paper, the
//! cells, the contour, the axes' frame, ticks and labels, the marker, the
//! colour bar, the title and the legend, all 2D quads in pixels drawn by
//! the overlay pipeline (no meshes, no ground).

use super::{Globals, SceneBuilder};
use crate::color::{Rgba, srgb8, viridis};
use crate::figure::{HeatmapFigure, HeatmapLayout, Tick, text_w};
use crate::font;

/// Cells outside the mask.
pub(crate) fn out_of_mask_grey() -> Rgba {
    srgb8(190, 190, 190, 1.0)
}

/// Cells in the mask without a value.
fn no_value_grey() -> Rgba {
    srgb8(232, 232, 232, 1.0)
}

/// Text, frame and ticks.
fn ink() -> Rgba {
    srgb8(20, 20, 24, 1.0)
}

/// The marker's cross.
pub(crate) fn marker_red() -> Rgba {
    srgb8(214, 39, 40, 1.0)
}

/// Segments of the colour bar's gradient.
const BAR_SEGMENTS: u32 = 64;

impl SceneBuilder {
    /// Builds the figure `fig` laid out by `layout` (both validated) as the
    /// scene's overlay; the scene has no meshes and no ground.
    pub(crate) fn heatmap(&mut self, fig: &HeatmapFigure, layout: &HeatmapLayout) {
        self.mesh_vertices.clear();
        self.mesh_indices.clear();
        self.open_indices.clear();
        self.closed_index_count = 0;
        self.overlay.clear();
        self.draw_ground = false;
        self.globals = Globals::overlay_only(fig.size);
        let (w, h) = (f64::from(fig.size.width), f64::from(fig.size.height));
        let white = [1.0; 4];
        self.rect(0.0, 0.0, w, h, white, white);

        self.cells(fig, layout);
        self.contour(fig, layout);
        self.frame(layout.plot, layout.line_w);
        self.axis_ticks(layout);
        if let Some((at, label)) = &fig.marker {
            self.marker(layout, *at, label);
        }
        self.color_bar(layout);

        for l in [&layout.title, &layout.x_label, &layout.legend] {
            for (s, [x, y]) in &l.lines {
                self.text(s, *x, *y, l.px, ink());
            }
        }
        for l in [&layout.y_label, &layout.color_label] {
            for (s, [x, y]) in &l.lines {
                self.text_up(s, *x, *y, l.px, ink());
            }
        }
    }

    fn cells(&mut self, fig: &HeatmapFigure, layout: &HeatmapLayout) {
        for iy in 0..fig.ny {
            for ix in 0..fig.nx {
                let k = iy * fig.nx + ix;
                let c = match (fig.mask[k], fig.values[k]) {
                    (false, _) => out_of_mask_grey(),
                    (true, None) => no_value_grey(),
                    (true, Some(v)) => viridis(layout.color_fraction(v)),
                };
                let [x0, y0, x1, y1] = layout.cell_rect(ix, iy);
                if x1 > x0 && y1 > y0 {
                    self.rect(x0, y0, x1, y1, c, c);
                }
            }
        }
    }

    /// The contour: a white casing under every segment first, then the
    /// black line, so the casing never covers the line where segments meet.
    fn contour(&mut self, fig: &HeatmapFigure, layout: &HeatmapLayout) {
        let p = layout.px;
        let core = 1.25 * p + 0.5;
        let casing = core + 1.5 * p;
        let segs: Vec<([f64; 2], [f64; 2])> = fig
            .contour
            .iter()
            .filter_map(|[a, b]| {
                clip_to(
                    layout.pixel_of(a[0], a[1]),
                    layout.pixel_of(b[0], b[1]),
                    layout.plot,
                )
            })
            .collect();
        let halo = [1.0, 1.0, 1.0, 0.9];
        for &(a, b) in &segs {
            self.line(a, b, casing, halo);
        }
        for &(a, b) in &segs {
            self.line(a, b, core, ink());
        }
    }

    /// A frame `lw` px wide just outside `r` (x0, y0, x1, y1).
    fn frame(&mut self, r: [f64; 4], lw: f64) {
        let [x0, y0, x1, y1] = r;
        let c = ink();
        self.rect(x0 - lw, y0 - lw, x1 + lw, y0, c, c);
        self.rect(x0 - lw, y1, x1 + lw, y1 + lw, c, c);
        self.rect(x0 - lw, y0, x0, y1, c, c);
        self.rect(x1, y0, x1 + lw, y1, c, c);
    }

    fn axis_ticks(&mut self, layout: &HeatmapLayout) {
        let [x0, y0, x1, y1] = layout.plot;
        let (p, lw) = (layout.px, layout.line_w);
        let gh = f64::from(font::GLYPH_H) * p;
        let c = ink();
        let len = |t: &Tick| {
            if t.major {
                layout.tick_len
            } else {
                (0.6 * layout.tick_len).round()
            }
        };
        for t in &layout.x_ticks {
            let x = (x0 + t.frac * (x1 - x0) - 0.5 * lw).round();
            let bottom = y1 + lw;
            self.rect(x, bottom, x + lw, bottom + len(t), c, c);
            if let Some(l) = &t.label {
                let tw = text_w(l, p);
                let lx = (x + 0.5 * lw - 0.5 * tw).round();
                self.text(l, lx, y1 + layout.tick_len + 2.0 * p, p, c);
            }
        }
        for t in &layout.y_ticks {
            let y = (y1 - t.frac * (y1 - y0) - 0.5 * lw).round();
            let left = x0 - lw;
            self.rect(left - len(t), y, left, y + lw, c, c);
            if let Some(l) = &t.label {
                let tw = text_w(l, p);
                let lx = x0 - layout.tick_len - 2.0 * p - tw;
                self.text(l, lx.round(), (y + 0.5 * lw - 0.5 * gh).round(), p, c);
            }
        }
    }

    /// The marker: a red cross with a white casing, its label beside it on
    /// a white panel (to the left when it would leave the plot). Not drawn
    /// outside the plot.
    fn marker(&mut self, layout: &HeatmapLayout, at: [f64; 2], label: &str) {
        let [x0, y0, x1, y1] = layout.plot;
        let [mx, my] = layout.pixel_of(at[0], at[1]);
        if !(x0..=x1).contains(&mx) || !(y0..=y1).contains(&my) {
            return;
        }
        let p = layout.px;
        let arm = 5.0 * p;
        let core = 1.25 * p + 0.5;
        let casing = core + 1.5 * p;
        let halo = [1.0, 1.0, 1.0, 0.9];
        let arms = [
            ([mx - arm, my], [mx + arm, my]),
            ([mx, my - arm], [mx, my + arm]),
        ];
        for (a, b) in arms {
            self.line(a, b, casing, halo);
        }
        for (a, b) in arms {
            self.line(a, b, core, marker_red());
        }
        if label.is_empty() {
            return;
        }
        let gh = f64::from(font::GLYPH_H) * p;
        let tw = text_w(label, p);
        let gap = arm + 2.0 * p;
        let lx = if mx + gap + tw + p <= x1 {
            mx + gap
        } else {
            mx - gap - tw
        };
        let ly = (my - gap - gh).max(y0 + p);
        let (lx, ly) = (lx.round(), ly.round());
        let panel = [1.0, 1.0, 1.0, 0.85];
        self.rect(lx - p, ly - p, lx + tw + p, ly + gh + p, panel, panel);
        self.text(label, lx, ly, p, ink());
    }

    /// The colour bar: viridis from the lowest value (bottom) to the
    /// highest, framed, ticks and labels on its right.
    fn color_bar(&mut self, layout: &HeatmapLayout) {
        let [bx0, by0, bx1, by1] = layout.color_bar;
        for i in 0..BAR_SEGMENTS {
            let s0 = f64::from(i) / f64::from(BAR_SEGMENTS);
            let s1 = f64::from(i + 1) / f64::from(BAR_SEGMENTS);
            let (ya, yb) = (by1 - s0 * (by1 - by0), by1 - s1 * (by1 - by0));
            let (c0, c1) = (viridis(s0), viridis(s1));
            self.quad(
                [[bx0, ya], [bx1, ya], [bx1, yb], [bx0, yb]],
                [c0, c0, c1, c1],
            );
        }
        let (p, lw) = (layout.px, layout.line_w);
        self.frame(layout.color_bar, lw);
        let gh = f64::from(font::GLYPH_H) * p;
        let c = ink();
        for t in &layout.bar_ticks {
            let y = (by1 - t.frac * (by1 - by0) - 0.5 * lw).round();
            self.rect(bx1 + lw, y, bx1 + lw + layout.tick_len, y + lw, c, c);
            if let Some(l) = &t.label {
                let lx = bx1 + layout.tick_len + 2.0 * p;
                self.text(l, lx.round(), (y + 0.5 * lw - 0.5 * gh).round(), p, c);
            }
        }
    }
}

/// The part of segment `a`–`b` inside `r` (x0, y0, x1, y1), if any
/// (Liang–Barsky).
fn clip_to(a: [f64; 2], b: [f64; 2], r: [f64; 4]) -> Option<([f64; 2], [f64; 2])> {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (q, d) in [
        (a[0] - r[0], -dx),
        (r[2] - a[0], dx),
        (a[1] - r[1], -dy),
        (r[3] - a[1], dy),
    ] {
        if d == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / d;
            if d < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then(|| {
        (
            [a[0] + t0 * dx, a[1] + t0 * dy],
            [a[0] + t1 * dx, a[1] + t1 * dy],
        )
    })
}

#[cfg(test)]
mod tests {
    use super::clip_to;

    #[test]
    fn segments_are_clipped_to_the_plot() {
        let r = [0.0, 0.0, 10.0, 10.0];
        assert_eq!(
            clip_to([5.0, 5.0], [6.0, 6.0], r),
            Some(([5.0, 5.0], [6.0, 6.0]))
        );
        assert_eq!(
            clip_to([-5.0, 5.0], [15.0, 5.0], r),
            Some(([0.0, 5.0], [10.0, 5.0]))
        );
        assert_eq!(clip_to([-5.0, -1.0], [15.0, -1.0], r), None);
        assert_eq!(clip_to([11.0, 0.0], [20.0, 9.0], r), None);
    }
}
