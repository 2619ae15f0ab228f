//! Pictures (issue 7): `GET /api/presets/{id}/thumbnail.png` and
//! `POST /api/render` — PNG of the right size, the content-hash cache
//! (hit header, ETag, 304), error paths naming the field, and the 503 when
//! there is no GPU adapter (an injected failing renderer, and a real server
//! process whose Vulkan loader finds no driver).
#![allow(clippy::unwrap_used)]

mod api_support;

use std::io::{BufRead, BufReader};
use std::net::SocketAddr;
use std::process::{Command, Stdio};
use std::sync::Arc;
use std::time::Instant;

use aerobat::server::render::{RenderLimits, RenderService};
use aerobat::server::{Limits, app};
use aerobat_render::{RenderError, RgbaImage};
use api_support::*;
use serde_json::{Value, json};

fn png_size(a: &Answer) -> (u32, u32) {
    assert_eq!(
        a.status,
        200,
        "{}",
        String::from_utf8_lossy(&a.body[..a.body.len().min(400)])
    );
    assert_eq!(a.headers["content-type"], "image/png");
    let img = RgbaImage::from_png(&a.body).unwrap();
    (img.width(), img.height())
}

fn cache_header(a: &Answer) -> &str {
    a.headers["x-aerobat-cache"].to_str().unwrap()
}

async fn create_preset(app: &axum::Router) -> String {
    let a = call_json(
        app,
        "POST",
        "/api/presets",
        &json!({"title": "one flip", "config": quick_config()}),
        &[],
    )
    .await;
    assert_eq!(a.status, 201);
    a.json()["id"].as_str().unwrap().to_string()
}

#[tokio::test]
async fn thumbnail_of_a_created_preset_is_cached_with_etag_and_304() {
    let app = test_app().await;
    let id = create_preset(&app).await;
    let uri = format!("/api/presets/{id}/thumbnail.png");

    let t0 = Instant::now();
    let first = call(&app, "GET", &uri, None, &[]).await;
    let miss_ms = t0.elapsed().as_secs_f64() * 1e3;
    assert_eq!(png_size(&first), (320, 180));
    assert_eq!(cache_header(&first), "miss");
    let etag = first.headers["etag"].to_str().unwrap().to_string();
    assert!(etag.starts_with('"') && etag.len() > 10, "{etag}");
    assert!(
        first.headers["cache-control"]
            .to_str()
            .unwrap()
            .contains("no-cache")
    );

    let t1 = Instant::now();
    let second = call(&app, "GET", &uri, None, &[]).await;
    let hit_ms = t1.elapsed().as_secs_f64() * 1e3;
    assert_eq!(cache_header(&second), "hit");
    assert_eq!(second.body, first.body);
    assert_eq!(second.headers["etag"].to_str().unwrap(), etag);
    eprintln!("thumbnail: first (simulate + render) {miss_ms:.1} ms, cached {hit_ms:.2} ms");
    assert!(
        hit_ms < miss_ms,
        "cached {hit_ms} ms, rendered {miss_ms} ms"
    );

    let nm = call(&app, "GET", &uri, None, &[("if-none-match", &etag)]).await;
    assert_eq!(nm.status, 304);
    assert!(nm.body.is_empty());
    assert_eq!(nm.headers["etag"].to_str().unwrap(), etag);
    let other = call(&app, "GET", &uri, None, &[("if-none-match", "\"nope\"")]).await;
    assert_eq!(other.status, 200);

    // Other size and camera: another picture, another ETag.
    let big = call(
        &app,
        "GET",
        &format!("{uri}?size=640x360&camera=top"),
        None,
        &[],
    )
    .await;
    assert_eq!(png_size(&big), (640, 360));
    assert_ne!(big.headers["etag"].to_str().unwrap(), etag);

    // A new revision with another configuration changes the picture.
    let token_row = call_json(
        &app,
        "POST",
        "/api/presets",
        &json!({"title": "two", "config": quick_config()}),
        &[],
    )
    .await
    .json();
    let (id2, token) = (
        token_row["id"].as_str().unwrap(),
        token_row["owner_token"].as_str().unwrap(),
    );
    let uri2 = format!("/api/presets/{id2}/thumbnail.png");
    let before = call(&app, "GET", &uri2, None, &[]).await;
    // Same configuration as the first preset: same content hash, from the cache.
    assert_eq!(before.headers["etag"].to_str().unwrap(), etag);
    assert_eq!(cache_header(&before), "hit");
    let mut cfg = quick_config();
    cfg["flight"]["settle_s"] = json!(0.8);
    let auth = format!("Bearer {token}");
    let put = call_json(
        &app,
        "PUT",
        &format!("/api/presets/{id2}"),
        &json!({"title": "two", "config": cfg}),
        &[("authorization", &auth)],
    )
    .await;
    assert_eq!(put.status, 200);
    let after = call(&app, "GET", &uri2, None, &[("if-none-match", &etag)]).await;
    assert_eq!(
        after.status, 200,
        "the old ETag must not match the new revision"
    );
    assert_eq!(cache_header(&after), "miss");
}

