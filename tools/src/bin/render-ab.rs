//! Quick A/B aid: the benchmark's two requests (1280×720 4× MSAA and the
//! 320×180 thumbnail, oblique, t = 0.8 s), `N` (default 200) renders of each
//! in alternating blocks of 20; prints the median wall time, the CPU time per
//! frame (all threads) and the triangle count:
//! `target/release/render-ab [N]`.

#[path = "../../../server/render/tests/common/mod.rs"]
mod common;

use std::io::Write;
use std::time::Instant;

use aerobat_render::{CameraPreset, FrameRequest, ImageSize, RenderOptions, Renderer};
use aerobat_tools::cpu_time::{Clock, Stopwatch};

fn main() -> Result<(), aerobat_render::RenderError> {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(200);
    let run = common::flip_run();
    let r = Renderer::new(RenderOptions::default())?;
    let reqs = [
        FrameRequest {
            size: ImageSize::HD,
            t_s: Some(0.8),
            ..FrameRequest::default()
        },
        FrameRequest {
            t_s: Some(0.8),
            ..FrameRequest::thumbnail(CameraPreset::Oblique)
        },
    ];
    for req in &reqs {
        r.render_frame(&run, req)?;
    }
    let mut wall = [Vec::new(), Vec::new()];
    let mut cpu = [0.0; 2];
    for _ in 0..n.div_ceil(20) {
        for (i, req) in reqs.iter().enumerate() {
            // The first render of a block re-creates the targets: not counted.
            r.render_frame(&run, req)?;
            let block = Stopwatch::start(Clock::Process);
            for _ in 0..20 {
                let t = Instant::now();
                r.render_frame(&run, req)?;
                wall[i].push(t.elapsed().as_secs_f64() * 1e3);
            }
            cpu[i] += block.elapsed().cpu_s * 1e3;
        }
    }
    let mut out = std::io::stdout().lock();
    for (i, req) in reqs.iter().enumerate() {
        let v = &mut wall[i];
        v.sort_by(f64::total_cmp);
        let tris = {
            r.render_frame(&run, req)?;
            r.last_timings().mesh_triangles
        };
        // A closed stdout (| head) ends quietly.
        let _ = writeln!(
            out,
            "{}: median {:.2} ms (p25 {:.2}, p75 {:.2}), CPU {:.2} ms/frame, {} triangles",
            req.size,
            v[v.len() / 2],
            v[v.len() / 4],
            v[3 * v.len() / 4],
            cpu[i] / v.len() as f64,
            tris
        );
    }
    Ok(())
}
