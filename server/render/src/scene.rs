//! Builds the CPU-side scene of a run: triangles in N (linear colours),
//! overlay quads in pixels (legend, scale numbers) and the uniform block.
//! Buffers are reused between frames so repeated renders do not allocate.

use aerobat_sim::{ExitStatus, Run};
use bytemuck::{Pod, Zeroable};

use crate::camera::{self, Bounds, Camera, FollowTarget};
use crate::color::{self, Rgba, phase_style, plasma, srgb8, viridis};
use crate::error::{RenderError, RenderResult};
use crate::font;
use crate::math::{M4, Quat, V3, v3};
use crate::mesh::{ARROW_OBJ, Mesh, QUADROTOR_X_OBJ};
use crate::request::{CameraPreset, CameraSpec, ColorBy, ImageSize, Layers, VEHICLE_SCALE_RANGE};

/// Rotor hub positions in the body frame B (b1 forward, b2 left), m, in the
/// order of `Telemetry::rotor_thrust_n`: Crazyflie firmware numbering, M1
/// front-right, M2 rear-right, M3 rear-left, M4 front-left; arm 0.046 m at ±45°.
pub const ROTOR_POSITIONS_BODY_M: [[f64; 3]; 4] = [
    [0.032_526_911, -0.032_526_911, 0.0],
    [-0.032_526_911, -0.032_526_911, 0.0],
    [-0.032_526_911, 0.032_526_911, 0.0],
    [0.032_526_911, 0.032_526_911, 0.0],
];

/// Tip-to-tip size of the drawn vehicle at scale 1, m (Crazyflie 2.0).
pub(crate) const VEHICLE_SPAN_M: f64 = 0.14;

/// Vertex of the lit mesh pipeline (world position, normal, linear colour).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub(crate) struct MeshVertex {
    pub pos: [f32; 3],
    pub normal: [f32; 3],
    pub color: [f32; 4],
}

/// Vertex of the overlay pipeline (pixels from the top-left, linear colour, alpha).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub(crate) struct OverlayVertex {
    pub pos_px: [f32; 2],
    pub color: [f32; 4],
}

/// The uniform block; layout matches `Globals` in `assets/shaders/scene.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub(crate) struct Globals {
    pub view_proj: [[f32; 4]; 4],
    pub eye_world: [f32; 4],
    pub light_dir: [f32; 4],
    pub grid: [f32; 4],
    pub grid_rect: [f32; 4],
    pub viewport: [f32; 4],
    pub ground_color: [f32; 4],
    pub line_color: [f32; 4],
}

/// Everything the GPU needs for one image, independent of wgpu.
#[derive(Debug, Clone)]
pub(crate) struct SceneSpec {
    pub size: ImageSize,
    pub camera: CameraSpec,
    pub color_by: ColorBy,
    pub layers: Layers,
    pub pose_times_s: Vec<f64>,
    /// Frame the camera on the trajectory between these times (time-lapse),
    /// instead of the whole run and the ground.
    pub frame_window_s: Option<(f64, f64)>,
    pub vehicle_scale: Option<f64>,
}

/// Sizes and colour of an arrow (m, linear RGBA).
#[derive(Debug, Clone, Copy)]
struct ArrowStyle {
    shaft_r: f64,
    head_r: f64,
    head_len: f64,
    color: Rgba,
}

/// The ground grid as the scale labels need it.
#[derive(Debug, Clone, Copy)]
struct GroundScale {
    /// (n1_min, n2_min, n1_max, n2_max), m.
    rect: (f64, f64, f64, f64),
    /// Whether to print the n1 values and the n2 values of the grid lines
    /// (a side view shows only the axis across the image).
    labels: (bool, bool),
    /// Grid lines just outside the data's footprint (same layout), where
    /// scale numbers and the altitude pole go.
    label_rect: (f64, f64, f64, f64),
    /// Top of the altitude scale, m.
    z_max: f64,
    /// Grid spacing, m.
    step: f64,
    /// Text pixel size, px.
    px: f64,
    /// A box (x0, y0, x1, y1) in pixels labels must not overlap (the legend).
    keep_clear: Option<(f64, f64, f64, f64)>,
}