#[tokio::test]
async fn thumbnail_of_a_shipped_preset() {
    let app = test_app().await;
    let a = call(
        &app,
        "GET",
        "/api/presets/flip1-b1/thumbnail.png?camera=side&color_by=phase",
        None,
        &[],
    )
    .await;
    assert_eq!(png_size(&a), (320, 180));
}

#[tokio::test]
async fn thumbnail_error_paths_name_the_field() {
    let app = test_app().await;
    let a = call(
        &app,
        "GET",
        "/api/presets/AAAAAAAAAAAA/thumbnail.png",
        None,
        &[],
    )
    .await;
    error_of(&a, 404);
    let a = call(
        &app,
        "GET",
        "/api/presets/no-such-thing/thumbnail.png",
        None,
        &[],
    )
    .await;
    error_of(&a, 404);
    let id = create_preset(&app).await;
    for (query, field, allowed) in [
        ("size=100x100", "size.width", "320..=3840"),
        ("size=640x5000", "size.height", "180..=2160"),
        ("size=big", "size", "WIDTHxHEIGHT"),
        ("camera=front", "camera", "oblique"),
        ("color_by=rainbow", "color_by", "e_omega"),
    ] {
        let a = call(
            &app,
            "GET",
            &format!("/api/presets/{id}/thumbnail.png?{query}"),
            None,
            &[],
        )
        .await;
        let e = error_of(&a, 422);
        assert_eq!(e["field"], field, "{query}: {e}");
        assert!(e["allowed"].as_str().unwrap().contains(allowed), "{e}");
    }
    let a = call(
        &app,
        "GET",
        &format!("/api/presets/{id}/thumbnail.png?zoom=2"),
        None,
        &[],
    )
    .await;
    error_of(&a, 400);
}

#[tokio::test]
async fn render_frame_and_timelapse() {
    let app = test_app().await;
    let id = create_preset(&app).await;
    let frame = call_json(
        &app,
        "POST",
        "/api/render",
        &json!({"config": quick_config(), "size": "640x360", "t_s": 0.5, "color_by": "e_omega"}),
        &[],
    )
    .await;
    assert_eq!(png_size(&frame), (640, 360));
    assert_eq!(cache_header(&frame), "miss");

    let body = json!({"preset": id, "timelapse": 6, "size": {"width": 800, "height": 450},
                      "camera": {"eye_world_m": [-3.0, -3.0, 2.0], "target_world_m": [0.0, 0.0, 1.0]},
                      "layers": {"legend": false}});
    let lapse = call_json(&app, "POST", "/api/render", &body, &[]).await;
    assert_eq!(png_size(&lapse), (800, 450));
    assert_ne!(lapse.body, frame.body);
    let again = call_json(&app, "POST", "/api/render", &body, &[]).await;
    assert_eq!(cache_header(&again), "hit");
    let etag = again.headers["etag"].to_str().unwrap().to_string();
    let nm = call_json(
        &app,
        "POST",
        "/api/render",
        &body,
        &[("if-none-match", &etag)],
    )
    .await;
    assert_eq!(nm.status, 304);

    // A shipped preset by id, default options: 1280x720.
    let lib = call_json(
        &app,
        "POST",
        "/api/render",
        &json!({"preset": "flip1-b1"}),
        &[],
    )
    .await;
    assert_eq!(png_size(&lib), (1280, 720));
}

