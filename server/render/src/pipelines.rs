//! The render pipelines of `assets/shaders/scene.wgsl`, one function each,
//! and the bind groups they share: the uniform block ([`Globals`]) at group
//! 0 and, for the shader resolve, the multisampled mesh layer at group 1.

use crate::adapter::Gpu;
use crate::error::{RenderError, RenderResult};
use crate::scene::{Globals, MeshVertex, OverlayVertex};
use crate::targets::{COLOR_FORMAT, DEPTH_FORMAT};

/// The WGSL source of all pipelines (compiled into the binary).
const SCENE_WGSL: &str = include_str!("../../../assets/shaders/scene.wgsl");

/// Vertex buffer of the mesh pipelines: [`MeshVertex`].
const MESH_BUFFERS: &[Option<wgpu::VertexBufferLayout<'static>>] =
    &[Some(wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<MeshVertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4],
    })];

/// Vertex buffer of the tile pipelines: pixel positions (`[f32; 2]`).
const TILE_BUFFERS: &[Option<wgpu::VertexBufferLayout<'static>>] =
    &[Some(wgpu::VertexBufferLayout {
        array_stride: 8,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![0 => Float32x2],
    })];

/// Vertex buffer of the overlay pipeline: [`OverlayVertex`].
const OVERLAY_BUFFERS: &[Option<wgpu::VertexBufferLayout<'static>>] =
    &[Some(wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<OverlayVertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x4],
    })];

/// Depth tested and written, nearer wins.
const DEPTH_LESS: Option<(bool, wgpu::CompareFunction)> = Some((true, wgpu::CompareFunction::Less));

/// The pipelines and the bind groups they share.
pub(crate) struct Pipelines {
    /// The uniform block ([`Globals`]).
    pub uniforms: wgpu::Buffer,
    /// Group 0 of every pipeline: [`Pipelines::uniforms`].
    pub bind_group: wgpu::BindGroup,
    /// Layout of group 1 of the resolve pipeline: the mesh layer.
    pub mesh_layer_bgl: wgpu::BindGroupLayout,
    pub mesh: wgpu::RenderPipeline,
    pub closed_mesh: wgpu::RenderPipeline,
    pub ground: wgpu::RenderPipeline,
    pub ground_flat: wgpu::RenderPipeline,
    pub ground_edge: wgpu::RenderPipeline,
    pub ground_depth: wgpu::RenderPipeline,
    pub resolve: wgpu::RenderPipeline,
    pub tile_clear: wgpu::RenderPipeline,
    pub overlay: wgpu::RenderPipeline,
    pub overlay_opaque: wgpu::RenderPipeline,
}

impl Pipelines {
    /// Compiles the shader and creates the pipelines for `gpu`'s sample
    /// count and mesh layer format.
    ///
    /// # Errors
    /// [`RenderError::Gpu`] when wgpu rejects the shader or a pipeline.
    pub fn new(gpu: &Gpu) -> RenderResult<Pipelines> {
        let device = &gpu.device;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(SCENE_WGSL.into()),
        });
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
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
        let mesh_layer_bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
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
            bind_group_layouts: &[Some(&bgl), Some(&mesh_layer_bgl)],
            immediate_size: 0,
        });
        let f = Factory {
            device,
            shader,
            layout,
            samples: gpu.summary.msaa_samples,
            layer_format: gpu.layer_format,
        };
        let closed_mesh = f.closed_mesh();
        let mesh = f.mesh();
        let ground = f.ground();
        let ground_flat = f.ground_flat();
        let ground_edge = f.ground_edge();
        let ground_depth = f.ground_depth();
        let tile_clear = f.tile_clear();
        let resolve = f.resolve(&resolve_layout);
        let overlay = f.overlay();
        let overlay_opaque = f.overlay_opaque();
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(RenderError::Gpu(format!("pipeline creation: {e}")));
        }
        Ok(Pipelines {
            uniforms,
            bind_group,
            mesh_layer_bgl,
            mesh,
            closed_mesh,
            ground,
            ground_flat,
            ground_edge,
            ground_depth,
            resolve,
            tile_clear,
            overlay,
            overlay_opaque,
        })
    }
}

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

/// What the pipelines share: the device, the shader, the layout of group 0
/// and the multisampled targets' sample count and colour format.
struct Factory<'d> {
    device: &'d wgpu::Device,
    shader: wgpu::ShaderModule,
    layout: wgpu::PipelineLayout,
    samples: u32,
    layer_format: wgpu::TextureFormat,
}

