//! The ground grid's scale: the n1 and n2 values of the grid lines along
//! the edges of the data's footprint, and the altitude pole with its ticks
//! and values, placed clear of each other and of the legend.

use super::numbers::format_number;
use super::{SceneBuilder, SceneSpec};
use crate::camera::{self, Bounds, Camera};
use crate::color::srgb8;
use crate::font;
use crate::math::{M4, V3, v3};
use crate::request::{CameraPreset, CameraSpec};

/// The ground grid as the scale labels need it.
#[derive(Debug, Clone, Copy)]
pub(super) struct GroundScale {
    /// (n1_min, n2_min, n1_max, n2_max), m.
    pub rect: (f64, f64, f64, f64),
    /// Whether to print the n1 values and the n2 values of the grid lines
    /// (a side view shows only the axis across the image).
    pub labels: (bool, bool),
    /// Grid lines just outside the data's footprint (same layout), where
    /// scale numbers and the altitude pole go.
    pub label_rect: (f64, f64, f64, f64),
    /// Top of the altitude scale, m.
    pub z_max: f64,
    /// Grid spacing, m.
    pub step: f64,
    /// Text pixel size, px.
    pub px: f64,
    /// A box (x0, y0, x1, y1) in pixels labels must not overlap (the legend).
    pub keep_clear: Option<(f64, f64, f64, f64)>,
}

impl GroundScale {
    /// The scale of the grid of spacing `step` over `ground_rect` under the
    /// data's `bounds`, its text `px` pixels a font pixel, clear of `keep_clear`.
    pub fn new(
        spec: &SceneSpec,
        bounds: &Bounds,
        ground_rect: (f64, f64, f64, f64),
        step: f64,
        px: f64,
        keep_clear: Option<(f64, f64, f64, f64)>,
    ) -> GroundScale {
        GroundScale {
            rect: ground_rect,
            labels: if !matches!(spec.camera, CameraSpec::Preset(CameraPreset::Side)) {
                (true, true)
            } else if camera::side_looks_along_n1(bounds) {
                (false, true)
            } else {
                (true, false)
            },
            label_rect: (
                (bounds.min.x / step).floor() * step,
                (bounds.min.y / step).floor() * step,
                (bounds.max.x / step).ceil() * step,
                (bounds.max.y / step).ceil() * step,
            ),
            z_max: bounds.max.z,
            step,
            px,
            keep_clear,
        }
    }
}