/// Reusable scene buffers.
pub(crate) struct SceneBuilder {
    quad: Mesh,
    arrow: Mesh,
    quad_part_colors: Vec<Rgba>,
    pub mesh_vertices: Vec<MeshVertex>,
    /// Triangles of closed, outward-wound meshes (the first
    /// `closed_index_count` indices, drawn with back faces culled), then the
    /// two-sided rest (flat marks, open shafts).
    pub mesh_indices: Vec<u32>,
    pub closed_index_count: usize,
    pub overlay: Vec<OverlayVertex>,
    pub globals: Globals,
    pub draw_ground: bool,
    // Scratch.
    valid: Vec<usize>,
    keep: Vec<bool>,
    tube_points: Vec<(V3, Rgba)>,
    /// Two-sided triangles while building (appended to `mesh_indices` last).
    open_indices: Vec<u32>,
    /// Glyph pixel rectangles of one text (first row, last row, first col, last col).
    text_rects: Vec<(u32, u32, u32, u32)>,
}

/// Linearly interpolated state at a time.
#[derive(Debug, Clone, Copy)]
struct Pose {
    pos: V3,
    q: Quat,
    rotor_thrust_n: [f64; 4],
    rotor_saturated: [bool; 4],
}

fn check_len(name: &str, len: usize, n: usize) -> RenderResult<()> {
    if len == n {
        Ok(())
    } else {
        Err(RenderError::BadRun(format!(
            "telemetry column {name} has {len} samples, t_s has {n}"
        )))
    }
}

/// Checks that the columns the renderer reads all have `t_s.len()` samples.
pub(crate) fn validate_run(run: &Run) -> RenderResult<()> {
    let tel = &run.telemetry;
    let n = tel.t_s.len();
    if n == 0 {
        return Err(RenderError::BadRun("telemetry has no samples".into()));
    }
    for (i, c) in tel.pos_world_m.iter().enumerate() {
        check_len(&format!("pos_world_m[{i}]"), c.len(), n)?;
    }
    for (i, c) in tel.q_world_from_body.iter().enumerate() {
        check_len(&format!("q_world_from_body[{i}]"), c.len(), n)?;
    }
    for (i, c) in tel.rotor_thrust_n.iter().enumerate() {
        check_len(&format!("rotor_thrust_n[{i}]"), c.len(), n)?;
    }
    for (i, c) in tel.rotor_saturated.iter().enumerate() {
        check_len(&format!("rotor_saturated[{i}]"), c.len(), n)?;
    }
    check_len("e_omega_norm_rad_s", tel.e_omega_norm_rad_s.len(), n)?;
    check_len("phase", tel.phase.len(), n)?;
    if tel.t_s.iter().any(|t| !t.is_finite()) || tel.t_s.windows(2).any(|w| w[1] < w[0]) {
        return Err(RenderError::BadRun(
            "t_s must be finite and non-decreasing".into(),
        ));
    }
    let pos_ok = |k: usize| tel.pos_world_m.iter().all(|c| c[k].is_finite());
    if !(0..n).any(pos_ok) {
        return Err(RenderError::BadRun(
            "no sample has a finite position".into(),
        ));
    }
    Ok(())
}

/// Time range `[first, last]` of the run's samples, s.
pub(crate) fn time_range(run: &Run) -> (f64, f64) {
    let t = &run.telemetry.t_s;
    (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(0.0),
    )
}

fn nice_step(raw: f64) -> f64 {
    let raw = raw.max(1e-6);
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    let k = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    k * p
}

/// Largest of 1, 1.5, 2, 3, 4, 5, 6, 8 × 10^k not above `raw` (at least 1).
fn nice_scale(raw: f64) -> f64 {
    if !raw.is_finite() || raw <= 1.0 {
        return 1.0;
    }
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    let k = [8.0, 6.0, 5.0, 4.0, 3.0, 2.0, 1.5, 1.0]
        .into_iter()
        .find(|&k| k <= m + 1e-9)
        .unwrap_or(1.0);
    k * p
}

/// Formats `v` with as many decimals as `step` needs.
fn format_number(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    let v = if v.abs() < step * 1e-6 { 0.0 } else { v };
    format!("{v:.decimals$}")
}

