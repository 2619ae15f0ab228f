//! Command encoding of one frame: the render passes and their draws, with
//! MSAA either through the shader resolve of the mesh layer or resolved by
//! the driver (see `docs/render.md`).

use crate::frame::FrameState;
use crate::pipelines::Pipelines;
use crate::scene::SceneBuilder;
use crate::targets::Targets;

/// Encodes the frame's passes into `encoder`, the image left in
/// `t.resolve`: through the shader resolve where `shader_resolve` and the
/// targets have a mesh layer, else in one pass resolved by the driver.
pub(crate) fn encode_frame(
    p: &Pipelines,
    encoder: &mut wgpu::CommandEncoder,
    st: &FrameState,
    t: &Targets,
    shader_resolve: bool,
) {
    match (&t.msaa, &t.mesh_layer) {
        (Some(msaa), Some(mesh_layer)) if shader_resolve => {
            encode_msaa(p, encoder, st, t, msaa, mesh_layer);
        }
        _ => encode_single(p, encoder, st, t),
    }
}

/// Clear colour of the image: the scene's background (linear).
fn background(scene: &SceneBuilder) -> wgpu::Color {
    let bg = scene.background;
    wgpu::Color {
        r: f64::from(bg[0]),
        g: f64::from(bg[1]),
        b: f64::from(bg[2]),
        a: 1.0,
    }
}

/// Meshes and ground in one pass (multisampled and resolved by the
/// driver when MSAA is on), then the overlay single-sampled.
fn encode_single(p: &Pipelines, encoder: &mut wgpu::CommandEncoder, st: &FrameState, t: &Targets) {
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
                    load: wgpu::LoadOp::Clear(background(&st.scene)),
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
        pass.set_bind_group(0, &p.bind_group, &[]);
        draw_meshes(p, &mut pass, st);
        if st.scene.draw_ground {
            pass.set_pipeline(&p.ground);
            pass.draw(0..6, 0..1);
        }
    }
    let mut pass = load_pass(encoder, &t.resolve_view, "overlay");
    pass.set_bind_group(0, &p.bind_group, &[]);
    draw_overlay(p, &mut pass, st);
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
    p: &Pipelines,
    encoder: &mut wgpu::CommandEncoder,
    st: &FrameState,
    t: &Targets,
    msaa: &wgpu::TextureView,
    mesh_layer: &wgpu::BindGroup,
) {
    let n_tiles = st.resolve_tiles.vertices.len() as u32;
    let tb = std::mem::size_of_val(st.resolve_tiles.vertices.as_slice()) as u64;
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
        pass.set_bind_group(0, &p.bind_group, &[]);
        pass.set_pipeline(&p.tile_clear);
        pass.set_vertex_buffer(0, st.buffers.tiles.buffer.slice(..tb));
        pass.draw(0..n_tiles, 0..1);
        if st.scene.draw_ground && ground_can_hide_meshes(&st.scene) {
            pass.set_pipeline(&p.ground_depth);
            pass.draw(0..6, 0..1);
        }
        draw_meshes(p, &mut pass, st);
    }
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("ground + resolve + overlay"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: &t.resolve_view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(background(&st.scene)),
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    });
    pass.set_bind_group(0, &p.bind_group, &[]);
    if st.scene.draw_ground {
        // Opaque centre, then the blended ring over the edge.
        pass.set_pipeline(&p.ground_flat);
        pass.draw(0..6, 0..1);
        pass.set_pipeline(&p.ground_edge);
        pass.draw(6..54, 0..1);
    }
    if meshes {
        pass.set_bind_group(1, mesh_layer, &[]);
        pass.set_pipeline(&p.resolve);
        pass.set_vertex_buffer(0, st.buffers.tiles.buffer.slice(..tb));
        pass.draw(0..n_tiles, 0..1);
    }
    draw_overlay(p, &mut pass, st);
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

fn draw_meshes(p: &Pipelines, pass: &mut wgpu::RenderPass<'_>, st: &FrameState) {
    let n_idx = st.scene.mesh_indices.len() as u32;
    if n_idx == 0 {
        return;
    }
    let vb = (std::mem::size_of_val(st.scene.mesh_vertices.as_slice()) as u64).max(4);
    let ib = (std::mem::size_of_val(st.scene.mesh_indices.as_slice()) as u64).max(4);
    pass.set_vertex_buffer(0, st.buffers.vertices.buffer.slice(..vb));
    pass.set_index_buffer(
        st.buffers.indices.buffer.slice(..ib),
        wgpu::IndexFormat::Uint32,
    );
    let n_closed = (st.scene.closed_index_count as u32).min(n_idx);
    if n_closed > 0 {
        pass.set_pipeline(&p.closed_mesh);
        pass.draw_indexed(0..n_closed, 0, 0..1);
    }
    if n_closed < n_idx {
        pass.set_pipeline(&p.mesh);
        pass.draw_indexed(n_closed..n_idx, 0, 0..1);
    }
}

fn draw_overlay(p: &Pipelines, pass: &mut wgpu::RenderPass<'_>, st: &FrameState) {
    let n_ov = st.scene.overlay.len() as u32;
    if n_ov == 0 {
        return;
    }
    let ob = std::mem::size_of_val(st.scene.overlay.as_slice()) as u64;
    pass.set_vertex_buffer(0, st.buffers.overlay.buffer.slice(..ob));
    let n_opaque = (st.scene.opaque_overlay as u32).min(n_ov);
    if n_opaque > 0 {
        pass.set_pipeline(&p.overlay_opaque);
        pass.draw(0..n_opaque, 0..1);
    }
    if n_opaque < n_ov {
        pass.set_pipeline(&p.overlay);
        pass.draw(n_opaque..n_ov, 0..1);
    }
}

/// Whether the ground can hide part of a mesh: a mesh below n3 = 0, or the
/// camera below the ground. Otherwise its depth is not needed with the meshes.
fn ground_can_hide_meshes(scene: &SceneBuilder) -> bool {
    scene.globals.eye_world[2] <= 0.0 || scene.mesh_vertices.iter().any(|v| v.pos[2] < 0.0)
}
