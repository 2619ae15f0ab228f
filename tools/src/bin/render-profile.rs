//! Median render time of a few request variants (quick profiling aid):
//! `target/release/render-profile`.

#[path = "../../../server/render/tests/common/mod.rs"]
mod common;

use std::time::Instant;

use aerobat_render::{CameraPreset, FrameRequest, ImageSize, Layers, RenderOptions, Renderer};
use aerobat_tools::cpu_time::{Clock, Stopwatch};

/// Median wall time of `n` renders and the mean CPU time of one (all
/// threads, llvmpipe's included), ms.
fn median_ms(r: &Renderer, run: &aerobat_sim::Run, req: &FrameRequest, n: usize) -> (f64, f64) {
    let all = Stopwatch::start(Clock::Process);
    let mut v: Vec<f64> = (0..n)
        .map(|_| {
            let t = Instant::now();
            let _ = r.render_frame(run, req);
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    let cpu = all.elapsed().per_call(n).cpu_s * 1e3;
    v.sort_by(f64::total_cmp);
    (v[n / 2], cpu)
}

fn main() -> Result<(), aerobat_render::RenderError> {
    let run = common::flip_run();
    let none = Layers {
        grid: false,
        trajectory: false,
        vehicle: false,
        thrust: false,
        body_axes: false,
        legend: false,
    };
    for samples in [4, 1] {
        let r = Renderer::new(RenderOptions {
            msaa_samples: samples,
            ..RenderOptions::default()
        })?;
        println!("{:?}", r.adapter());
        for size in [ImageSize::THUMBNAIL, ImageSize::HD] {
            let base = FrameRequest {
                size,
                t_s: Some(0.8),
                ..FrameRequest::thumbnail(CameraPreset::Oblique)
            };
            let variants = [
                ("all", base.layers),
                ("none", none),
                ("grid", Layers { grid: true, ..none }),
                (
                    "trajectory",
                    Layers {
                        trajectory: true,
                        ..none
                    },
                ),
                (
                    "vehicle+thrust+axes",
                    Layers {
                        vehicle: true,
                        thrust: true,
                        body_axes: true,
                        ..none
                    },
                ),
                (
                    "legend",
                    Layers {
                        legend: true,
                        ..none
                    },
                ),
            ];
            for (name, layers) in variants {
                let req = FrameRequest { layers, ..base };
                let (wall, cpu) = median_ms(&r, &run, &req, 41);
                println!(
                    "msaa {samples} {size} {name:>20}: wall median {wall:.2} ms, CPU {cpu:.2} ms/frame"
                );
            }
        }
    }
    Ok(())
}
