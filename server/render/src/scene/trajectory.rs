//! The trajectory: a tube through the run's positions (simplified, coloured
//! by time, |e_ω| or phase), its shadow on the ground, and the crash mark.

use aerobat_sim::Run;

use super::{MeshVertex, SceneBuilder};
use crate::color::{Rgba, phase_style, plasma, srgb8, viridis};
use crate::math::{V3, v3};
use crate::request::ColorBy;

impl SceneBuilder {
    /// The trajectory as a tube of `radius` (coloured by `color_by` over the
    /// run's time range `t0`..`t1`) and its shadow on the ground.
    pub(super) fn trajectory(
        &mut self,
        run: &Run,
        color_by: ColorBy,
        radius: f64,
        t0: f64,
        t1: f64,
    ) {
        let tel = &run.telemetry;
        let e_max = tel
            .e_omega_norm_rad_s
            .iter()
            .copied()
            .filter(|e| e.is_finite())
            .fold(0.0f64, f64::max)
            .max(1e-9);
        let span = (t1 - t0).max(1e-9);
        let color_of = |k: usize| -> Rgba {
            match color_by {
                ColorBy::Time => viridis((tel.t_s[k] - t0) / span),
                ColorBy::EOmega => plasma(tel.e_omega_norm_rad_s[k] / e_max),
                ColorBy::Phase => phase_style(tel.phase[k]).0,
            }
        };
        // Keep only the samples the tube's shape and colour need (few
        // triangles matter on software rasterizers): anchors every 1/64 of
        // the run and at every phase change (bounding the colour error), and
        // in between a Douglas–Peucker simplification to 0.1 tube radius.
        let pos = |k: usize| {
            v3(
                tel.pos_world_m[0][k],
                tel.pos_world_m[1][k],
                tel.pos_world_m[2][k],
            )
        };
        let m = self.valid.len();
        self.keep.clear();
        self.keep.resize(m, false);
        let chunk = m.div_ceil(64).max(1);
        let mut anchors: Vec<usize> = Vec::with_capacity(2 * 64 + 8);
        for i in 0..m {
            let phase_change = i > 0 && tel.phase[self.valid[i]] != tel.phase[self.valid[i - 1]];
            if i % chunk == 0 || i + 1 == m || phase_change {
                if phase_change && anchors.last() != Some(&(i - 1)) {
                    anchors.push(i - 1);
                }
                anchors.push(i);
            }
        }
        let tol = 0.1 * radius;
        let mut stack: Vec<(usize, usize)> = Vec::new();
        for w in anchors.windows(2) {
            stack.push((w[0], w[1]));
        }
        for &a in &anchors {
            self.keep[a] = true;
        }
        while let Some((a, b)) = stack.pop() {
            if b <= a + 1 {
                continue;
            }
            let (pa, pb) = (pos(self.valid[a]), pos(self.valid[b]));
            let ab = pb - pa;
            let len2 = ab.dot(ab);
            let mut worst = (0.0, a);
            for i in a + 1..b {
                let p = pos(self.valid[i]);
                let s = if len2 > 0.0 {
                    ((p - pa).dot(ab) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let d = (p - (pa + ab * s)).length();
                if d > worst.0 {
                    worst = (d, i);
                }
            }
            if worst.0 > tol {
                self.keep[worst.1] = true;
                stack.push((a, worst.1));
                stack.push((worst.1, b));
            }
        }
        self.tube_points.clear();
        for i in 0..m {
            if !self.keep[i] {
                continue;
            }
            let k = self.valid[i];
            let p = pos(k);
            if self
                .tube_points
                .last()
                .is_some_and(|(lp, _)| (p - *lp).length() < 1e-9)
            {
                continue;
            }
            self.tube_points.push((p, color_of(k)));
        }
        let pts = std::mem::take(&mut self.tube_points);
        if pts.len() >= 2 {
            self.tube(&pts, radius);
            self.shadow(&pts, radius);
        }
        self.tube_points = pts;
    }

    fn tube(&mut self, pts: &[(V3, Rgba)], radius: f64) {
        const SIDES: u32 = 8;
        let m = pts.len();
        let tangent = |i: usize| {
            let a = pts[i.saturating_sub(1)].0;
            let b = pts[(i + 1).min(m - 1)].0;
            (b - a).normalized_or(V3::Z)
        };
        let mut normal = tangent(0).any_perpendicular();
        let base = self.mesh_vertices.len() as u32;
        for (i, &(p, c)) in pts.iter().enumerate() {
            let t = tangent(i);
            normal = (normal - t * normal.dot(t)).normalized_or(t.any_perpendicular());
            let binormal = t.cross(normal);
            for s in 0..SIDES {
                let a = std::f64::consts::TAU * f64::from(s) / f64::from(SIDES);
                let d = normal * a.cos() + binormal * a.sin();
                self.mesh_vertices.push(MeshVertex {
                    pos: (p + d * radius).to_f32(),
                    normal: d.to_f32(),
                    color: c,
                });
            }
        }
        // Sides: the angle turns counter-clockwise about the tangent, so
        // (a, b, d) and (a, d, c) face outwards.
        for i in 0..(m as u32 - 1) {
            for s in 0..SIDES {
                let a = base + i * SIDES + s;
                let b = base + i * SIDES + (s + 1) % SIDES;
                let c = a + SIDES;
                let d = b + SIDES;
                self.mesh_indices.extend_from_slice(&[a, b, d, a, d, c]);
            }
        }
        // Flat caps close the tube (its back faces are culled): fans over
        // the first and the last ring, facing out along ∓ the tangent.
        for (ring, out) in [(0, -tangent(0)), (m as u32 - 1, tangent(m - 1))] {
            let cap = self.mesh_vertices.len() as u32;
            for s in 0..SIDES {
                let v = self.mesh_vertices[(base + ring * SIDES + s) as usize];
                self.mesh_vertices.push(MeshVertex {
                    normal: out.to_f32(),
                    ..v
                });
            }
            for s in 1..SIDES - 1 {
                if ring == 0 {
                    self.mesh_indices
                        .extend_from_slice(&[cap, cap + s + 1, cap + s]);
                } else {
                    self.mesh_indices
                        .extend_from_slice(&[cap, cap + s, cap + s + 1]);
                }
            }
        }
    }

    fn shadow(&mut self, pts: &[(V3, Rgba)], radius: f64) {
        let c = srgb8(175, 179, 188, 1.0);
        let z = (0.15 * radius).max(1e-4);
        let w = 0.8 * radius;
        for pair in pts.windows(2) {
            let a = v3(pair[0].0.x, pair[0].0.y, z);
            let b = v3(pair[1].0.x, pair[1].0.y, z);
            let d = b - a;
            if d.length() < 1e-9 {
                continue;
            }
            let side = V3::Z.cross(d).normalized_or(V3::X) * w;
            self.push_tri([a - side, b - side, b + side], V3::Z, c);
            self.push_tri([a - side, b + side, a + side], V3::Z, c);
        }
    }

    /// A red cross flat on the ground where the vehicle hit it.
    pub(super) fn crash_mark(&mut self, at: V3, half: f64) {
        if !at.is_finite() {
            return;
        }
        let c = srgb8(200, 20, 20, 1.0);
        let z = 0.05 * half;
        let w = 0.18 * half;
        for d in [v3(1.0, 1.0, 0.0), v3(1.0, -1.0, 0.0)] {
            let d = d.normalized_or(V3::X);
            let side = V3::Z.cross(d) * w;
            let (a, b) = (v3(at.x, at.y, z) - d * half, v3(at.x, at.y, z) + d * half);
            self.push_tri([a - side, b - side, b + side], V3::Z, c);
            self.push_tri([a - side, b + side, a + side], V3::Z, c);
        }
    }
}
