//! Render + readback timings on the current adapter (`WGPU_BACKEND`):
//! 1280×720 with 4× MSAA (target ≤ 15 ms median on lavapipe), a 320×180
//! thumbnail (≤ 3 ms), a 12-pose time-lapse, and PNG encoding. Prints the
//! adapter and the RSS before/after 1,000 thumbnail renders.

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
