//! Median render time of a few request variants (quick profiling aid):
//! `cargo run --release -p aerobat-render --example profile`.

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::Instant;

use aerobat_render::{CameraPreset, FrameRequest, ImageSize, Layers, RenderOptions, Renderer};

/// CPU time of the whole process (all threads, llvmpipe's included), ms.
fn cpu_ms() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let after = s.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = after.split_whitespace().collect();
    // Fields 14 and 15 (utime, stime) in clock ticks of 10 ms; after ')' they are at 11 and 12.
    let ticks: f64 = f.get(11).and_then(|x| x.parse().ok()).unwrap_or(0.0)
        + f.get(12).and_then(|x| x.parse().ok()).unwrap_or(0.0);
    ticks * 10.0
}

fn median_ms(r: &Renderer, run: &aerobat_sim::Run, req: &FrameRequest, n: usize) -> (f64, f64) {
    let c0 = cpu_ms();
    let mut v: Vec<f64> = (0..n)
        .map(|_| {
            let t = Instant::now();
            let _ = r.render_frame(run, req);
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    let cpu = (cpu_ms() - c0) / n as f64;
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