impl SceneBuilder {
    /// The grid's scale numbers and the altitude pole (`vp` projects N to
    /// clip space).
    pub(super) fn scale_labels(
        &mut self,
        vp: &M4,
        spec: &SceneSpec,
        ground: &GroundScale,
        cam: &Camera,
    ) {
        let (w, h) = (f64::from(spec.size.width), f64::from(spec.size.height));
        let (gx0, gy0, gx1, gy1) = ground.rect;
        let GroundScale {
            z_max,
            step,
            px,
            keep_clear,
            ..
        } = *ground;
        let ink = srgb8(70, 74, 84, 1.0);
        let th = f64::from(font::GLYPH_H) * px;
        let project = |p: V3| -> Option<(f64, f64)> {
            let c = vp.transform_point4(p);
            (c[3] > 1e-6).then(|| ((c[0] / c[3] * 0.5 + 0.5) * w, (0.5 - c[1] / c[3] * 0.5) * h))
        };
        let inside = |b: &(f64, f64, f64, f64)| b.0 >= 0.0 && b.1 >= 0.0 && b.2 <= w && b.3 <= h;
        // Candidate labels (top-left corner, text) at the end of each grid
        // line on one edge of the data's footprint, set outwards from the
        // footprint's centre on screen (below, above, left or right).
        let (lx0, ly0, lx1, ly1) = ground.label_rect;
        let centre = project(v3(0.5 * (lx0 + lx1), 0.5 * (ly0 + ly1), 0.0));
        let labels_along =
            |points: &mut dyn Iterator<Item = (V3, String)>| -> Vec<(f64, f64, String)> {
                points
                    .filter_map(|(p, label)| {
                        let (sx, sy) = project(p)?;
                        let tw = f64::from(font::text_width(&label)) * px;
                        let (dx, dy) = centre.map_or((0.0, 1.0), |(cx, cy)| (sx - cx, sy - cy));
                        let gap = 3.0 * px;
                        let (x0, y0) = if dx.abs() > 1.5 * dy.abs() {
                            let x0 = if dx < 0.0 { sx - tw - gap } else { sx + gap };
                            (x0, sy - 0.5 * th)
                        } else {
                            let y0 = if dy < 0.0 { sy - th - gap } else { sy + gap };
                            (sx - 0.5 * tw, y0)
                        };
                        inside(&(x0, y0, x0 + tw, y0 + th)).then_some((x0, y0, label))
                    })
                    .collect()
            };
        let nx = ((gx1 - gx0) / step).round() as i64;
        let ny = ((gy1 - gy0) / step).round() as i64;
        let xs = |edge_y: f64| {
            (0..=nx).map(move |i| {
                let x = gx0 + step * i as f64;
                (v3(x, edge_y, 0.0), format_number(x, step))
            })
        };
        let ys = |edge_x: f64| {
            (0..=ny).map(move |j| {
                let y = gy0 + step * j as f64;
                (v3(edge_x, y, 0.0), format_number(y, step))
            })
        };
        // Prefer the edge nearer the camera unless the far one shows many more labels.
        let best = |near: Vec<(f64, f64, String)>, far: Vec<(f64, f64, String)>| {
            if 2 * far.len() > 3 * near.len() {
                far
            } else {
                near
            }
        };
        let near_first = |a: f64, b: f64, eye: f64| {
            if (eye - a).abs() <= (eye - b).abs() {
                (a, b)
            } else {
                (b, a)
            }
        };
        let (ny_edge, fy_edge) = near_first(ly0, ly1, cam.eye.y);
        let (nx_edge, fx_edge) = near_first(lx0, lx1, cam.eye.x);
        let mut all = Vec::new();
        if ground.labels.0 {
            all = best(
                labels_along(&mut xs(ny_edge)),
                labels_along(&mut xs(fy_edge)),
            );
        }
        let top = matches!(spec.camera, CameraSpec::Preset(CameraPreset::Top));
        if ground.labels.1 {
            all.extend(best(
                labels_along(&mut ys(nx_edge)),
                labels_along(&mut ys(fx_edge)),
            ));
        }
        // Altitude scale: a pole at a back-left corner of the data's footprint.
        // Its labels take precedence over the ground's where they overlap.
        let mut pole_labels: Vec<(f64, f64, String)> = Vec::new();
        if !top && z_max > 0.5 * step {
            let corners = [
                v3(lx0, ly0, 0.0),
                v3(lx1, ly0, 0.0),
                v3(lx0, ly1, 0.0),
                v3(lx1, ly1, 0.0),
            ];
            // Of the two corners leftmost on screen, the farther from the camera.
            let sx = |p: V3| project(p).map_or(f64::INFINITY, |s| s.0);
            let mut by_x: Vec<V3> = corners.to_vec();
            by_x.sort_by(|a, b| sx(*a).total_cmp(&sx(*b)));
            let dist = |p: V3| (p - cam.eye).length();
            let base = if dist(by_x[0]) >= dist(by_x[1]) {
                by_x[0]
            } else {
                by_x[1]
            };
            let nz = (z_max / step + 1e-6).floor() as i64;
            let top_p = base + v3(0.0, 0.0, step * nz as f64);
            self.pole(base, top_p, 0.012 * step);
            for k in 0..=nz {
                let z = step * k as f64;
                let Some((px0, py0)) = project(base + v3(0.0, 0.0, z)) else {
                    continue;
                };
                let label = format_number(z, step);
                let tw = f64::from(font::text_width(&label)) * px;
                let (x0, y0) = (px0 - tw - 5.0 * px, py0 - 0.5 * th);
                self.rect(
                    px0 - 3.0 * px,
                    py0 - 0.5 * px,
                    px0 + 3.0 * px,
                    py0 + 0.5 * px,
                    ink,
                    ink,
                );
                if inside(&(x0, y0, x0 + tw, y0 + th)) {
                    pole_labels.push((x0, y0, label));
                }
            }
        }
        let mut placed: Vec<(f64, f64, f64, f64)> = keep_clear.into_iter().collect();
        for (x0, y0, label) in pole_labels.into_iter().chain(all) {
            let tw = f64::from(font::text_width(&label)) * px;
            let bx = (x0 - 2.0 * px, y0 - px, x0 + tw + 2.0 * px, y0 + th + px);
            if placed
                .iter()
                .any(|o| bx.0 < o.2 && o.0 < bx.2 && bx.1 < o.3 && o.1 < bx.3)
            {
                continue;
            }
            placed.push(bx);
            self.text(&label, x0, y0, px, ink);
        }
    }

    /// A thin grey vertical pole (altitude scale) from `a` to `b`.
    fn pole(&mut self, a: V3, b: V3, radius: f64) {
        let c = srgb8(110, 114, 124, 1.0);
        let len = (b - a).length();
        if len > 0.0 {
            self.arrow_shaft(a, (b - a).normalized_or(V3::Z), len, radius, c);
        }
    }
}
