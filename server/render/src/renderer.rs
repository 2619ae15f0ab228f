//! The renderer: a device, its pipelines and the state reused between
//! frames; frame and time-lapse requests and heat map figures validated
//! and turned into scenes, drawn, and read back.

use std::sync::Mutex;

use aerobat_sim::Run;

use crate::adapter::{AdapterSummary, Gpu, RenderOptions};
use crate::error::{RenderError, RenderResult};
use crate::figure::HeatmapFigure;
use crate::frame::FrameState;
use crate::image::RgbaImage;
use crate::passes::encode_frame;
use crate::pipelines::Pipelines;
use crate::request::{FrameRequest, ImageSize, POSES_RANGE, TimelapseRequest};
use crate::scene::{SceneBuilder, SceneSpec, time_range, validate_run};
use crate::targets::Targets;

/// Wall time per stage of one frame, ms (see [`Renderer::last_timings`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FrameTimings {
    /// Scene build on the CPU: framing, trajectory tube, meshes, text quads, resolve tiles.
    pub scene_ms: f64,
    /// Vertex, index, uniform and tile uploads (`queue.write_buffer`).
    pub upload_ms: f64,
    /// Command encoding and submission.
    pub encode_ms: f64,
    /// From submission until the readback buffer is mapped: the GPU (or
    /// lavapipe's threads) drawing, resolving and copying to the buffer.
    pub gpu_ms: f64,
    /// Copying the mapped rows out (row padding removed).
    pub readback_ms: f64,
    /// Mesh triangles drawn.
    pub mesh_triangles: usize,
    /// Runs of 8-pixel tiles resolved by the shader (0 without the shader resolve).
    pub resolve_tiles: usize,
}

/// Offscreen renderer of runs. Create once and reuse: it keeps its device,
/// pipelines, targets (for the last size used) and buffers between frames.
/// `Send + Sync`; frames are rendered one at a time (an internal lock).
pub struct Renderer {
    gpu: Gpu,
    pipelines: Pipelines,
    state: Mutex<FrameState>,
    last_timings: Mutex<FrameTimings>,
}

impl std::fmt::Debug for Renderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Renderer")
            .field("adapter", &self.gpu.summary)
            .finish_non_exhaustive()
    }
}

impl Renderer {
    /// Finds an adapter (respecting `WGPU_BACKEND` unless `options.backend`
    /// names one), creates the device and compiles the pipelines.
    ///
    /// # Errors
    /// [`RenderError::NoAdapter`] with the Debian packages to install when no
    /// adapter exists; [`RenderError::Device`] when the device cannot be created.
    pub fn new(options: RenderOptions) -> RenderResult<Renderer> {
        let gpu = Gpu::open(options)?;
        let pipelines = Pipelines::new(&gpu)?;
        let state = FrameState::new(&gpu.device)?;
        Ok(Renderer {
            gpu,
            pipelines,
            state: Mutex::new(state),
            last_timings: Mutex::new(FrameTimings::default()),
        })
    }

    /// The adapter in use and the MSAA sample count.
    pub fn adapter(&self) -> &AdapterSummary {
        &self.gpu.summary
    }

    /// Where the time of the last successful frame went (wall time per stage).
    pub fn last_timings(&self) -> FrameTimings {
        self.last_timings.lock().map(|t| *t).unwrap_or_default()
    }

    /// One frame: the whole trajectory and the vehicle at `req.t_s`.
    ///
    /// # Errors
    /// [`RenderError::BadField`] naming the field for out-of-range requests,
    /// [`RenderError::BadRun`] for unusable telemetry, [`RenderError::Gpu`].
    pub fn render_frame(&self, run: &Run, req: &FrameRequest) -> RenderResult<RgbaImage> {
        validate_run(run)?;
        let (t0, t1) = time_range(run);
        let t = req.t_s.unwrap_or(t1);
        if !t.is_finite() || t < t0 || t > t1 {
            return Err(RenderError::bad_field(
                "t_s",
                t,
                format!("{t0}..={t1} s (the run's time span)"),
            ));
        }
        self.render_spec(
            run,
            &SceneSpec {
                size: req.size,
                camera: req.camera,
                color_by: req.color_by,
                layers: req.layers,
                pose_times_s: vec![t],
                frame_window_s: None,
                vehicle_scale: req.vehicle_scale,
            },
        )
    }

