//! Memory stays flat over 1,000 renders in one process (issue 7). Its own
//! test binary, so no other test allocates in the same process meanwhile.

// Helpers outside #[test] fns may unwrap too: a panic is a test failure.
#![allow(clippy::unwrap_used)]

mod common;

use aerobat_render::{CameraPreset, FrameRequest, ImageSize, RenderOptions, Renderer};

/// Resident set size from /proc/self/status, KiB.
fn rss_kib() -> u64 {
    let s = std::fs::read_to_string("/proc/self/status").unwrap();
    let line = s.lines().find(|l| l.starts_with("VmRSS:")).unwrap();
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

/// Allowed growth over the 1,000 renders after warm-up, KiB. Mesa and the
/// allocator keep some pools; a leak of one frame's buffers (≥ 1 MiB at
/// 1280×720 for readback alone) per render would exceed this by far.
const MAX_GROWTH_KIB: u64 = 16 * 1024;

#[test]
fn rss_is_flat_over_1000_renders() {
    let r = Renderer::new(RenderOptions::default()).unwrap();
    let run = common::flip_run();
    let thumb = FrameRequest {
        t_s: Some(0.8),
        ..FrameRequest::thumbnail(CameraPreset::Oblique)
    };
    let hd = FrameRequest {
        size: ImageSize::HD,
        ..thumb
    };
    // Warm-up: both sizes, so pools and caches have reached their size.
    for _ in 0..20 {
        r.render_frame(&run, &thumb).unwrap();
        r.render_frame(&run, &hd).unwrap();
    }
    let before = rss_kib();
    let mut mid = 0;
    for i in 0..1000 {
        // Mostly thumbnails; every 100th an HD frame, which re-creates the targets.
        let req = if i % 100 == 99 { &hd } else { &thumb };
        let img = r.render_frame(&run, req).unwrap();
        assert!(img.width() > 0);
        if i == 499 {
            mid = rss_kib();
        }
    }
    let after = rss_kib();
    eprintln!(
        "RSS [{}]: before {before} KiB, after 500 {mid} KiB, after 1000 {after} KiB, growth {} KiB",
        r.adapter().backend,
        after as i64 - before as i64
    );
    assert!(
        after <= before + MAX_GROWTH_KIB,
        "RSS grew from {before} KiB to {after} KiB over 1,000 renders"
    );
}
