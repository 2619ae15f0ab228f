//! The wgpu side: adapter choice, pipelines, offscreen targets, readback.

use std::sync::{Arc, Mutex};

use aerobat_sim::Run;

use crate::error::{RenderError, RenderResult};
use crate::image::RgbaImage;
use crate::request::{FrameRequest, POSES_RANGE, TimelapseRequest};
use crate::scene::{MeshVertex, OverlayVertex, SceneBuilder, SceneSpec, time_range};

/// The WGSL source of all pipelines (compiled into the binary).
const SCENE_WGSL: &str = include_str!("../../../assets/shaders/scene.wgsl");

const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// The multisampled mesh layer of the shader resolve, where the adapter
/// multisamples it: linear half floats, so no sample is encoded to sRGB on
/// write and decoded on read (the image is still encoded once, by the 1×
/// sRGB target). Otherwise the layer is [`COLOR_FORMAT`].
const MESH_LAYER_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// Which graphics API to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BackendChoice {
    /// `WGPU_BACKEND` if set (`vulkan`, `gl`, …), else Vulkan then GL.
    #[default]
    FromEnv,
    Vulkan,
    Gl,
}

/// How to set up the renderer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RenderOptions {
    pub backend: BackendChoice,
    /// Samples per pixel wanted (1 or 4); 4 falls back to 1 where the adapter
    /// cannot multisample the colour and depth formats.
    pub msaa_samples: u32,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            backend: BackendChoice::FromEnv,
            msaa_samples: 4,
        }
    }
}

/// What the renderer runs on.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AdapterSummary {
    /// `"vulkan"` or `"gl"`.
    pub backend: String,
    /// Adapter name, e.g. `llvmpipe (LLVM 15.0.6, 256 bits)`.
    pub name: String,
    pub driver: String,
    /// `"cpu"`, `"discrete_gpu"`, …
    pub device_type: String,
    /// MSAA samples in use (1 or 4).
    pub msaa_samples: u32,
}

/// The Debian packages providing a software driver for `backends`.
pub(crate) fn driver_hint(backends: wgpu::Backends) -> String {
    let mut parts = Vec::new();
    if backends.contains(wgpu::Backends::VULKAN) {
        parts.push("for Vulkan (lavapipe) install `libvulkan1 mesa-vulkan-drivers`");
    }
    if backends.contains(wgpu::Backends::GL) {
        parts.push("for GL (llvmpipe) install `libegl1 libegl-mesa0 libgl1-mesa-dri`");
    }
    if parts.is_empty() {
        return "WGPU_BACKEND selects no backend this build supports: use `vulkan` or `gl`".into();
    }
    format!(
        "{} (apt-get install -y …; a GPU driver works too; set XDG_RUNTIME_DIR)",
        parts.join("; ")
    )
}

/// `"vulkan, gl"` for the requested backends.
fn backends_list(backends: wgpu::Backends) -> String {
    let names: Vec<&str> = [
        (wgpu::Backends::VULKAN, "vulkan"),
        (wgpu::Backends::GL, "gl"),
        (wgpu::Backends::METAL, "metal"),
        (wgpu::Backends::DX12, "dx12"),
        (wgpu::Backends::BROWSER_WEBGPU, "webgpu"),
    ]
    .into_iter()
    .filter(|(b, _)| backends.contains(*b))
    .map(|(_, n)| n)
    .collect();
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}

fn backend_name(b: wgpu::Backend) -> String {
    match b {
        wgpu::Backend::Vulkan => "vulkan".into(),
        wgpu::Backend::Gl => "gl".into(),
        other => format!("{other:?}").to_lowercase(),
    }
}

struct Targets {
    width: u32,
    height: u32,
    msaa: Option<wgpu::TextureView>,
    /// The MSAA colour target bound for the shader resolve.
    mesh_layer: Option<wgpu::BindGroup>,
    resolve: wgpu::Texture,
    resolve_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
    readback: wgpu::Buffer,
    padded_row_bytes: u32,
}

/// A GPU buffer that grows (by powers of two) and is never shrunk.
struct GrowBuffer {
    buffer: wgpu::Buffer,
    usage: wgpu::BufferUsages,
    label: &'static str,
}

