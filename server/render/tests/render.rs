//! Renderer behaviour on the software adapters: errors, sRGB output, MSAA,
//! adapter choice. (Pictures are checked in `snapshots.rs`.)

// Helpers outside #[test] fns may unwrap too: a panic is a test failure.
#![allow(clippy::unwrap_used)]

mod common;

use std::sync::OnceLock;

use aerobat_render::{
    CameraPreset, FrameRequest, ImageSize, Layers, RenderError, RenderOptions, Renderer,
    TimelapseRequest,
};

fn renderer() -> &'static Renderer {
    static R: OnceLock<Renderer> = OnceLock::new();
    R.get_or_init(|| Renderer::new(RenderOptions::default()).unwrap())
}

fn field_of(e: RenderError) -> &'static str {
    match e {
        RenderError::BadField { field, .. } => field,
        other => panic!("expected BadField, got {other}"),
    }
}

#[test]
fn renderer_can_be_shared_between_threads() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<Renderer>();
    let run = common::helix_run();
    let req = FrameRequest::thumbnail(CameraPreset::Top);
    let images: Vec<_> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..3)
            .map(|_| s.spawn(|| renderer().render_frame(&run, &req).unwrap()))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert!(images.windows(2).all(|w| w[0] == w[1]));
}

#[test]
fn out_of_range_requests_name_the_field() {
    let run = common::helix_run();
    let r = renderer();
    let frame = |f: FrameRequest| r.render_frame(&run, &f).unwrap_err();
    let e = frame(FrameRequest {
        size: ImageSize::new(3841, 2160),
        ..FrameRequest::default()
    });
    assert!(e.to_string().contains("320..=3840"), "{e}");
    assert_eq!(field_of(e), "size.width");
    let e = frame(FrameRequest {
        size: ImageSize::new(320, 100),
        ..FrameRequest::default()
    });
    assert_eq!(field_of(e), "size.height");
    assert_eq!(
        field_of(frame(FrameRequest {
            t_s: Some(99.0),
            ..FrameRequest::default()
        })),
        "t_s"
    );
    assert_eq!(
        field_of(frame(FrameRequest {
            vehicle_scale: Some(0.1),
            ..FrameRequest::default()
        })),
        "vehicle_scale"
    );
    let lapse = |t: TimelapseRequest| field_of(r.render_timelapse(&run, &t).unwrap_err());
    assert_eq!(
        lapse(TimelapseRequest {
            poses: 0,
            ..TimelapseRequest::default()
        }),
        "poses"
    );
    assert_eq!(
        lapse(TimelapseRequest {
            start_s: Some(3.0),
            end_s: Some(1.0),
            ..TimelapseRequest::default()
        }),
        "end_s"
    );
}

#[test]
fn malformed_runs_are_errors_not_panics() {
    let r = renderer();
    let mut run = common::helix_run();
    run.telemetry.phase.pop();
    match r.render_frame(&run, &FrameRequest::thumbnail(CameraPreset::Side)) {
        Err(RenderError::BadRun(m)) => assert!(m.contains("phase"), "{m}"),
        other => panic!("expected BadRun, got {other:?}"),
    }
    let mut run = common::flip_run();
    for c in &mut run.telemetry.pos_world_m {
        c.iter_mut().for_each(|x| *x = f64::NAN);
    }
    assert!(matches!(
        r.render_frame(&run, &FrameRequest::thumbnail(CameraPreset::Side)),
        Err(RenderError::BadRun(_))
    ));
    // A diverged tail (NaN after some point) still renders.
    let mut run = common::flip_run();
    for c in &mut run.telemetry.pos_world_m {
        for x in c.iter_mut().skip(300) {
            *x = f64::NAN;
        }
    }
    r.render_frame(&run, &FrameRequest::thumbnail(CameraPreset::Oblique))
        .unwrap();
}