#[tokio::test]
async fn render_error_paths_name_the_field() {
    let app = test_app().await;
    let cfg = quick_config();
    let cases: Vec<(Value, u16, &str)> = vec![
        (json!({}), 422, "config"),
        (json!({"config": cfg, "preset": "flip1-b1"}), 422, "preset"),
        (json!({"config": cfg, "size": "100x100"}), 422, "size.width"),
        (
            json!({"config": cfg, "size": {"width": 640, "height": 9000}}),
            422,
            "size.height",
        ),
        (
            json!({"config": cfg, "size": {"width": "wide"}}),
            422,
            "size.width",
        ),
        (json!({"config": cfg, "timelapse": 0}), 422, "timelapse"),
        (json!({"config": cfg, "timelapse": 65}), 422, "timelapse"),
        (json!({"config": cfg, "start_s": 1.0}), 422, "start_s"),
        (json!({"config": cfg, "camera": "front"}), 422, "camera"),
        (json!({"config": cfg, "camera": {"eye": 1}}), 422, "camera"),
        (json!({"config": cfg, "color_by": "x"}), 422, "color_by"),
        (
            json!({"config": cfg, "layers": {"grid": 3}}),
            422,
            "layers.grid",
        ),
        (
            json!({"config": {"schema_version": 1, "plant": 5}}),
            422,
            "",
        ),
        (json!({"preset": "AAAAAAAAAAAA"}), 404, ""),
        (json!({"config": cfg, "zoom": 2}), 422, "zoom"),
        // Only known after the run is simulated: still a 422 naming the field.
        (json!({"config": cfg, "t_s": 1.0e6}), 422, "t_s"),
        (
            json!({"config": cfg, "timelapse": 4, "end_s": 1.0e6}),
            422,
            "end_s",
        ),
        (
            json!({"config": cfg, "vehicle_scale": 0.1}),
            422,
            "vehicle_scale",
        ),
        (
            json!({"config": cfg, "camera": {"eye_world_m": [0, 0, 1], "target_world_m": [0, 0, 1]}}),
            422,
            "camera.",
        ),
    ];
    for (body, status, field) in cases {
        let a = call_json(&app, "POST", "/api/render", &body, &[]).await;
        let e = error_of(&a, status);
        if !field.is_empty() {
            assert!(
                e["field"].as_str().unwrap_or("").starts_with(field),
                "{body}: {e}"
            );
        }
    }
    let a = call(&app, "POST", "/api/render", Some(b"{nope"), &[]).await;
    error_of(&a, 400);
}

#[tokio::test]
async fn no_adapter_gives_503_naming_the_driver_and_the_rest_works() {
    let mut state = state_with(Limits::default()).await;
    state.render = RenderService::with_factory(
        RenderLimits::default(),
        Box::new(|| {
            Err(RenderError::NoAdapter {
                backends: "vulkan".into(),
                hint: "for Vulkan (lavapipe) install `libvulkan1 mesa-vulkan-drivers`".into(),
            })
        }),
    );
    let app = app(state);
    let a = call(
        &app,
        "GET",
        "/api/presets/flip1-b1/thumbnail.png",
        None,
        &[],
    )
    .await;
    let e = error_of(&a, 503);
    assert_eq!(e["code"], "unavailable");
    assert!(
        e["message"]
            .as_str()
            .unwrap()
            .contains("mesa-vulkan-drivers"),
        "{e}"
    );
    let a = call_json(
        &app,
        "POST",
        "/api/render",
        &json!({"preset": "flip1-b1"}),
        &[],
    )
    .await;
    error_of(&a, 503);
    // Validation still comes first, and the rest of the API is unaffected.
    let a = call(
        &app,
        "GET",
        "/api/presets/flip1-b1/thumbnail.png?size=1x1",
        None,
        &[],
    )
    .await;
    error_of(&a, 422);
    let a = call(&app, "GET", "/api/vehicles", None, &[]).await;
    assert_eq!(a.status, 200);
}

/// Starts `aerobat serve` on a free port with a fresh data directory and
/// the extra environment `env`; returns the child and its address (its
/// stdout is drained so it never blocks).
fn spawn_serve(tag: &str, env: &[(&str, &str)]) -> (std::process::Child, SocketAddr) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_aerobat"));
    cmd.args(["serve", "--addr", "127.0.0.1:0", "--data-dir"])
        .arg(temp_dir(tag))
        .env("RUST_LOG", "warn")
        .env_remove("DATABASE_URL")
        .stdout(Stdio::piped())
        .stderr(Stdio::null());
    for (k, v) in env {
        cmd.env(k, v);
    }
    let mut child = cmd.spawn().unwrap();
    let stdout = child.stdout.take().unwrap();
    let mut lines = BufReader::new(stdout).lines();
    let line = lines.next().expect("server printed nothing").unwrap();
    let addr: SocketAddr = line
        .rsplit("http://")
        .next()
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    std::thread::spawn(move || for _ in lines {});
    (child, addr)
}