impl GrowBuffer {
    fn new(device: &wgpu::Device, label: &'static str, usage: wgpu::BufferUsages) -> Self {
        let usage = usage | wgpu::BufferUsages::COPY_DST;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: 4096,
            usage,
            mapped_at_creation: false,
        });
        GrowBuffer {
            buffer,
            usage,
            label,
        }
    }

    fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) {
        let need = (bytes.len() as u64).next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT);
        if need > self.buffer.size() {
            self.buffer = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(self.label),
                size: need.next_power_of_two(),
                usage: self.usage,
                mapped_at_creation: false,
            });
        }
        if bytes.len().is_multiple_of(4) {
            queue.write_buffer(&self.buffer, 0, bytes);
        } else {
            let mut padded = bytes.to_vec();
            padded.resize(need as usize, 0);
            queue.write_buffer(&self.buffer, 0, &padded);
        }
    }
}

struct FrameState {
    scene: SceneBuilder,
    targets: Option<Targets>,
    vertices: GrowBuffer,
    indices: GrowBuffer,
    overlay: GrowBuffer,
    /// Pixel-space quads over the tiles the meshes touch (MSAA path).
    tiles: GrowBuffer,
    tile_vertices: Vec<[f32; 2]>,
    tile_mask: Vec<bool>,
    screen_px: Vec<[f32; 2]>,
}

/// Side of the square tiles the shader resolve covers, pixels.
const TILE_PX: u32 = 8;

/// One pipeline's settings (the rest is shared).
#[derive(Clone)]
struct PipelineSpec<'a> {
    label: &'a str,
    layout: Option<&'a wgpu::PipelineLayout>,
    vs: &'a str,
    fs: &'a str,
    buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    depth: Option<(bool, wgpu::CompareFunction)>,
    samples: u32,
    blend: Option<wgpu::BlendState>,
    write_mask: wgpu::ColorWrites,
    cull_mode: Option<wgpu::Face>,
    format: wgpu::TextureFormat,
}

impl Default for PipelineSpec<'_> {
    fn default() -> Self {
        PipelineSpec {
            label: "",
            layout: None,
            vs: "",
            fs: "",
            buffers: &[],
            depth: None,
            samples: 1,
            blend: None,
            write_mask: wgpu::ColorWrites::ALL,
            cull_mode: None,
            format: COLOR_FORMAT,
        }
    }
}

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
    device: wgpu::Device,
    queue: wgpu::Queue,
    summary: AdapterSummary,
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    mesh_pipeline: wgpu::RenderPipeline,
    closed_mesh_pipeline: wgpu::RenderPipeline,
    ground_pipeline: wgpu::RenderPipeline,
    ground_flat_pipeline: wgpu::RenderPipeline,
    ground_edge_pipeline: wgpu::RenderPipeline,
    ground_depth_pipeline: wgpu::RenderPipeline,
    resolve_pipeline: wgpu::RenderPipeline,
    tile_clear_pipeline: wgpu::RenderPipeline,
    overlay_pipeline: wgpu::RenderPipeline,
    tex_bgl: wgpu::BindGroupLayout,
    /// MSAA through the single-sampled ground and the tile shader resolve
    /// (Vulkan); otherwise everything multisampled and resolved by the driver.
    shader_resolve: bool,
    /// Format of the multisampled colour target (see [`MESH_LAYER_FORMAT`]).
    layer_format: wgpu::TextureFormat,
    state: Mutex<FrameState>,
    last_timings: Mutex<FrameTimings>,
    uncaptured: Arc<Mutex<Option<String>>>,
}

