//! Snapshot tests: each case renders a synthetic run and compares it with a
//! golden PNG under `tests/snapshots/` (workspace root).
//!
//! - `UPDATE_SNAPSHOTS=1` rewrites the goldens.
//! - A missing golden fails the test.
//! - The comparison is tolerant so goldens made on Vulkan (lavapipe) also
//!   pass on GL (llvmpipe): at most [`MAX_DIFFERING_SHARE`] of the pixels may
//!   differ by more than [`CHANNEL_THRESHOLD`] levels, and the mean absolute
//!   difference must stay under [`MAX_MEAN_ABS_DIFF`]. Figures are printed.
//! - On failure the rendered image is written next to the test binary's
//!   temporary directory (path printed) for inspection.

// Helpers outside #[test] fns may unwrap too: a panic is a test failure.
#![allow(clippy::unwrap_used)]

mod common;

use std::path::PathBuf;
use std::sync::OnceLock;

use aerobat_render::{
    CameraPreset, ColorBy, ExplicitCamera, FrameRequest, ImageSize, Layers, RenderOptions,
    Renderer, RgbaImage, TimelapseRequest,
};

const CHANNEL_THRESHOLD: u8 = 24;
const MAX_DIFFERING_SHARE: f64 = 0.005;
const MAX_MEAN_ABS_DIFF: f64 = 0.5;

fn renderer() -> &'static Renderer {
    static R: OnceLock<Renderer> = OnceLock::new();
    R.get_or_init(|| match Renderer::new(RenderOptions::default()) {
        Ok(r) => {
            eprintln!("renderer: {:?}", r.adapter());
            r
        }
        Err(e) => panic!("{e}"),
    })
}

fn snapshot_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/snapshots")
}

fn check(name: &str, img: &RgbaImage) {
    let golden_path = snapshot_dir().join(format!("{name}.png"));
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some_and(|v| v == "1") {
        std::fs::create_dir_all(snapshot_dir()).unwrap();
        std::fs::write(&golden_path, img.to_png().unwrap()).unwrap();
        eprintln!("{name}: golden written to {}", golden_path.display());
        return;
    }
    let bytes = std::fs::read(&golden_path).unwrap_or_else(|e| {
        panic!(
            "{name}: golden {} is missing ({e}); run with UPDATE_SNAPSHOTS=1 to create it",
            golden_path.display()
        )
    });
    let golden = RgbaImage::from_png(&bytes).unwrap();
    let diff = img.diff(&golden, CHANNEL_THRESHOLD);
    let backend = &renderer().adapter().backend;
    let ok = diff.is_some_and(|d| {
        d.differing_share <= MAX_DIFFERING_SHARE && d.mean_abs_diff <= MAX_MEAN_ABS_DIFF
    });
    match diff {
        Some(d) => eprintln!(
            "snapshot {name} [{backend}]: differing {:.4} %, mean |diff| {:.4}, max {} ({})",
            100.0 * d.differing_share,
            d.mean_abs_diff,
            d.max_channel_diff,
            if d.is_exact() {
                "exact"
            } else {
                "within tolerance"
            }
        ),
        None => eprintln!(
            "snapshot {name}: size {}x{} vs golden {}x{}",
            img.width(),
            img.height(),
            golden.width(),
            golden.height()
        ),
    }
    if !ok {
        let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}.actual.png"));
        std::fs::write(&out, img.to_png().unwrap()).unwrap();
        panic!(
            "{name}: differs from {} beyond tolerance; actual image written to {}",
            golden_path.display(),
            out.display()
        );
    }
}

#[test]
fn flip_side_timelapse_phase() {
    let run = common::flip_run();
    let req = TimelapseRequest {
        size: ImageSize::new(960, 540),
        camera: CameraPreset::Side.into(),
        color_by: ColorBy::Phase,
        poses: 12,
        start_s: Some(0.55),
        end_s: Some(1.25),
        ..TimelapseRequest::default()
    };
    check(
        "flip_side_timelapse_phase",
        &renderer().render_timelapse(&run, &req).unwrap(),
    );
}

#[test]
fn flip_oblique_frame_e_omega() {
    let run = common::flip_run();
    let req = FrameRequest {
        size: ImageSize::new(640, 360),
        camera: CameraPreset::Oblique.into(),
        color_by: ColorBy::EOmega,
        t_s: Some(0.8),
        ..FrameRequest::default()
    };
    check(
        "flip_oblique_frame_e_omega",
        &renderer().render_frame(&run, &req).unwrap(),
    );
}

#[test]
fn flip_follow_frame_time() {
    let run = common::flip_run();
    let req = FrameRequest {
        size: ImageSize::new(640, 360),
        camera: CameraPreset::Follow.into(),
        t_s: Some(0.75),
        ..FrameRequest::default()
    };
    check(
        "flip_follow_frame_time",
        &renderer().render_frame(&run, &req).unwrap(),
    );
}

#[test]
fn helix_oblique_frame_time() {
    let run = common::helix_run();
    let req = FrameRequest {
        size: ImageSize::new(640, 360),
        t_s: Some(4.0),
        ..FrameRequest::default()
    };
    check(
        "helix_oblique_frame_time",
        &renderer().render_frame(&run, &req).unwrap(),
    );
}

#[test]
fn helix_top_frame_phase() {
    let run = common::helix_run();
    let req = FrameRequest {
        size: ImageSize::new(480, 270),
        camera: CameraPreset::Top.into(),
        color_by: ColorBy::Phase,
        t_s: Some(2.0),
        ..FrameRequest::default()
    };
    check(
        "helix_top_frame_phase",
        &renderer().render_frame(&run, &req).unwrap(),
    );
}

#[test]
fn helix_thumbnails_every_preset() {
    let run = common::helix_run();
    for preset in CameraPreset::ALL {
        let img = renderer()
            .render_frame(&run, &FrameRequest::thumbnail(preset))
            .unwrap();
        check(&format!("helix_thumbnail_{}", preset.name()), &img);
    }
}

#[test]
fn helix_explicit_camera_timelapse() {
    let run = common::helix_run();
    let req = TimelapseRequest {
        size: ImageSize::new(640, 360),
        camera: ExplicitCamera {
            eye_world_m: [4.0, -3.0, 3.5],
            target_world_m: [0.0, 0.0, 1.0],
            up_world: [0.0, 0.0, 1.0],
            vfov_deg: 45.0,
        }
        .into(),
        poses: 6,
        vehicle_scale: Some(4.0),
        layers: Layers {
            thrust: false,
            ..Layers::default()
        },
        ..TimelapseRequest::default()
    };
    check(
        "helix_explicit_camera_timelapse",
        &renderer().render_timelapse(&run, &req).unwrap(),
    );
}

#[test]
fn flip_crash_oblique_frame() {
    let mut run = common::flip_run();
    common::crash_at(&mut run, 1.3);
    let req = FrameRequest {
        size: ImageSize::new(640, 360),
        color_by: ColorBy::Phase,
        ..FrameRequest::default()
    };
    check(
        "flip_crash_oblique_frame",
        &renderer().render_frame(&run, &req).unwrap(),
    );
}

#[test]
fn heatmap_figures() {
    for (w, h) in [(1200, 900), (600, 450)] {
        let fig = common::heatmap_figure(ImageSize::new(w, h));
        check(
            &format!("heatmap_{w}x{h}"),
            &renderer().render_heatmap(&fig).unwrap(),
        );
    }
}