impl Factory<'_> {
    fn make(&self, p: PipelineSpec<'_>) -> wgpu::RenderPipeline {
        self.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(p.label),
                layout: Some(p.layout.unwrap_or(&self.layout)),
                vertex: wgpu::VertexState {
                    module: &self.shader,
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
                    module: &self.shader,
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
    }

    /// The lit meshes (tube, vehicle, arrows, flat marks), multisampled,
    /// into the mesh layer.
    fn mesh_spec(&self) -> PipelineSpec<'static> {
        PipelineSpec {
            label: "mesh",
            vs: "vs_mesh",
            fs: "fs_mesh",
            buffers: MESH_BUFFERS,
            depth: DEPTH_LESS,
            samples: self.samples,
            format: self.layer_format,
            ..PipelineSpec::default()
        }
    }

    /// Two-sided meshes (flat marks, open shafts).
    fn mesh(&self) -> wgpu::RenderPipeline {
        self.make(self.mesh_spec())
    }

    /// Closed meshes (tube, vehicle, arrow heads): their back faces are
    /// hidden by their front faces, so culling them changes no pixel and
    /// halves their rasterization.
    fn closed_mesh(&self) -> wgpu::RenderPipeline {
        self.make(PipelineSpec {
            label: "closed mesh",
            cull_mode: Some(wgpu::Face::Back),
            ..self.mesh_spec()
        })
    }

    /// The ground with the meshes, all multisampled (the driver resolve).
    fn ground(&self) -> wgpu::RenderPipeline {
        self.make(PipelineSpec {
            label: "ground",
            vs: "vs_ground",
            fs: "fs_ground",
            depth: DEPTH_LESS,
            samples: self.samples,
            ..PipelineSpec::default()
        })
    }

    // The MSAA path: ground single-sampled (analytic edge antialiasing),
    // the ground's depth only where it can hide a mesh, and the mesh layer
    // resolved by a shader over the tiles that meshes touch.

    /// The ground's opaque centre, single-sampled.
    fn ground_flat(&self) -> wgpu::RenderPipeline {
        self.make(PipelineSpec {
            label: "ground flat",
            vs: "vs_ground_flat",
            fs: "fs_ground",
            ..PipelineSpec::default()
        })
    }

    /// The ground's ring over its edge, single-sampled and blended.
    fn ground_edge(&self) -> wgpu::RenderPipeline {
        self.make(PipelineSpec {
            label: "ground edge",
            vs: "vs_ground_flat",
            fs: "fs_ground_flat",
            blend: Some(wgpu::BlendState::ALPHA_BLENDING),
            ..PipelineSpec::default()
        })
    }

    /// The ground's depth only, multisampled, where it can hide a mesh.
    fn ground_depth(&self) -> wgpu::RenderPipeline {
        self.make(PipelineSpec {
            label: "ground depth",
            vs: "vs_ground",
            fs: "fs_depth_only",
            depth: DEPTH_LESS,
            samples: self.samples,
            write_mask: wgpu::ColorWrites::empty(),
            format: self.layer_format,
            ..PipelineSpec::default()
        })
    }

    /// Clears the mesh layer (transparent) and the depth (to 1) over the tiles.
    fn tile_clear(&self) -> wgpu::RenderPipeline {
        self.make(PipelineSpec {
            label: "tile clear",
            vs: "vs_tile_clear",
            fs: "fs_clear",
            buffers: TILE_BUFFERS,
            depth: Some((true, wgpu::CompareFunction::Always)),
            samples: self.samples,
            format: self.layer_format,
            ..PipelineSpec::default()
        })
    }

    /// Resolves the mesh layer over the tiles and blends it (premultiplied)
    /// into the image; `layout` adds the mesh layer as group 1.
    fn resolve(&self, layout: &wgpu::PipelineLayout) -> wgpu::RenderPipeline {
        self.make(PipelineSpec {
            label: "resolve",
            layout: Some(layout),
            vs: "vs_tile",
            fs: "fs_resolve",
            buffers: TILE_BUFFERS,
            blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
            ..PipelineSpec::default()
        })
    }

    /// The overlay (legend, numbers) is drawn after the MSAA resolve, into
    /// the single-sampled target: pixel-aligned text needs no antialiasing,
    /// and single-sampled triangles are much cheaper on software
    /// rasterizers.
    fn overlay(&self) -> wgpu::RenderPipeline {
        self.make(PipelineSpec {
            label: "overlay",
            vs: "vs_overlay",
            fs: "fs_overlay",
            buffers: OVERLAY_BUFFERS,
            blend: Some(wgpu::BlendState::ALPHA_BLENDING),
            ..PipelineSpec::default()
        })
    }

    /// The overlay's opaque quads (a figure's background, cells and colour
    /// bar), not blended: blending into the sRGB target costs software
    /// rasterizers a decode and an encode per pixel.
    fn overlay_opaque(&self) -> wgpu::RenderPipeline {
        self.make(PipelineSpec {
            label: "overlay opaque",
            vs: "vs_overlay",
            fs: "fs_overlay",
            buffers: OVERLAY_BUFFERS,
            ..PipelineSpec::default()
        })
    }
}