impl std::fmt::Debug for Renderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Renderer")
            .field("adapter", &self.summary)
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
        if options.msaa_samples != 1 && options.msaa_samples != 4 {
            return Err(RenderError::bad_field(
                "msaa_samples",
                options.msaa_samples,
                "1 or 4",
            ));
        }
        let backends = match options.backend {
            BackendChoice::FromEnv => {
                wgpu::Backends::from_env().unwrap_or(wgpu::Backends::VULKAN | wgpu::Backends::GL)
            }
            BackendChoice::Vulkan => wgpu::Backends::VULKAN,
            BackendChoice::Gl => wgpu::Backends::GL,
        };
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = backends;
        desc.flags = wgpu::InstanceFlags::default().with_env();
        desc.backend_options = wgpu::BackendOptions::from_env_or_default();
        let instance = wgpu::Instance::new(desc);
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            ..Default::default()
        }))
        .map_err(|e| RenderError::NoAdapter {
            backends: backends_list(backends),
            hint: format!("{}; wgpu said: {e}", driver_hint(backends)),
        })?;
        let info = adapter.get_info();
        let supports = |f: wgpu::TextureFormat, n: u32| {
            adapter
                .get_texture_format_features(f)
                .flags
                .sample_count_supported(n)
        };
        let samples = if options.msaa_samples == 4
            && supports(COLOR_FORMAT, 4)
            && supports(DEPTH_FORMAT, 4)
        {
            4
        } else {
            1
        };
        // On GL (llvmpipe) the shader resolve read back an empty mesh
        // layer; GL keeps the driver resolve.
        let shader_resolve = samples > 1 && info.backend == wgpu::Backend::Vulkan;
        let layer_format = if shader_resolve && supports(MESH_LAYER_FORMAT, samples) {
            MESH_LAYER_FORMAT
        } else {
            COLOR_FORMAT
        };
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("aerobat-render"),
            required_features: wgpu::Features::empty(),
            required_limits: adapter.limits(),
            ..Default::default()
        }))
        .map_err(|e| RenderError::Device {
            adapter: info.name.clone(),
            message: e.to_string(),
        })?;
        let uncaptured: Arc<Mutex<Option<String>>> = Arc::new(Mutex::new(None));
        {
            let slot = Arc::clone(&uncaptured);
            device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
                if let Ok(mut s) = slot.lock() {
                    s.get_or_insert_with(|| e.to_string());
                }
            }));
        }
        let summary = AdapterSummary {
            backend: backend_name(info.backend),
            name: info.name.clone(),
            driver: format!("{} {}", info.driver, info.driver_info)
                .trim()
                .to_owned(),
            device_type: format!("{:?}", info.device_type).to_lowercase(),
            msaa_samples: samples,
        };

        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(SCENE_WGSL.into()),
        });
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<crate::scene::Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &bgl,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniforms.as_entire_binding(),
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&bgl)],
            immediate_size: 0,
        });
        let mesh_attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4];
        let overlay_attrs = wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x4];
        let tex_bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("mesh layer"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: false },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: true,
                },
                count: None,
            }],
        });
        let resolve_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("resolve"),
            bind_group_layouts: &[Some(&bgl), Some(&tex_bgl)],
            immediate_size: 0,
        });
        let make = |p: PipelineSpec<'_>| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(p.label),
                layout: Some(p.layout.unwrap_or(&layout)),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some(p.vs),
                    compilation_options: Default::default(),
                    buffers: p.buffers,
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    front_face: wgpu::FrontFace::Ccw,
                    cull_mode: p.cull_mode,
                    ..Default::default()
                },
                depth_stencil: p.depth.map(|(write, compare)| wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(write),
                    depth_compare: Some(compare),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState {
                    count: p.samples,
                    mask: !0,
                    alpha_to_coverage_enabled: false,
                },
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some(p.fs),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: p.format,
                        blend: p.blend,
                        write_mask: p.write_mask,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let mesh_buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<MeshVertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &mesh_attrs,
        })];
        let depth_less = Some((true, wgpu::CompareFunction::Less));
        let mesh_spec = PipelineSpec {
            label: "mesh",
            vs: "vs_mesh",
            fs: "fs_mesh",
            buffers: &mesh_buffers,
            depth: depth_less,
            samples,
            format: layer_format,
            ..PipelineSpec::default()
        };
        // Closed meshes (tube, vehicle, arrow heads): their back faces are
        // hidden by their front faces, so culling them changes no pixel and
        // halves their rasterization.
        let closed_mesh_pipeline = make(PipelineSpec {
            label: "closed mesh",
            cull_mode: Some(wgpu::Face::Back),
            ..mesh_spec.clone()
        });
        let mesh_pipeline = make(mesh_spec);
        let ground_pipeline = make(PipelineSpec {
            label: "ground",
            vs: "vs_ground",
            fs: "fs_ground",
            depth: depth_less,
            samples,
            ..PipelineSpec::default()
        });
        // The MSAA path: ground single-sampled (analytic edge antialiasing),
        // the ground's depth only where it can hide a mesh, and the mesh
        // layer resolved by a shader over the tiles that meshes touch.
        let ground_flat_pipeline = make(PipelineSpec {
            label: "ground flat",
            vs: "vs_ground_flat",
            fs: "fs_ground",
            ..PipelineSpec::default()
        });
        let ground_edge_pipeline = make(PipelineSpec {
            label: "ground edge",
            vs: "vs_ground_flat",
            fs: "fs_ground_flat",
            blend: Some(wgpu::BlendState::ALPHA_BLENDING),
            ..PipelineSpec::default()
        });
        let ground_depth_pipeline = make(PipelineSpec {
            label: "ground depth",
            vs: "vs_ground",
            fs: "fs_depth_only",
            depth: depth_less,
            samples,
            write_mask: wgpu::ColorWrites::empty(),
            format: layer_format,
            ..PipelineSpec::default()
        });
        let tile_attrs = wgpu::vertex_attr_array![0 => Float32x2];
        let tile_buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: 8,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &tile_attrs,
        })];
        let tile_clear_pipeline = make(PipelineSpec {
            label: "tile clear",
            vs: "vs_tile_clear",
            fs: "fs_clear",
            buffers: &tile_buffers,
            depth: Some((true, wgpu::CompareFunction::Always)),
            samples,
            format: layer_format,
            ..PipelineSpec::default()
        });
        let resolve_pipeline = make(PipelineSpec {
            label: "resolve",
            layout: Some(&resolve_layout),
            vs: "vs_tile",
            fs: "fs_resolve",
            buffers: &tile_buffers,
            blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
            ..PipelineSpec::default()
        });
        // The overlay (legend, numbers) is drawn after the MSAA resolve, into
        // the single-sampled target: pixel-aligned text needs no
        // antialiasing, and single-sampled triangles are much cheaper on
        // software rasterizers.
        let overlay_buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<OverlayVertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &overlay_attrs,
        })];
        let overlay_pipeline = make(PipelineSpec {
            label: "overlay",
            vs: "vs_overlay",
            fs: "fs_overlay",
            buffers: &overlay_buffers,
            blend: Some(wgpu::BlendState::ALPHA_BLENDING),
            ..PipelineSpec::default()
        });
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(RenderError::Gpu(format!("pipeline creation: {e}")));
        }
        let state = FrameState {
            scene: SceneBuilder::new()?,
            targets: None,
            vertices: GrowBuffer::new(&device, "mesh vertices", wgpu::BufferUsages::VERTEX),
            indices: GrowBuffer::new(&device, "mesh indices", wgpu::BufferUsages::INDEX),
            overlay: GrowBuffer::new(&device, "overlay vertices", wgpu::BufferUsages::VERTEX),
            tiles: GrowBuffer::new(&device, "resolve tiles", wgpu::BufferUsages::VERTEX),
            tile_vertices: Vec::new(),
            tile_mask: Vec::new(),
            screen_px: Vec::new(),
        };
        Ok(Renderer {
            device,
            queue,
            summary,
            uniforms,
            bind_group,
            mesh_pipeline,
            closed_mesh_pipeline,
            ground_pipeline,
            ground_flat_pipeline,
            ground_edge_pipeline,
            ground_depth_pipeline,
            resolve_pipeline,
            tile_clear_pipeline,
            overlay_pipeline,
            tex_bgl,
            shader_resolve,
            layer_format,
            state: Mutex::new(state),
            last_timings: Mutex::new(FrameTimings::default()),
            uncaptured,
        })
    }

    /// The adapter in use and the MSAA sample count.
    pub fn adapter(&self) -> &AdapterSummary {
        &self.summary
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
        crate::scene::validate_run(run)?;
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
        crate::scene::validate_run(run)?;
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

    fn render_spec(&self, run: &Run, spec: &SceneSpec) -> RenderResult<RgbaImage> {
        spec.size.validate()?;
        let mut guard = self
            .state
            .lock()
            .map_err(|_| RenderError::Gpu("renderer lock poisoned".into()))?;
        let st = &mut *guard;
        let t_start = std::time::Instant::now();
        st.scene.build(run, spec)?;
        let (w, h) = (spec.size.width, spec.size.height);
        if self.shader_resolve {
            mesh_tiles(st, w, h);
            st.tiles.write(
                &self.device,
                &self.queue,
                bytemuck::cast_slice(&st.tile_vertices),
            );
        }
        if st
            .targets
            .as_ref()
            .is_none_or(|t| t.width != w || t.height != h)
        {
            st.targets = None; // free the old targets before allocating new ones
            st.targets = Some(self.create_targets(w, h));
        }
        let Some(targets) = st.targets.as_ref() else {
            return Err(RenderError::Gpu("render targets missing".into()));
        };

        let t_scene = std::time::Instant::now();
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let oom = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        self.queue
            .write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&st.scene.globals));
        st.vertices.write(
            &self.device,
            &self.queue,
            bytemuck::cast_slice(&st.scene.mesh_vertices),
        );
        st.indices.write(
            &self.device,
            &self.queue,
            bytemuck::cast_slice(&st.scene.mesh_indices),
        );
        st.overlay.write(
            &self.device,
            &self.queue,
            bytemuck::cast_slice(&st.scene.overlay),
        );

        let t_upload = std::time::Instant::now();
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        match (&targets.msaa, &targets.mesh_layer) {
            (Some(msaa), Some(mesh_layer)) if self.shader_resolve => {
                self.encode_msaa(&mut encoder, st, targets, msaa, mesh_layer);
            }
            _ => self.encode_single(&mut encoder, st, targets),
        }
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &targets.resolve,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &targets.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(targets.padded_row_bytes),
                    rows_per_image: Some(h),
                },
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
        self.queue.submit([encoder.finish()]);
        let t_submit = std::time::Instant::now();

        let (tx, rx) = std::sync::mpsc::channel();
        targets
            .readback
            .map_async(wgpu::MapMode::Read, .., move |r| {
                let _ = tx.send(r);
            });
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| RenderError::Gpu(format!("poll: {e}")))?;
        let mapped = rx
            .recv()
            .map_err(|_| RenderError::Gpu("readback callback dropped".into()))?;
        mapped.map_err(|e| RenderError::Gpu(format!("readback map: {e}")))?;
        let t_gpu = std::time::Instant::now();
        let row = (w * 4) as usize;
        let mut data = Vec::with_capacity(row * h as usize);
        {
            let view = targets
                .readback
                .get_mapped_range(..)
                .map_err(|e| RenderError::Gpu(format!("readback range: {e}")))?;
            for y in 0..h as usize {
                let start = y * targets.padded_row_bytes as usize;
                data.extend_from_slice(&view[start..start + row]);
            }
        }
        targets.readback.unmap();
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
                resolve_tiles: st.tile_vertices.len() / 6,
            };
        }
        if let Some(e) = pollster::block_on(oom.pop()) {
            return Err(RenderError::Gpu(format!("out of memory: {e}")));
        }
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(RenderError::Gpu(e.to_string()));
        }
        if let Some(e) = self.uncaptured.lock().ok().and_then(|mut s| s.take()) {
            return Err(RenderError::Gpu(e));
        }
        Ok(RgbaImage::from_raw(w, h, data))
    }

    /// Clear colour of the image.
    fn background() -> wgpu::Color {
        let bg = crate::color::background();
        wgpu::Color {
            r: f64::from(bg[0]),
            g: f64::from(bg[1]),
            b: f64::from(bg[2]),
            a: 1.0,
        }
    }

    /// Meshes and ground in one pass (multisampled and resolved by the
    /// driver when MSAA is on), then the overlay single-sampled.
    fn encode_single(&self, encoder: &mut wgpu::CommandEncoder, st: &FrameState, t: &Targets) {
        {
            let (view, resolve_target) = match &t.msaa {
                Some(msaa) => (msaa, Some(&t.resolve_view)),
                None => (&t.resolve_view, None),
            };
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("scene"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(Self::background()),
                        store: if t.msaa.is_some() {
                            wgpu::StoreOp::Discard
                        } else {
                            wgpu::StoreOp::Store
                        },
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &t.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &self.bind_group, &[]);
            self.draw_meshes(&mut pass, st);
            if st.scene.draw_ground {
                pass.set_pipeline(&self.ground_pipeline);
                pass.draw(0..6, 0..1);
            }
        }
        let mut pass = Self::load_pass(encoder, &t.resolve_view, "overlay");
        pass.set_bind_group(0, &self.bind_group, &[]);
        self.draw_overlay(&mut pass, st);
    }

    /// With MSAA (see `docs/render.md`): first the meshes into the
    /// multisampled target cleared transparent over the tiles they touch
    /// (with the ground's depth only where it can hide a mesh); then one
    /// single-sampled pass: the background and the ground into the image,
    /// the mesh layer resolved by a shader over those tiles and blended
    /// (premultiplied) over the ground, and the overlay. Same picture as
    /// resolving everything multisampled, at a fraction of the cost on
    /// software rasterizers, whose MSAA resolve and per-sample ground
    /// shading dominate otherwise.
    fn encode_msaa(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        st: &FrameState,
        t: &Targets,
        msaa: &wgpu::TextureView,
        mesh_layer: &wgpu::BindGroup,
    ) {
        let n_tiles = st.tile_vertices.len() as u32;
        let tb = std::mem::size_of_val(st.tile_vertices.as_slice()) as u64;
        let meshes = !st.scene.mesh_indices.is_empty() && n_tiles > 0;
        if meshes {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("meshes"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: msaa,
                    depth_slice: None,
                    resolve_target: None,
                    // Cleared over the tiles only (below).
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Load,
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &t.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Load,
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &self.bind_group, &[]);
            pass.set_pipeline(&self.tile_clear_pipeline);
            pass.set_vertex_buffer(0, st.tiles.buffer.slice(..tb));
            pass.draw(0..n_tiles, 0..1);
            if st.scene.draw_ground && ground_can_hide_meshes(&st.scene) {
                pass.set_pipeline(&self.ground_depth_pipeline);
                pass.draw(0..6, 0..1);
            }
            self.draw_meshes(&mut pass, st);
        }
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("ground + resolve + overlay"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &t.resolve_view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(Self::background()),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &self.bind_group, &[]);
        if st.scene.draw_ground {
            // Opaque centre, then the blended ring over the edge.
            pass.set_pipeline(&self.ground_flat_pipeline);
            pass.draw(0..6, 0..1);
            pass.set_pipeline(&self.ground_edge_pipeline);
            pass.draw(6..54, 0..1);
        }
        if meshes {
            pass.set_bind_group(1, mesh_layer, &[]);
            pass.set_pipeline(&self.resolve_pipeline);
            pass.set_vertex_buffer(0, st.tiles.buffer.slice(..tb));
            pass.draw(0..n_tiles, 0..1);
        }
        self.draw_overlay(&mut pass, st);
    }

    fn load_pass<'e>(
        encoder: &'e mut wgpu::CommandEncoder,
        view: &wgpu::TextureView,
        label: &str,
    ) -> wgpu::RenderPass<'e> {
        encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(label),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Load,
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        })
    }

    fn draw_meshes(&self, pass: &mut wgpu::RenderPass<'_>, st: &FrameState) {
        let n_idx = st.scene.mesh_indices.len() as u32;
        if n_idx == 0 {
            return;
        }
        let vb = (std::mem::size_of_val(st.scene.mesh_vertices.as_slice()) as u64).max(4);
        let ib = (std::mem::size_of_val(st.scene.mesh_indices.as_slice()) as u64).max(4);
        pass.set_vertex_buffer(0, st.vertices.buffer.slice(..vb));
        pass.set_index_buffer(st.indices.buffer.slice(..ib), wgpu::IndexFormat::Uint32);
        let n_closed = (st.scene.closed_index_count as u32).min(n_idx);
        if n_closed > 0 {
            pass.set_pipeline(&self.closed_mesh_pipeline);
            pass.draw_indexed(0..n_closed, 0, 0..1);
        }
        if n_closed < n_idx {
            pass.set_pipeline(&self.mesh_pipeline);
            pass.draw_indexed(n_closed..n_idx, 0, 0..1);
        }
    }

    fn draw_overlay(&self, pass: &mut wgpu::RenderPass<'_>, st: &FrameState) {
        let n_ov = st.scene.overlay.len() as u32;
        if n_ov == 0 {
            return;
        }
        pass.set_pipeline(&self.overlay_pipeline);
        let ob = std::mem::size_of_val(st.scene.overlay.as_slice()) as u64;
        pass.set_vertex_buffer(0, st.overlay.buffer.slice(..ob));
        pass.draw(0..n_ov, 0..1);
    }

    fn create_targets(&self, width: u32, height: u32) -> Targets {
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let samples = self.summary.msaa_samples;
        let tex = |label, format, sample_count, usage| {
            self.device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let resolve = tex(
            "colour",
            COLOR_FORMAT,
            1,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        let msaa = (samples > 1).then(|| {
            tex(
                "colour msaa",
                self.layer_format,
                samples,
                if self.shader_resolve {
                    wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING
                } else {
                    // (GL resolves a texture with TEXTURE_BINDING to zeros.)
                    wgpu::TextureUsages::RENDER_ATTACHMENT
                },
            )
            .create_view(&Default::default())
        });
        let mesh_layer = msaa.as_ref().filter(|_| self.shader_resolve).map(|view| {
            self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("mesh layer"),
                layout: &self.tex_bgl,
                entries: &[wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(view),
                }],
            })
        });
        let depth = tex(
            "depth",
            DEPTH_FORMAT,
            samples,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let padded_row_bytes = (width * 4).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let readback = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: u64::from(padded_row_bytes) * u64::from(height),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Targets {
            width,
            height,
            msaa,
            mesh_layer,
            resolve_view: resolve.create_view(&Default::default()),
            resolve,
            depth_view: depth.create_view(&Default::default()),
            readback,
            padded_row_bytes,
        }
    }
}