    /// A time-lapse composite of `req.poses` evenly spaced poses.
    ///
    /// # Errors
    /// As [`Renderer::render_frame`]; `poses`, `start_s` and `end_s` are validated.
    pub fn render_timelapse(&self, run: &Run, req: &TimelapseRequest) -> RenderResult<RgbaImage> {
        validate_run(run)?;
        if !POSES_RANGE.contains(&req.poses) {
            return Err(RenderError::bad_field(
                "poses",
                req.poses,
                format!("{}..={}", POSES_RANGE.start(), POSES_RANGE.end()),
            ));
        }
        let (t0, t1) = time_range(run);
        let span = format!("{t0}..={t1} s (the run's time span)");
        let start = req.start_s.unwrap_or(t0);
        let end = req.end_s.unwrap_or(t1);
        if !start.is_finite() || start < t0 || start > t1 {
            return Err(RenderError::bad_field("start_s", start, span));
        }
        if !end.is_finite() || end < start || end > t1 {
            return Err(RenderError::bad_field(
                "end_s",
                end,
                format!("start_s..={t1} s"),
            ));
        }
        let n = req.poses;
        let times = (0..n)
            .map(|i| {
                if n == 1 {
                    start
                } else {
                    start + (end - start) * f64::from(i) / f64::from(n - 1)
                }
            })
            .collect();
        self.render_spec(
            run,
            &SceneSpec {
                size: req.size,
                camera: req.camera,
                color_by: req.color_by,
                layers: req.layers,
                pose_times_s: times,
                frame_window_s: Some((start, end)),
                vehicle_scale: req.vehicle_scale,
            },
        )
    }

    /// A heat map figure for a paper (see [`HeatmapFigure`]): white
    /// background, the cells, the contour, the marker, axes with ticks and
    /// labels, the colour bar, the title and the legend.
    ///
    /// # Errors
    /// [`RenderError::BadField`] naming the field of an invalid figure
    /// ([`HeatmapFigure::validate`]), [`RenderError::Gpu`].
    pub fn render_heatmap(&self, fig: &HeatmapFigure) -> RenderResult<RgbaImage> {
        let layout = fig.layout()?;
        self.draw(fig.size, |scene| {
            scene.heatmap(fig, &layout);
            Ok(())
        })
    }

    fn render_spec(&self, run: &Run, spec: &SceneSpec) -> RenderResult<RgbaImage> {
        spec.size.validate()?;
        self.draw(spec.size, |scene| scene.build(run, spec).map(|_| ()))
    }

    /// Builds the scene of a `size` image with `build`, draws it and reads
    /// it back.
    fn draw(
        &self,
        size: ImageSize,
        build: impl FnOnce(&mut SceneBuilder) -> RenderResult<()>,
    ) -> RenderResult<RgbaImage> {
        let Gpu { device, queue, .. } = &self.gpu;
        let mut guard = self
            .state
            .lock()
            .map_err(|_| RenderError::Gpu("renderer lock poisoned".into()))?;
        let st = &mut *guard;
        let t_start = std::time::Instant::now();
        build(&mut st.scene)?;
        let (w, h) = (size.width, size.height);
        if self.gpu.shader_resolve {
            st.resolve_tiles.build(&st.scene, w, h);
            st.buffers.tiles.write(
                device,
                queue,
                bytemuck::cast_slice(&st.resolve_tiles.vertices),
            );
        }
        if st
            .targets
            .as_ref()
            .is_none_or(|t| t.width != w || t.height != h)
        {
            st.targets = None; // free the old targets before allocating new ones
            st.targets = Some(Targets::new(
                &self.gpu,
                &self.pipelines.mesh_layer_bgl,
                w,
                h,
            ));
        }
        let Some(targets) = st.targets.as_ref() else {
            return Err(RenderError::Gpu("render targets missing".into()));
        };

        let t_scene = std::time::Instant::now();
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let oom = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        queue.write_buffer(
            &self.pipelines.uniforms,
            0,
            bytemuck::bytes_of(&st.scene.globals),
        );
        st.buffers.upload_scene(&st.scene, device, queue);

        let t_upload = std::time::Instant::now();
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("frame"),
        });
        encode_frame(
            &self.pipelines,
            &mut encoder,
            &*st,
            targets,
            self.gpu.shader_resolve,
        );
        targets.encode_readback(&mut encoder);
        queue.submit([encoder.finish()]);
        let t_submit = std::time::Instant::now();

        targets.map_readback(device)?;
        let t_gpu = std::time::Instant::now();
        let data = targets.read_pixels()?;
        let t_read = std::time::Instant::now();
        let ms = |a: std::time::Instant, b: std::time::Instant| (b - a).as_secs_f64() * 1e3;
        if let Ok(mut last) = self.last_timings.lock() {
            *last = FrameTimings {
                scene_ms: ms(t_start, t_scene),
                upload_ms: ms(t_scene, t_upload),
                encode_ms: ms(t_upload, t_submit),
                gpu_ms: ms(t_submit, t_gpu),
                readback_ms: ms(t_gpu, t_read),
                mesh_triangles: st.scene.mesh_indices.len() / 3,
                resolve_tiles: st.resolve_tiles.vertices.len() / 6,
            };
        }
        if let Some(e) = pollster::block_on(oom.pop()) {
            return Err(RenderError::Gpu(format!("out of memory: {e}")));
        }
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(RenderError::Gpu(e.to_string()));
        }
        if let Some(e) = self.gpu.uncaptured.lock().ok().and_then(|mut s| s.take()) {
            return Err(RenderError::Gpu(e));
        }
        Ok(RgbaImage::from_raw(w, h, data))
    }
}
