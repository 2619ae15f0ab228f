//! What the renderer keeps between frames: the CPU scene, the targets of the
//! last image size, the resolve tiles and the GPU buffers they are uploaded to.

use crate::error::RenderResult;
use crate::scene::SceneBuilder;
use crate::targets::Targets;
use crate::tiles::ResolveTiles;

/// A GPU buffer that grows (by powers of two) and is never shrunk.
pub(crate) struct GrowBuffer {
    pub buffer: wgpu::Buffer,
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

    pub fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) {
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

/// The frame's vertex and index buffers on the GPU.
pub(crate) struct GpuBuffers {
    pub vertices: GrowBuffer,
    pub indices: GrowBuffer,
    pub overlay: GrowBuffer,
    /// Pixel-space quads over the tiles the meshes touch (MSAA path).
    pub tiles: GrowBuffer,
}

impl GpuBuffers {
    fn new(device: &wgpu::Device) -> GpuBuffers {
        GpuBuffers {
            vertices: GrowBuffer::new(device, "mesh vertices", wgpu::BufferUsages::VERTEX),
            indices: GrowBuffer::new(device, "mesh indices", wgpu::BufferUsages::INDEX),
            overlay: GrowBuffer::new(device, "overlay vertices", wgpu::BufferUsages::VERTEX),
            tiles: GrowBuffer::new(device, "resolve tiles", wgpu::BufferUsages::VERTEX),
        }
    }

    /// Uploads the scene's mesh vertices, indices and overlay vertices.
    pub fn upload_scene(
        &mut self,
        scene: &SceneBuilder,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) {
        self.vertices
            .write(device, queue, bytemuck::cast_slice(&scene.mesh_vertices));
        self.indices
            .write(device, queue, bytemuck::cast_slice(&scene.mesh_indices));
        self.overlay
            .write(device, queue, bytemuck::cast_slice(&scene.overlay));
    }
}

/// Everything one frame is built in, reused by the next.
pub(crate) struct FrameState {
    pub scene: SceneBuilder,
    /// For the last image size.
    pub targets: Option<Targets>,
    pub buffers: GpuBuffers,
    pub resolve_tiles: ResolveTiles,
}

impl FrameState {
    /// # Errors
    /// [`crate::RenderError::Gpu`] when a built-in mesh does not parse.
    pub fn new(device: &wgpu::Device) -> RenderResult<FrameState> {
        Ok(FrameState {
            scene: SceneBuilder::new()?,
            targets: None,
            buffers: GpuBuffers::new(device),
            resolve_tiles: ResolveTiles::default(),
        })
    }
}