/// A real server process whose Vulkan loader finds no driver: it starts,
/// serves the API, and answers the thumbnail with 503 naming the packages.
#[tokio::test]
async fn server_without_a_vulkan_driver_still_runs() {
    let (mut child, addr) = spawn_serve(
        "noadapter",
        &[
            ("WGPU_BACKEND", "vulkan"),
            ("VK_ICD_FILENAMES", "/nonexistent/icd.json"),
            ("VK_DRIVER_FILES", "/nonexistent/icd.json"),
        ],
    );
    let result = async move {
        let (st, _) = http(addr, "GET", "/healthz", None, &[]).await.unwrap();
        assert_eq!(st, 200);
        let (st, body) = http(
            addr,
            "GET",
            "/api/presets/flip1-b1/thumbnail.png",
            None,
            &[],
        )
        .await
        .unwrap();
        let v: Value = serde_json::from_slice(&body).unwrap();
        assert_eq!(st, 503, "{v}");
        let m = v["error"]["message"].as_str().unwrap();
        assert!(m.contains("libvulkan1 mesa-vulkan-drivers"), "{m}");
        let (st, _) = http(addr, "GET", "/api/presets/library", None, &[])
            .await
            .unwrap();
        assert_eq!(st, 200);
    };
    let r = tokio::spawn(result).await;
    let _ = child.kill();
    let _ = child.wait();
    r.unwrap();
}

/// The render queue is bounded: with the render thread stuck, the queue
/// fills and the next request is refused at once with a 503.
#[tokio::test]
async fn full_render_queue_answers_503_at_once() {
    let (release_tx, release_rx) = std::sync::mpsc::channel::<()>();
    let release_rx = Arc::new(std::sync::Mutex::new(release_rx));
    let svc = RenderService::with_factory(
        RenderLimits {
            queue: 1,
            cache_bytes: 1 << 20,
        },
        Box::new(move || {
            // Hold the worker until the test releases it, then report no adapter.
            let _ = release_rx.lock().unwrap().recv();
            Err(RenderError::NoAdapter {
                backends: "vulkan".into(),
                hint: "test".into(),
            })
        }),
    );
    svc.start();
    let a = svc.clone();
    let first = tokio::spawn(async move { a.run(|_| Ok(())).await });
    tokio::time::sleep(std::time::Duration::from_millis(50)).await;
    let t = Instant::now();
    let e = svc.run(|_| Ok(())).await.unwrap_err();
    assert_eq!(e.status(), 503);
    assert!(e.to_string().contains("busy"), "{e}");
    assert!(t.elapsed().as_millis() < 500);
    release_tx.send(()).unwrap();
    let r = first.await.unwrap();
    assert!(r.is_err());
}

/// The run behind a picture is bounded like `POST /api/simulate`'s.
#[tokio::test]
async fn render_refuses_runs_over_the_telemetry_limit() {
    let app = app(state_with(Limits {
        telemetry_samples: 10,
        ..Limits::default()
    })
    .await);
    let a = call_json(
        &app,
        "POST",
        "/api/render",
        &json!({"config": quick_config()}),
        &[],
    )
    .await;
    let e = error_of(&a, 413);
    assert_eq!(e["field"], "config.sim.telemetry_rate_hz", "{e}");
}

/// A real server process that has rendered (the driver's threads live)
/// stops cleanly on SIGTERM: the render thread drops its renderer first, so
/// the exit neither hangs nor crashes. Several rounds, as the failure was a
/// race.
#[tokio::test]
async fn a_server_that_rendered_exits_cleanly_on_sigterm() {
    for round in 0..3 {
        let (mut child, addr) = spawn_serve(&format!("render-exit-{round}"), &[]);
        let (st, _) = http(
            addr,
            "GET",
            "/api/presets/flip1-b1/thumbnail.png",
            None,
            &[],
        )
        .await
        .unwrap();
        // 200 with a driver, 503 without one: either way the thread ran.
        assert!(st == 200 || st == 503, "thumbnail status {st}");
        let ok = Command::new("kill")
            .args(["-TERM", &child.id().to_string()])
            .status()
            .unwrap()
            .success();
        assert!(ok);
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs(20);
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break s;
            }
            if std::time::Instant::now() > deadline {
                let _ = child.kill();
                panic!("round {round}: no exit 20 s after SIGTERM");
            }
            std::thread::sleep(std::time::Duration::from_millis(50));
        };
        assert!(status.success(), "round {round}: exit status {status}");
    }
}