#[test]
fn output_is_srgb_encoded_and_sized() {
    let run = common::helix_run();
    let req = FrameRequest {
        size: ImageSize::new(400, 200),
        layers: Layers {
            grid: false,
            trajectory: false,
            vehicle: false,
            thrust: false,
            body_axes: false,
            legend: false,
        },
        ..FrameRequest::default()
    };
    let img = renderer().render_frame(&run, &req).unwrap();
    assert_eq!((img.width(), img.height()), (400, 200));
    // The background is sRGB (246, 247, 250), passed to the GPU as linear:
    // a correct sRGB target returns the same 8-bit values (±1 for rounding);
    // a missing encode would give about (234, 237, 243) → (234, 236, 242).
    for (x, y) in [(0, 0), (399, 199), (200, 100)] {
        let p = img.pixel(x, y).unwrap();
        for (got, want) in p.iter().zip([246u8, 247, 250, 255]) {
            assert!(got.abs_diff(want) <= 1, "pixel ({x},{y}) = {p:?}");
        }
    }
    let png = img.to_png().unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn msaa_is_used_where_supported() {
    let a = renderer().adapter();
    eprintln!("adapter: {a:?}");
    // lavapipe and llvmpipe both multisample RGBA8 sRGB and Depth32Float.
    if a.device_type == "cpu" {
        assert_eq!(a.msaa_samples, 4);
    }
    let single = Renderer::new(RenderOptions {
        msaa_samples: 1,
        ..RenderOptions::default()
    })
    .unwrap();
    assert_eq!(single.adapter().msaa_samples, 1);
    let run = common::flip_run();
    let req = FrameRequest::thumbnail(CameraPreset::Side);
    let a4 = renderer().render_frame(&run, &req).unwrap();
    let a1 = single.render_frame(&run, &req).unwrap();
    // Antialiasing produces intermediate shades along edges: more distinct colours.
    let distinct = |img: &aerobat_render::RgbaImage| {
        let mut v: Vec<&[u8]> = img.as_bytes().chunks_exact(4).collect();
        v.sort_unstable();
        v.dedup();
        v.len()
    };
    assert!(
        distinct(&a4) > distinct(&a1),
        "{} vs {}",
        distinct(&a4),
        distinct(&a1)
    );
    assert!(
        Renderer::new(RenderOptions {
            msaa_samples: 2,
            ..RenderOptions::default()
        })
        .is_err()
    );
}

#[test]
fn renders_are_deterministic_and_sizes_switch() {
    let run = common::flip_run();
    let r = renderer();
    let small = FrameRequest::thumbnail(CameraPreset::Oblique);
    let big = FrameRequest {
        size: ImageSize::new(1280, 720),
        ..small
    };
    let a = r.render_frame(&run, &small).unwrap();
    let _ = r.render_frame(&run, &big).unwrap();
    let b = r.render_frame(&run, &small).unwrap();
    assert_eq!(a, b);
}

#[test]
fn largest_size_renders() {
    let run = common::flip_run();
    let req = FrameRequest {
        size: ImageSize::new(3840, 2160),
        ..FrameRequest::default()
    };
    let img = renderer().render_frame(&run, &req).unwrap();
    assert_eq!(img.as_bytes().len(), 3840 * 2160 * 4);
}

/// Runs `Renderer::new` in a child process (the environment is process-wide)
/// with the Mesa drivers hidden from the Vulkan loader and from glvnd's EGL,
/// and checks the error names the Debian packages to install.
#[test]
fn no_adapter_error_names_the_package() {
    if std::env::var_os("AEROBAT_RENDER_NO_ADAPTER_CHILD").is_some() {
        match Renderer::new(RenderOptions::default()) {
            Err(e @ RenderError::NoAdapter { .. }) => {
                println!("\nCHILD-ERROR: {e}");
                return;
            }
            Ok(r) => panic!("unexpected adapter {:?}", r.adapter()),
            Err(e) => panic!("unexpected error {e}"),
        }
    }
    let child = |backend: Option<&str>| {
        let mut cmd = std::process::Command::new(std::env::current_exe().unwrap());
        cmd.args([
            "--exact",
            "no_adapter_error_names_the_package",
            "--nocapture",
            "--test-threads=1",
        ])
        .env("AEROBAT_RENDER_NO_ADAPTER_CHILD", "1")
        .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
        .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
        .env("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent/egl.json");
        match backend {
            Some(b) => cmd.env("WGPU_BACKEND", b),
            None => cmd.env_remove("WGPU_BACKEND"),
        };
        let out = cmd.output().unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
        assert!(
            out.status.success(),
            "child failed: {stdout} {}",
            String::from_utf8_lossy(&out.stderr)
        );
        stdout
            .lines()
            .find_map(|l| l.find("CHILD-ERROR").map(|i| l[i..].to_owned()))
            .unwrap_or_default()
    };
    let both = child(None);
    assert!(
        both.contains("no GPU adapter for backend(s) vulkan, gl"),
        "{both}"
    );
    assert!(
        both.contains("mesa-vulkan-drivers") && both.contains("libegl-mesa0 libgl1-mesa-dri"),
        "{both}"
    );
    let vk = child(Some("vulkan"));
    assert!(
        vk.contains("mesa-vulkan-drivers") && !vk.contains("libegl-mesa0"),
        "{vk}"
    );
    let gl = child(Some("gl"));
    assert!(
        gl.contains("libegl-mesa0") && !gl.contains("mesa-vulkan-drivers"),
        "{gl}"
    );
}
