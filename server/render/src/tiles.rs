//! The resolve tiles of the MSAA path (see `docs/render.md`): the
//! [`TILE_PX`] tiles of the image that a mesh triangle touches, as
//! pixel-space quads over which the mesh layer is cleared and resolved.

use crate::scene::SceneBuilder;

/// Side of the square tiles the shader resolve covers, pixels.
const TILE_PX: u32 = 8;

/// The tiles of one frame, and their scratch buffers (reused between frames).
#[derive(Default)]
pub(crate) struct ResolveTiles {
    /// Pixel-space quads (two triangles each, runs of tiles merged along rows).
    pub vertices: Vec<[f32; 2]>,
    mask: Vec<bool>,
    screen_px: Vec<[f32; 2]>,
}

impl ResolveTiles {
    /// Fills [`ResolveTiles::vertices`] with pixel-space quads (two triangles
    /// each, runs of tiles merged along rows) over every [`TILE_PX`] tile
    /// that a mesh triangle of `scene` touches (dilated by a pixel,
    /// [`mark_triangle_tiles`]); a triangle crossing the camera plane marks
    /// every tile.
    pub fn build(&mut self, scene: &SceneBuilder, width: u32, height: u32) {
        let tw = width.div_ceil(TILE_PX) as usize;
        let th = height.div_ceil(TILE_PX) as usize;
        self.mask.clear();
        self.mask.resize(tw * th, false);
        self.vertices.clear();
        let m = scene.globals.view_proj;
        let (wf, hf) = (width as f32, height as f32);
        self.screen_px.clear();
        self.screen_px.extend(scene.mesh_vertices.iter().map(|v| {
            let p = v.pos;
            let clip = |r: usize| m[0][r] * p[0] + m[1][r] * p[1] + m[2][r] * p[2] + m[3][r];
            let cw = clip(3);
            if cw <= 1e-6 {
                return [f32::NAN, f32::NAN];
            }
            [
                (clip(0) / cw * 0.5 + 0.5) * wf,
                (0.5 - clip(1) / cw * 0.5) * hf,
            ]
        }));
        let mut all = false;
        for tri in scene.mesh_indices.chunks_exact(3) {
            let mut p = [[0.0f32; 2]; 3];
            let mut behind = false;
            for (k, &i) in tri.iter().enumerate() {
                p[k] = self
                    .screen_px
                    .get(i as usize)
                    .copied()
                    .unwrap_or([f32::NAN; 2]);
                behind |= p[k][0].is_nan();
            }
            if behind {
                all = true;
                break;
            }
            mark_triangle_tiles(&mut self.mask, tw, th, p, wf, hf);
        }
        if all {
            self.mask.fill(true);
        }
        for y in 0..th {
            let row = &self.mask[y * tw..(y + 1) * tw];
            let mut x = 0;
            while x < tw {
                if !row[x] {
                    x += 1;
                    continue;
                }
                let start = x;
                while x < tw && row[x] {
                    x += 1;
                }
                let x0 = (start as u32 * TILE_PX) as f32;
                let x1 = ((x as u32 * TILE_PX).min(width)) as f32;
                let y0 = (y as u32 * TILE_PX) as f32;
                let y1 = (((y + 1) as u32 * TILE_PX).min(height)) as f32;
                self.vertices.extend_from_slice(&[
                    [x0, y0],
                    [x1, y0],
                    [x1, y1],
                    [x0, y0],
                    [x1, y1],
                    [x0, y1],
                ]);
            }
        }
    }
}

/// Marks in `mask` (`tw` × `th` tiles of [`TILE_PX`]) every tile that the
/// screen triangle `p` (pixels) overlaps once dilated by a pixel: the tiles
/// of its bounding box that no edge of the triangle separates from it (the
/// separating-axis test of a triangle and a box), so long diagonal
/// triangles (tube segments) mark the tiles along them, not their whole box.
fn mark_triangle_tiles(
    mask: &mut [bool],
    tw: usize,
    th: usize,
    p: [[f32; 2]; 3],
    wf: f32,
    hf: f32,
) {
    let lo = [
        p[0][0].min(p[1][0]).min(p[2][0]),
        p[0][1].min(p[1][1]).min(p[2][1]),
    ];
    let hi = [
        p[0][0].max(p[1][0]).max(p[2][0]),
        p[0][1].max(p[1][1]).max(p[2][1]),
    ];
    if hi[0] < -1.0 || hi[1] < -1.0 || lo[0] > wf + 1.0 || lo[1] > hf + 1.0 {
        return;
    }
    let tile = |v: f32, n: usize| ((v.max(0.0) as u32 / TILE_PX) as usize).min(n - 1);
    let (x0, x1) = (tile(lo[0] - 1.0, tw), tile(hi[0] + 1.0, tw));
    let (y0, y1) = (tile(lo[1] - 1.0, th), tile(hi[1] + 1.0, th));
    // Edge lines n·q = c with n pointing away from the third vertex; a box
    // lies outside an edge when its corner nearest along n is beyond it.
    let mut edges = [([0.0f32; 2], 0.0f32); 3];
    for (k, e) in edges.iter_mut().enumerate() {
        let (a, b, o) = (p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
        let mut n = [b[1] - a[1], a[0] - b[0]];
        let mut c = n[0] * a[0] + n[1] * a[1];
        if n[0] * o[0] + n[1] * o[1] > c {
            n = [-n[0], -n[1]];
            c = -c;
        }
        *e = (n, c);
    }
    let ts = TILE_PX as f32;
    for y in y0..=y1 {
        let (by0, by1) = (y as f32 * ts - 1.0, (y + 1) as f32 * ts + 1.0);
        for x in x0..=x1 {
            let (bx0, bx1) = (x as f32 * ts - 1.0, (x + 1) as f32 * ts + 1.0);
            let outside = edges.iter().any(|&(n, c)| {
                let qx = if n[0] > 0.0 { bx0 } else { bx1 };
                let qy = if n[1] > 0.0 { by0 } else { by1 };
                n[0] * qx + n[1] * qy > c
            });
            if !outside {
                mask[y * tw + x] = true;
            }
        }
    }
}
