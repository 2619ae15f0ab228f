//! Render + readback timings on the current adapter (`WGPU_BACKEND`):
//! 1280×720 with 4× MSAA (target ≤ 15 ms median on lavapipe), a 320×180
//! thumbnail (≤ 3 ms), a 12-pose time-lapse, and PNG encoding (separate:
//! the targets are render + readback), a 50 × 50 heat map figure at
//! 1200×900 and 600×450 (with and without PNG encoding). `memory/1000_renders` times batches
//! of 1,000 renders and prints the RSS growth of each batch (target: flat).
//! Also prints the adapter, the CPU time per frame (all threads) with 4×
//! and 1× MSAA, and the median wall time per stage (`last_timings`).

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;

use aerobat_render::{
    CameraPreset, FrameRequest, ImageSize, RenderOptions, Renderer, TimelapseRequest,
};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};

fn rss_kib() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmRSS:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// CPU time of the whole process so far (all threads, llvmpipe's too), ms.
/// On a shared machine this is steadier than wall time.
fn cpu_ms() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/stat").ok()?;
    let f: Vec<&str> = s.rsplit(')').next()?.split_whitespace().collect();
    // utime and stime (fields 14 and 15 of stat, 11 and 12 after the name), in 10 ms ticks.
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks * 10.0)
}

fn cpu_per_frame(n: u32, mut f: impl FnMut()) -> f64 {
    let c0 = cpu_ms().unwrap_or(0.0);
    for _ in 0..n {
        f();
    }
    (cpu_ms().unwrap_or(0.0) - c0) / f64::from(n)
}

/// The synthetic heat map figure on a 50 × 50 grid (left half in the mask).
fn heatmap_50x50(size: ImageSize) -> aerobat_render::HeatmapFigure {
    let n = 50;
    aerobat_render::HeatmapFigure {
        nx: n,
        ny: n,
        values: (0..n * n)
            .map(|k| Some((k % n) as f64 * 0.05 + 0.1))
            .collect(),
        mask: (0..n * n).map(|k| k % n < n / 2).collect(),
        ..common::heatmap_figure(size)
    }
}

