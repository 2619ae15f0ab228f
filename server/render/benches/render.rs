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
