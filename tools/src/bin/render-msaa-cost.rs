//! Cost of the empty-pass stages on the current adapter (clear, resolve,
//! copy, map) for a few target formats; a profiling aid:
//! `WGPU_BACKEND=vulkan target/release/render-msaa-cost`.
#![allow(clippy::unwrap_used, clippy::too_many_lines)]

use aerobat_tools::cpu_time::{Clock, time_per_call};

#[derive(Clone, Copy, Debug)]
struct Case {
    samples: u32,
    format: wgpu::TextureFormat,
    depth: Option<wgpu::TextureFormat>,
    resolve: bool,
    copy: bool,
}

fn main() {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::VULKAN);
    let instance = wgpu::Instance::new(desc);
    let adapter = pollster::block_on(instance.request_adapter(&Default::default())).unwrap();
    println!("{:?}", adapter.get_info().name);
    let (device, queue) = pollster::block_on(adapter.request_device(&Default::default())).unwrap();
    let (w, h) = (1280u32, 720u32);
    use wgpu::TextureFormat as F;
    let cases = [
        Case {
            samples: 1,
            format: F::Rgba8UnormSrgb,
            depth: Some(F::Depth32Float),
            resolve: false,
            copy: true,
        },
        Case {
            samples: 4,
            format: F::Rgba8UnormSrgb,
            depth: Some(F::Depth32Float),
            resolve: true,
            copy: true,
        },
        Case {
            samples: 4,
            format: F::Rgba8UnormSrgb,
            depth: None,
            resolve: true,
            copy: true,
        },
        Case {
            samples: 4,
            format: F::Rgba8UnormSrgb,
            depth: Some(F::Depth32Float),
            resolve: false,
            copy: false,
        },
        Case {
            samples: 4,
            format: F::Rgba8UnormSrgb,
            depth: None,
            resolve: false,
            copy: false,
        },
        Case {
            samples: 4,
            format: F::Rgba8Unorm,
            depth: None,
            resolve: true,
            copy: true,
        },
        Case {
            samples: 4,
            format: F::Rgb10a2Unorm,
            depth: None,
            resolve: true,
            copy: true,
        },
        Case {
            samples: 4,
            format: F::Rgba8Unorm,
            depth: Some(F::Depth32Float),
            resolve: true,
            copy: true,
        },
        Case {
            samples: 4,
            format: F::Bgra8UnormSrgb,
            depth: None,
            resolve: true,
            copy: true,
        },
        Case {
            samples: 4,
            format: F::Rgba16Float,
            depth: None,
            resolve: true,
            copy: true,
        },
        Case {
            samples: 4,
            format: F::Rgba8UnormSrgb,
            depth: Some(F::Depth16Unorm),
            resolve: false,
            copy: false,
        },
        Case {
            samples: 4,
            format: F::Rgba8UnormSrgb,
            depth: Some(F::Depth24Plus),
            resolve: false,
            copy: false,
        },
    ];
    for c in cases {
        let size = wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        };
        let tex = |format, sample_count, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: None,
                size,
                mip_level_count: 1,
                sample_count,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let ms = tex(
            c.format,
            c.samples,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        let single = tex(
            c.format,
            1,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        let depth = c
            .depth
            .map(|f| tex(f, c.samples, wgpu::TextureUsages::RENDER_ATTACHMENT));
        let msv = ms.create_view(&Default::default());
        let sv = single.create_view(&Default::default());
        let dv = depth.as_ref().map(|d| d.create_view(&Default::default()));
        let bpp = c.format.block_copy_size(None).unwrap();
        let row = (w * bpp).next_multiple_of(256);
        let buf = device.create_buffer(&wgpu::BufferDescriptor {
            label: None,
            size: u64::from(row * h),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let frame = || {
            let mut enc = device.create_command_encoder(&Default::default());
            {
                let _pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: None,
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: &msv,
                        depth_slice: None,
                        resolve_target: if c.resolve { Some(&sv) } else { None },
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(wgpu::Color {
                                r: 0.8,
                                g: 0.8,
                                b: 0.8,
                                a: 1.0,
                            }),
                            store: if c.resolve {
                                wgpu::StoreOp::Discard
                            } else {
                                wgpu::StoreOp::Store
                            },
                        },
                    })],
                    depth_stencil_attachment: dv.as_ref().map(|v| {
                        wgpu::RenderPassDepthStencilAttachment {
                            view: v,
                            depth_ops: Some(wgpu::Operations {
                                load: wgpu::LoadOp::Clear(1.0),
                                store: wgpu::StoreOp::Discard,
                            }),
                            stencil_ops: None,
                        }
                    }),
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                });
            }
            if c.copy {
                let src = if c.samples == 1 { &ms } else { &single };
                enc.copy_texture_to_buffer(
                    wgpu::TexelCopyTextureInfo {
                        texture: src,
                        mip_level: 0,
                        origin: wgpu::Origin3d::ZERO,
                        aspect: wgpu::TextureAspect::All,
                    },
                    wgpu::TexelCopyBufferInfo {
                        buffer: &buf,
                        layout: wgpu::TexelCopyBufferLayout {
                            offset: 0,
                            bytes_per_row: Some(row),
                            rows_per_image: Some(h),
                        },
                    },
                    size,
                );
            }
            queue.submit([enc.finish()]);
            if c.copy {
                buf.map_async(wgpu::MapMode::Read, .., |_| {});
                device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
                {
                    let v = buf.get_mapped_range(..).unwrap();
                    std::hint::black_box(v[0]);
                }
                buf.unmap();
            } else {
                device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
            }
        };
        for _ in 0..5 {
            frame();
        }
        let e = time_per_call(Clock::Process, 40, frame);
        let (wall, cpu) = (e.wall_s * 1e3, e.cpu_s * 1e3);
        println!("{c:?}: wall {wall:.2} ms, CPU {cpu:.2} ms");
    }
}