fn bench(c: &mut Criterion) {
    let renderer = match Renderer::new(RenderOptions::default()) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("no renderer: {e}");
            return;
        }
    };
    eprintln!("adapter: {:?}", renderer.adapter());
    let run = common::flip_run();
    let hd = FrameRequest {
        size: ImageSize::HD,
        t_s: Some(0.8),
        ..FrameRequest::default()
    };
    let thumb = FrameRequest {
        t_s: Some(0.8),
        ..FrameRequest::thumbnail(CameraPreset::Oblique)
    };
    let lapse = TimelapseRequest {
        size: ImageSize::HD,
        ..TimelapseRequest::default()
    };

    let mut g = c.benchmark_group("render");
    g.throughput(Throughput::Elements(1));
    g.bench_function("frame_1280x720_msaa4", |b| {
        b.iter(|| black_box(renderer.render_frame(&run, &hd)))
    });
    g.bench_function("thumbnail_320x180", |b| {
        b.iter(|| black_box(renderer.render_frame(&run, &thumb)))
    });
    g.bench_function("timelapse12_1280x720_msaa4", |b| {
        b.iter(|| black_box(renderer.render_timelapse(&run, &lapse)))
    });
    let img = renderer.render_frame(&run, &hd);
    if let Ok(img) = img {
        g.bench_function("png_encode_1280x720", |b| {
            b.iter(|| black_box(img.to_png()))
        });
    }
    g.finish();

    // Heat map figures of 50 × 50 cells (the region map's default grid).
    let mut f = c.benchmark_group("figure");
    f.throughput(Throughput::Elements(1));
    for (w, h) in [(1200, 900), (600, 450)] {
        let fig = heatmap_50x50(ImageSize::new(w, h));
        f.bench_function(format!("heatmap_50x50_{w}x{h}"), |b| {
            b.iter(|| black_box(renderer.render_heatmap(&fig)))
        });
        f.bench_function(format!("heatmap_50x50_{w}x{h}_png"), |b| {
            b.iter(|| black_box(renderer.render_heatmap(&fig).and_then(|i| i.to_png())))
        });
    }
    f.finish();

    // CPU time per frame (all threads), with 4× and 1× MSAA.
    let single = Renderer::new(RenderOptions {
        msaa_samples: 1,
        ..RenderOptions::default()
    });
    for (name, req) in [("1280x720", &hd), ("320x180", &thumb)] {
        let msaa4 = cpu_per_frame(100, || {
            let _ = black_box(renderer.render_frame(&run, req));
        });
        let msaa1 = single.as_ref().map_or(f64::NAN, |r| {
            cpu_per_frame(100, || {
                let _ = black_box(r.render_frame(&run, req));
            })
        });
        eprintln!("CPU per frame {name}: 4x MSAA {msaa4:.1} ms, 1x {msaa1:.1} ms (all threads)");
    }

    // Median wall time per stage.
    for (name, req) in [("1280x720", &hd), ("320x180", &thumb)] {
        let mut v: Vec<aerobat_render::FrameTimings> = (0..51)
            .filter_map(|_| {
                renderer.render_frame(&run, req).ok()?;
                Some(renderer.last_timings())
            })
            .collect();
        let med = |f: &dyn Fn(&aerobat_render::FrameTimings) -> f64, v: &mut Vec<_>| {
            v.sort_by(|a, b| f(a).total_cmp(&f(b)));
            v.get(v.len() / 2).map_or(f64::NAN, f)
        };
        let scene = med(&|t| t.scene_ms, &mut v);
        let upload = med(&|t| t.upload_ms, &mut v);
        let encode = med(&|t| t.encode_ms, &mut v);
        let gpu = med(&|t| t.gpu_ms, &mut v);
        let read = med(&|t| t.readback_ms, &mut v);
        let last = renderer.last_timings();
        eprintln!(
            "stages {name} (median ms): scene {scene:.2}, upload {upload:.2}, encode {encode:.2}, \
             draw+resolve+copy (GPU) {gpu:.2}, readback {read:.2}; {} triangles, {} tile runs",
            last.mesh_triangles, last.resolve_tiles
        );
    }

    // Memory: RSS growth over batches of 1,000 renders (every 100th at
    // 1280×720, so the targets are re-created), timed by criterion.
    let mut m = c.benchmark_group("memory");
    m.sample_size(10)
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(1));
    let growth = std::cell::RefCell::new(Vec::new());
    m.bench_function("1000_renders", |b| {
        b.iter_custom(|iters| {
            let mut total = std::time::Duration::ZERO;
            for _ in 0..iters {
                let before = rss_kib().unwrap_or(0);
                let t = std::time::Instant::now();
                for i in 0..1000 {
                    let req = if i % 100 == 99 { &hd } else { &thumb };
                    let _ = black_box(renderer.render_frame(&run, req));
                }
                total += t.elapsed();
                growth
                    .borrow_mut()
                    .push(rss_kib().unwrap_or(0) as i64 - before as i64);
            }
            total
        })
    });
    m.finish();
    let g = growth.borrow();
    eprintln!(
        "RSS growth per 1,000 renders over {} batches: max {} KiB, last {} KiB (RSS now {} KiB)",
        g.len(),
        g.iter().max().unwrap_or(&0),
        g.last().unwrap_or(&0),
        rss_kib().unwrap_or(0)
    );

    // Memory: RSS before/after 1,000 renders alternating two sizes.
    let _ = renderer.render_frame(&run, &thumb);
    let before = rss_kib();
    for i in 0..1000 {
        let req = if i % 100 == 99 { &hd } else { &thumb };
        let _ = black_box(renderer.render_frame(&run, req));
    }
    let after = rss_kib();
    eprintln!(
        "RSS over 1,000 renders: before {} KiB, after {} KiB",
        before.unwrap_or(0),
        after.unwrap_or(0)
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
