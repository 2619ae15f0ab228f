//! Builds the CPU-side scene of a run: triangles in N (linear colours),
//! overlay quads in pixels (legend, scale numbers) and the uniform block.
//! Buffers are reused between frames so repeated renders do not allocate.

mod framing;
mod heatmap;
mod legend;
pub(crate) mod numbers;
mod overlay;
mod scale_labels;
mod telemetry;
mod trajectory;
mod vehicle;

use aerobat_sim::Run;
use bytemuck::{Pod, Zeroable};

use self::framing::{Framing, follow_target};
use self::scale_labels::GroundScale;
use self::telemetry::Pose;
use self::vehicle::VEHICLE_SPAN_M;
use crate::camera::{self, Camera};
use crate::color::{self, Rgba, srgb8};
use crate::error::{RenderError, RenderResult};
use crate::math::{M4, V3, v3};
use crate::mesh::{ARROW_OBJ, Mesh, QUADROTOR_X_OBJ};
use crate::request::{CameraSpec, ColorBy, ImageSize, Layers};

pub(crate) use self::telemetry::{time_range, validate_run};
pub use self::vehicle::ROTOR_POSITIONS_BODY_M;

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

impl Globals {
    /// The uniform block of a `size` frame seen by `cam` (`view_proj` its
    /// view-projection): the ground over `ground_rect` with grid lines every
    /// `step` metres, `px` pixels wide (the n1 and n2 axes twice that).
    fn new(
        cam: &Camera,
        view_proj: &M4,
        step: f64,
        ground_rect: (f64, f64, f64, f64),
        px: f64,
        size: ImageSize,
    ) -> Globals {
        let (gx0, gy0, gx1, gy1) = ground_rect;

        Globals {
            view_proj: view_proj.to_f32(),
            eye_world: [cam.eye.x as f32, cam.eye.y as f32, cam.eye.z as f32, 1.0],
            light_dir: {
                let l = v3(-0.35, -0.55, 0.75).normalized_or(V3::Z);
                [l.x as f32, l.y as f32, l.z as f32, 0.0]
            },
            grid: [step as f32, (1.0 * px) as f32, (2.0 * px) as f32, 0.0],
            grid_rect: [gx0 as f32, gy0 as f32, gx1 as f32, gy1 as f32],
            viewport: [
                size.width as f32,
                size.height as f32,
                1.0 / size.width as f32,
                1.0 / size.height as f32,
            ],
            ground_color: srgb8(228, 231, 236, 1.0),
            line_color: srgb8(160, 166, 178, 1.0),
        }
    }
}

impl Globals {
    /// The uniform block of an overlay-only image (a figure): the viewport
    /// of `size`, nothing else used.
    pub(crate) fn overlay_only(size: ImageSize) -> Globals {
        Globals {
            viewport: [
                size.width as f32,
                size.height as f32,
                1.0 / size.width as f32,
                1.0 / size.height as f32,
            ],
            ..Globals::zeroed()
        }
    }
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

        let poses: Vec<Pose> = spec
            .pose_times_s
            .iter()
            .map(|&t| Pose::at(run, t))
            .collect();
        let Framing {
            bounds,
            extent,
            scale,
            step,
            ground_rect,
        } = Framing::new(run, spec, &self.valid, &poses)?;
        let aspect = f64::from(spec.size.width) / f64::from(spec.size.height);
        let cam = camera::resolve(&spec.camera, &bounds, aspect, follow_target(&poses, scale))?;
        let view_proj = cam.view_proj(aspect);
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
        self.globals = Globals::new(&cam, &view_proj, step, ground_rect, px, spec.size);

        // The legend first: scale labels keep clear of its panel.
        let legend_box = if spec.layers.legend {
            Some(self.legend(run, spec, step, scale, px))
        } else {
            None
        };
        if spec.layers.grid {
            let ground = GroundScale::new(spec, &bounds, ground_rect, step, px, legend_box);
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
}