/// Whether the ground can hide part of a mesh: a mesh below n3 = 0, or the
/// camera below the ground. Otherwise its depth is not needed with the meshes.
fn ground_can_hide_meshes(scene: &SceneBuilder) -> bool {
    scene.globals.eye_world[2] <= 0.0 || scene.mesh_vertices.iter().any(|v| v.pos[2] < 0.0)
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

/// Fills `st.tile_vertices` with pixel-space quads (two triangles each,
/// runs of tiles merged along rows) over every [`TILE_PX`] tile that a mesh
/// triangle touches (dilated by a pixel, [`mark_triangle_tiles`]); a
/// triangle crossing the camera plane marks every tile.
fn mesh_tiles(st: &mut FrameState, width: u32, height: u32) {
    let tw = width.div_ceil(TILE_PX) as usize;
    let th = height.div_ceil(TILE_PX) as usize;
    st.tile_mask.clear();
    st.tile_mask.resize(tw * th, false);
    st.tile_vertices.clear();
    let m = st.scene.globals.view_proj;
    let (wf, hf) = (width as f32, height as f32);
    st.screen_px.clear();
    st.screen_px.extend(st.scene.mesh_vertices.iter().map(|v| {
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
    for tri in st.scene.mesh_indices.chunks_exact(3) {
        let mut p = [[0.0f32; 2]; 3];
        let mut behind = false;
        for (k, &i) in tri.iter().enumerate() {
            p[k] = st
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
        mark_triangle_tiles(&mut st.tile_mask, tw, th, p, wf, hf);
    }
    if all {
        st.tile_mask.fill(true);
    }
    for y in 0..th {
        let row = &st.tile_mask[y * tw..(y + 1) * tw];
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
            st.tile_vertices.extend_from_slice(&[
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