impl SceneBuilder {
    pub fn new() -> RenderResult<Self> {
        let quad = Mesh::parse_obj(QUADROTOR_X_OBJ)
            .map_err(|e| RenderError::Gpu(format!("quadrotor_x.obj: {e}")))?;
        let arrow =
            Mesh::parse_obj(ARROW_OBJ).map_err(|e| RenderError::Gpu(format!("arrow.obj: {e}")))?;
        let quad_part_colors = quad.parts.iter().map(|p| color::part_color(p)).collect();
        Ok(SceneBuilder {
            quad,
            arrow,
            quad_part_colors,
            mesh_vertices: Vec::new(),
            mesh_indices: Vec::new(),
            closed_index_count: 0,
            overlay: Vec::new(),
            globals: Globals::zeroed(),
            draw_ground: false,
            valid: Vec::new(),
            keep: Vec::new(),
            tube_points: Vec::new(),
            open_indices: Vec::new(),
            text_rects: Vec::new(),
        })
    }

    fn pose_at(run: &Run, t: f64) -> Pose {
        let tel = &run.telemetry;
        let ts = &tel.t_s;
        let n = ts.len();
        // Bracketing samples a <= b (equal for a single-sample run).
        let b = ts
            .partition_point(|&x| x <= t)
            .clamp(1, n.max(2) - 1)
            .min(n - 1);
        let a = b.saturating_sub(1).min(b);
        let (a, b) = if n == 1 { (0, 0) } else { (a, b) };
        let s = if b > a && ts[b] > ts[a] {
            ((t - ts[a]) / (ts[b] - ts[a])).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let p = |k: usize| {
            v3(
                tel.pos_world_m[0][k],
                tel.pos_world_m[1][k],
                tel.pos_world_m[2][k],
            )
        };
        let q = |k: usize| {
            Quat::from_scalar_first([
                tel.q_world_from_body[0][k],
                tel.q_world_from_body[1][k],
                tel.q_world_from_body[2][k],
                tel.q_world_from_body[3][k],
            ])
        };
        let nearest = if s < 0.5 { a } else { b };
        let (pa, pb) = (p(a), p(b));
        let pos = match (pa.is_finite(), pb.is_finite()) {
            (true, true) => pa.lerp(pb, s),
            (true, false) => pa,
            _ => pb,
        };
        let mut thrust = [0.0; 4];
        let mut sat = [false; 4];
        for i in 0..4 {
            let (ta, tb) = (tel.rotor_thrust_n[i][a], tel.rotor_thrust_n[i][b]);
            thrust[i] = if ta.is_finite() && tb.is_finite() {
                ta + (tb - ta) * s
            } else {
                0.0
            };
            sat[i] = tel.rotor_saturated[i][nearest] != 0;
        }
        Pose {
            pos,
            q: q(a).nlerp(q(b), s),
            rotor_thrust_n: thrust,
            rotor_saturated: sat,
        }
    }

    /// Builds the scene for `spec`; returns the resolved camera.
    pub fn build(&mut self, run: &Run, spec: &SceneSpec) -> RenderResult<Camera> {
        validate_run(run)?;
        self.mesh_vertices.clear();
        self.mesh_indices.clear();
        self.open_indices.clear();
        self.overlay.clear();
        let tel = &run.telemetry;
        let n = tel.t_s.len();
        let (t0, t1) = time_range(run);
        self.valid.clear();
        self.valid
            .extend((0..n).filter(|&k| tel.pos_world_m.iter().all(|c| c[k].is_finite())));
        let pos_of = |k: usize| {
            v3(
                tel.pos_world_m[0][k],
                tel.pos_world_m[1][k],
                tel.pos_world_m[2][k],
            )
        };

        let poses: Vec<Pose> = spec
            .pose_times_s
            .iter()
            .map(|&t| Self::pose_at(run, t))
            .collect();

        // Bounds of the trajectory (within the frame window, if any), the
        // poses and, without a window, the ground (n3 = 0).
        let in_window = |k: usize| {
            spec.frame_window_s
                .is_none_or(|(a, b)| (a..=b).contains(&tel.t_s[k]))
        };
        let framed = if self.valid.iter().any(|&k| in_window(k)) {
            spec.frame_window_s
        } else {
            None
        };
        let in_frame = |k: usize| framed.is_none_or(|(a, b)| (a..=b).contains(&tel.t_s[k]));
        let mut lo = V3::from_array([f64::INFINITY; 3]);
        let mut hi = -lo;
        for &k in self.valid.iter().filter(|&&k| in_frame(k)) {
            lo = lo.min(pos_of(k));
            hi = hi.max(pos_of(k));
        }
        if framed.is_none() {
            lo.z = lo.z.min(0.0);
            hi.z = hi.z.max(0.0);
        }
        let pad = 0.5 * ((hi - lo).length().max(0.5) - (hi - lo).length()).max(0.0);
        let lo = lo - v3(pad, pad, 0.0);
        let hi = hi + v3(pad, pad, pad);
        let extent = (hi - lo).length().max(0.5);

        let scale = match spec.vehicle_scale {
            Some(s) if VEHICLE_SCALE_RANGE.contains(&s) => s,
            Some(s) => {
                return Err(RenderError::bad_field(
                    "vehicle_scale",
                    s,
                    format!(
                        "{}..={}",
                        VEHICLE_SCALE_RANGE.start(),
                        VEHICLE_SCALE_RANGE.end()
                    ),
                ));
            }
            None => nice_scale(0.1 * extent / VEHICLE_SPAN_M).min(*VEHICLE_SCALE_RANGE.end()),
        };
        let vehicle_reach = 0.5 * VEHICLE_SPAN_M * scale * 1.3;
        let mut bounds = Bounds { min: lo, max: hi };
        for p in &poses {
            bounds.min = bounds
                .min
                .min(p.pos - v3(vehicle_reach, vehicle_reach, vehicle_reach));
            bounds.max = bounds
                .max
                .max(p.pos + v3(vehicle_reach, vehicle_reach, vehicle_reach));
        }

        let aspect = f64::from(spec.size.width) / f64::from(spec.size.height);
        let follow = poses.get(poses.len() / 2).map(|p| {
            let b1 = p.q.rotate(V3::X);
            let horiz = v3(b1.x, b1.y, 0.0);
            let heading = if horiz.length() > 0.3 {
                horiz.normalized_or(V3::X)
            } else {
                V3::X
            };
            FollowTarget {
                pos: p.pos,
                heading,
                distance: VEHICLE_SPAN_M * scale * 6.0,
            }
        });
        let cam = camera::resolve(&spec.camera, &bounds, aspect, follow)?;
        let view_proj = cam.view_proj(aspect);

        // Ground rectangle snapped to the grid spacing.
        let step = nice_step(extent / 8.0);
        let margin = (0.12 * extent).max(step);
        let gx0 = ((bounds.min.x - margin) / step).floor() * step;
        let gy0 = ((bounds.min.y - margin) / step).floor() * step;
        let gx1 = ((bounds.max.x + margin) / step).ceil() * step;
        let gy1 = ((bounds.max.y + margin) / step).ceil() * step;
        self.draw_ground = spec.layers.grid;
        let px = (f64::from(spec.size.height) / 360.0).round().max(1.0);

        let tube_r = 0.0045 * extent;
        if spec.layers.trajectory {
            self.trajectory(run, spec.color_by, tube_r, t0, t1);
            if let Some(crash) = &run.crash {
                self.crash_mark(
                    V3::from_array(crash.pos_world_m),
                    (0.8 * VEHICLE_SPAN_M * scale).max(6.0 * tube_r),
                );
            }
        }
        for p in &poses {
            if spec.layers.vehicle {
                self.vehicle(p, scale);
            }
            if spec.layers.thrust {
                self.thrust_arrows(run, p, scale);
            }
            if spec.layers.body_axes {
                self.body_axes(p, scale);
            }
        }

        self.globals = Globals {
            view_proj: view_proj.to_f32(),
            eye_world: [cam.eye.x as f32, cam.eye.y as f32, cam.eye.z as f32, 1.0],
            light_dir: {
                let l = v3(-0.35, -0.55, 0.75).normalized_or(V3::Z);
                [l.x as f32, l.y as f32, l.z as f32, 0.0]
            },
            grid: [step as f32, (1.0 * px) as f32, (2.0 * px) as f32, 0.0],
            grid_rect: [gx0 as f32, gy0 as f32, gx1 as f32, gy1 as f32],
            viewport: [
                spec.size.width as f32,
                spec.size.height as f32,
                1.0 / spec.size.width as f32,
                1.0 / spec.size.height as f32,
            ],
            ground_color: srgb8(228, 231, 236, 1.0),
            line_color: srgb8(160, 166, 178, 1.0),
        };

        // The legend first: scale labels keep clear of its panel.
        let legend_box = if spec.layers.legend {
            Some(self.legend(run, spec, step, scale, px))
        } else {
            None
        };
        if spec.layers.grid {
            let ground = GroundScale {
                rect: (gx0, gy0, gx1, gy1),
                labels: if !matches!(spec.camera, CameraSpec::Preset(CameraPreset::Side)) {
                    (true, true)
                } else if camera::side_looks_along_n1(&bounds) {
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
                keep_clear: legend_box,
            };
            self.scale_labels(&view_proj, spec, &ground, &cam);
        }
        self.closed_index_count = self.mesh_indices.len();
        self.mesh_indices.extend_from_slice(&self.open_indices);
        Ok(cam)
    }

    /// A two-sided triangle.
    fn push_tri(&mut self, p: [V3; 3], n: V3, c: Rgba) {
        let base = self.push_vertices(p, n, c);
        self.open_indices
            .extend_from_slice(&[base, base + 1, base + 2]);
    }

    /// A triangle of a closed mesh, counter-clockwise seen from outside
    /// (back faces culled).
    fn push_closed_tri(&mut self, p: [V3; 3], n: V3, c: Rgba) {
        let base = self.push_vertices(p, n, c);
        self.mesh_indices
            .extend_from_slice(&[base, base + 1, base + 2]);
    }

    fn push_vertices(&mut self, p: [V3; 3], n: V3, c: Rgba) -> u32 {
        let base = self.mesh_vertices.len() as u32;
        for q in p {
            self.mesh_vertices.push(MeshVertex {
                pos: q.to_f32(),
                normal: n.to_f32(),
                color: c,
            });
        }
        base
    }

    fn trajectory(&mut self, run: &Run, color_by: ColorBy, radius: f64, t0: f64, t1: f64) {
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
    fn crash_mark(&mut self, at: V3, half: f64) {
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

    fn vehicle(&mut self, pose: &Pose, scale: f64) {
        let tris = std::mem::take(&mut self.quad.tris);
        for t in &tris {
            let p = t.p.map(|v| pose.pos + pose.q.rotate(v * scale));
            let c = self.quad_part_colors[t.part];
            // Every part of the vehicle mesh is closed and wound outwards.
            self.push_closed_tri(p, pose.q.rotate(t.n), c);
        }
        self.quad.tris = tris;
    }

    /// An arrow from `from` along unit `dir`, `len` long (head included).
    fn arrow(&mut self, from: V3, dir: V3, len: f64, style: ArrowStyle) {
        let ArrowStyle {
            shaft_r,
            head_r,
            head_len,
            color: c,
        } = style;
        let head_len = head_len.min(0.6 * len);
        let shaft_len = len - head_len;
        let x = dir.any_perpendicular();
        let y = dir.cross(x);
        let shaft = self.arrow.part("shaft");
        let tris = std::mem::take(&mut self.arrow.tris);
        for t in &tris {
            let (r, l, z0) = if Some(t.part) == shaft {
                (shaft_r, shaft_len, 0.0)
            } else {
                (head_r, head_len, shaft_len)
            };
            let map = |v: V3| from + x * (v.x * r) + y * (v.y * r) + dir * (z0 + v.z * l);
            let n = (x * t.n.x * l + y * t.n.y * l + dir * t.n.z * r).normalized_or(dir);
            // The head (a cone with its base) is closed; the shaft is open.
            if Some(t.part) == shaft {
                self.push_tri(t.p.map(map), n, c);
            } else {
                self.push_closed_tri(t.p.map(map), n, c);
            }
        }
        self.arrow.tris = tris;
    }

    /// A cylinder from `from` along unit `dir`, `len` long.
    fn arrow_shaft(&mut self, from: V3, dir: V3, len: f64, r: f64, c: Rgba) {
        let x = dir.any_perpendicular();
        let y = dir.cross(x);
        let Some(shaft) = self.arrow.part("shaft") else {
            return;
        };
        let tris = std::mem::take(&mut self.arrow.tris);
        for t in tris.iter().filter(|t| t.part == shaft) {
            let map = |v: V3| from + x * (v.x * r) + y * (v.y * r) + dir * (v.z * len);
            let n = (x * t.n.x + y * t.n.y).normalized_or(x);
            self.push_tri(t.p.map(map), n, c);
        }
        self.arrow.tris = tris;
    }

    fn thrust_arrows(&mut self, run: &Run, pose: &Pose, scale: f64) {
        let t_ref = run
            .telemetry
            .rotor_thrust_n
            .iter()
            .flat_map(|c| c.iter().copied())
            .filter(|t| t.is_finite())
            .fold(0.0f64, f64::max);
        if t_ref <= 0.0 {
            return;
        }
        let b3 = pose.q.rotate(V3::Z);
        let normal_c = srgb8(255, 176, 0, 1.0);
        let sat_c = srgb8(220, 20, 60, 1.0);
        for (i, hub) in ROTOR_POSITIONS_BODY_M.iter().enumerate() {
            let thrust = pose.rotor_thrust_n[i];
            if thrust <= 0.0 {
                continue;
            }
            let from = pose.pos
                + pose
                    .q
                    .rotate((V3::from_array(*hub) + v3(0.0, 0.0, 0.009)) * scale);
            let len = 0.07 * scale * (thrust / t_ref);
            let c = if pose.rotor_saturated[i] {
                sat_c
            } else {
                normal_c
            };
            let style = ArrowStyle {
                shaft_r: 0.0018 * scale,
                head_r: 0.0045 * scale,
                head_len: 0.014 * scale,
                color: c,
            };
            self.arrow(from, b3, len, style);
        }
    }

    fn body_axes(&mut self, pose: &Pose, scale: f64) {
        let axes = [
            (V3::X, srgb8(220, 40, 40, 1.0)),
            (V3::Y, srgb8(40, 170, 60, 1.0)),
            (V3::Z, srgb8(40, 90, 220, 1.0)),
        ];
        for (axis, c) in axes {
            let d = pose.q.rotate(axis);
            let style = ArrowStyle {
                shaft_r: 0.0012 * scale,
                head_r: 0.003 * scale,
                head_len: 0.01 * scale,
                color: c,
            };
            self.arrow(pose.pos, d, 0.065 * scale, style);
        }
    }

    // ---------------------------------------------------------- overlay ----

    fn rect(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, c0: Rgba, c1: Rgba) {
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

    fn text(&mut self, s: &str, x: f64, y: f64, px: f64, c: Rgba) {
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

    fn scale_labels(&mut self, vp: &M4, spec: &SceneSpec, ground: &GroundScale, cam: &Camera) {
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

    /// Draws the legend panel; returns its box (x0, y0, x1, y1) in pixels.
    fn legend(
        &mut self,
        run: &Run,
        spec: &SceneSpec,
        step: f64,
        scale: f64,
        px: f64,
    ) -> (f64, f64, f64, f64) {
        let tel = &run.telemetry;
        let (t0, t1) = time_range(run);
        let ink = srgb8(30, 32, 38, 1.0);
        let line_h = f64::from(font::GLYPH_H + 4) * px;
        let pad = 4.0 * px;
        let bar_w = 96.0 * px;
        let bar_h = 6.0 * px;
        let mut lines: Vec<String> = Vec::new();
        let mut phases: Vec<u8> = Vec::new();
        let (title, lo, hi) = match spec.color_by {
            ColorBy::Time => ("time [s]", t0, t1),
            ColorBy::EOmega => {
                let e = tel
                    .e_omega_norm_rad_s
                    .iter()
                    .copied()
                    .filter(|e| e.is_finite())
                    .fold(0.0, f64::max);
                ("|eω| [rad/s]", 0.0, e)
            }
            ColorBy::Phase => {
                for &p in &tel.phase {
                    if !phases.contains(&p) {
                        phases.push(p);
                    }
                }
                phases.sort_unstable();
                ("phase", 0.0, 0.0)
            }
        };
        lines.push(format!("grid {} m", format_number(step, step)));
        match (run.exit, &run.crash) {
            (ExitStatus::Crashed, Some(c)) => lines.push(format!("crash (×) t={:.2} s", c.t_s)),
            (ExitStatus::Crashed, None) => lines.push("crashed".into()),
            (ExitStatus::Diverged, _) => lines.push("diverged".into()),
            (ExitStatus::Completed, _) => {}
        }
        if (scale - 1.0).abs() > 1e-9 {
            lines.push(format!(
                "vehicle ×{}",
                format_number(scale, if scale.fract() == 0.0 { 1.0 } else { 0.1 })
            ));
        }
        let tick_step = nice_step((hi - lo).abs().max(1e-6) / 4.0);
        let tick = |v: f64| format_number(v, tick_step);
        let (lo_s, hi_s) = (tick(lo), tick(hi));
        // Layout, top to bottom.
        let mut height = line_h; // title
        let mut width = f64::from(font::text_width(title)) * px;
        if phases.is_empty() {
            height += bar_h + px + line_h;
            width = width.max(bar_w);
        } else {
            for &p in &phases {
                height += line_h;
                width = width.max(line_h + f64::from(font::text_width(phase_style(p).1)) * px);
            }
        }
        for l in &lines {
            height += line_h;
            width = width.max(f64::from(font::text_width(l)) * px);
        }
        let (x0, y0) = (6.0 * px, 6.0 * px);
        let panel = [1.0, 1.0, 1.0, 0.82];
        let panel_box = (
            x0,
            y0,
            x0 + width + 2.0 * pad,
            y0 + height + 2.0 * pad - 3.0 * px,
        );
        self.rect(
            panel_box.0,
            panel_box.1,
            panel_box.2,
            panel_box.3,
            panel,
            panel,
        );
        let (x, mut y) = (x0 + pad, y0 + pad);
        self.text(title, x, y, px, ink);
        y += line_h;
        if phases.is_empty() {
            const SEGMENTS: u32 = 32;
            let map = |s: f64| match spec.color_by {
                ColorBy::EOmega => plasma(s),
                _ => viridis(s),
            };
            for i in 0..SEGMENTS {
                let (s0, s1) = (
                    f64::from(i) / f64::from(SEGMENTS),
                    f64::from(i + 1) / f64::from(SEGMENTS),
                );
                self.rect(
                    x + bar_w * s0,
                    y,
                    x + bar_w * s1,
                    y + bar_h,
                    map(s0),
                    map(s1),
                );
            }
            y += bar_h + px;
            self.text(&lo_s, x, y, px, ink);
            let hw = f64::from(font::text_width(&hi_s)) * px;
            self.text(&hi_s, x + bar_w - hw, y, px, ink);
            y += line_h;
        } else {
            for &p in &phases {
                let (c, label) = phase_style(p);
                let sw = f64::from(font::GLYPH_H) * px;
                self.rect(x, y, x + sw, y + sw, c, c);
                self.text(label, x + line_h, y, px, ink);
                y += line_h;
            }
        }
        for l in &lines {
            self.text(l, x, y, px, ink);
            y += line_h;
        }
        panel_box
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_numbers() {
        assert_eq!(nice_step(0.43), 0.5);
        assert_eq!(nice_step(0.12), 0.1);
        assert_eq!(nice_step(2.6), 2.0);
        assert_eq!(nice_scale(0.4), 1.0);
        assert_eq!(nice_scale(2.7), 2.0);
        assert_eq!(nice_scale(13.0), 10.0);
        assert_eq!(format_number(1.5, 0.5), "1.5");
        assert_eq!(format_number(-0.0, 0.5), "0.0");
        assert_eq!(format_number(2.0, 1.0), "2");
    }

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

    #[test]
    fn rotor_positions_match_the_crazyflie_arm() {
        for p in ROTOR_POSITIONS_BODY_M {
            assert!((V3::from_array(p).length() - 0.046).abs() < 1e-6);
        }
    }
}
