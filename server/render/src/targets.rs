//! The offscreen targets of one image size — the single-sampled sRGB colour
//! target, the multisampled colour target (the mesh layer), depth — and the
//! readback of the image into CPU memory.

use crate::adapter::Gpu;
use crate::error::{RenderError, RenderResult};

pub(crate) const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
pub(crate) const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// The multisampled mesh layer of the shader resolve, where the adapter
/// multisamples it: linear half floats, so no sample is encoded to sRGB on
/// write and decoded on read (the image is still encoded once, by the 1×
/// sRGB target). Otherwise the layer is [`COLOR_FORMAT`].
pub(crate) const MESH_LAYER_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

pub(crate) struct Targets {
    pub width: u32,
    pub height: u32,
    pub msaa: Option<wgpu::TextureView>,
    /// The MSAA colour target bound for the shader resolve.
    pub mesh_layer: Option<wgpu::BindGroup>,
    pub resolve: wgpu::Texture,
    pub resolve_view: wgpu::TextureView,
    pub depth_view: wgpu::TextureView,
    pub readback: wgpu::Buffer,
    pub padded_row_bytes: u32,
}

impl Targets {
    /// Targets of `width` × `height` for `gpu`'s sample count and layer
    /// format; `mesh_layer_bgl` lays out the mesh layer's bind group (shader
    /// resolve only).
    pub fn new(
        gpu: &Gpu,
        mesh_layer_bgl: &wgpu::BindGroupLayout,
        width: u32,
        height: u32,
    ) -> Targets {
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let samples = gpu.summary.msaa_samples;
        let tex = |label, format, sample_count, usage| {
            gpu.device.create_texture(&wgpu::TextureDescriptor {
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
                gpu.layer_format,
                samples,
                if gpu.shader_resolve {
                    wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING
                } else {
                    // (GL resolves a texture with TEXTURE_BINDING to zeros.)
                    wgpu::TextureUsages::RENDER_ATTACHMENT
                },
            )
            .create_view(&Default::default())
        });
        let mesh_layer = msaa.as_ref().filter(|_| gpu.shader_resolve).map(|view| {
            gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("mesh layer"),
                layout: mesh_layer_bgl,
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
        let readback = gpu.device.create_buffer(&wgpu::BufferDescriptor {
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

    /// Copies the image into the readback buffer (rows padded to
    /// `padded_row_bytes`).
    pub fn encode_readback(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &self.resolve,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row_bytes),
                    rows_per_image: Some(self.height),
                },
            },
            wgpu::Extent3d {
                width: self.width,
                height: self.height,
                depth_or_array_layers: 1,
            },
        );
    }

    /// Maps the readback buffer, waiting for the submitted work to finish.
    ///
    /// # Errors
    /// [`RenderError::Gpu`] when polling or mapping fails.
    pub fn map_readback(&self, device: &wgpu::Device) -> RenderResult<()> {
        let (tx, rx) = std::sync::mpsc::channel();
        self.readback.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| RenderError::Gpu(format!("poll: {e}")))?;
        let mapped = rx
            .recv()
            .map_err(|_| RenderError::Gpu("readback callback dropped".into()))?;
        mapped.map_err(|e| RenderError::Gpu(format!("readback map: {e}")))
    }

    /// The mapped image's rows without their padding (RGBA, top row first);
    /// unmaps the buffer.
    ///
    /// # Errors
    /// [`RenderError::Gpu`] when the mapped range cannot be read.
    pub fn read_pixels(&self) -> RenderResult<Vec<u8>> {
        let row = (self.width * 4) as usize;
        let mut data = Vec::with_capacity(row * self.height as usize);
        {
            let view = self
                .readback
                .get_mapped_range(..)
                .map_err(|e| RenderError::Gpu(format!("readback range: {e}")))?;
            for y in 0..self.height as usize {
                let start = y * self.padded_row_bytes as usize;
                data.extend_from_slice(&view[start..start + row]);
            }
        }
        self.readback.unmap();
        Ok(data)
    }
}
