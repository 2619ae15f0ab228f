//! The `aerobat` command line: summaries, exports, and bad input (exit
//! code 2 with the field named, never a panic).
#![allow(clippy::unwrap_used)] // test helpers may unwrap

use std::process::Command;

fn aerobat() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_aerobat"));
    c.current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    c
}

fn out_dir() -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("aerobat-cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn simulate_prints_the_summary_table() {
    let o = aerobat()
        .args(["simulate", "--preset", "assets/presets/triple-flip.json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    for key in [
        "rho (2.75), maneuver [rad]",
        "RMS rho (4.49), maneuver",
        "Theta max",
        "altitude lost",
        "crash",
        "(simulation)",
    ] {
        assert!(text.contains(key), "missing {key:?} in\n{text}");
    }
}

#[test]
fn json_summary_and_overrides() {
    let o = aerobat()
        .args([
            "simulate",
            "--preset",
            "assets/presets/cobra.json",
            "--plant",
            "ideal",
            "--sensors",
            "ideal",
            "--seed",
            "7",
            "--summary",
            "json",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["kind"], "simulation");
    assert_eq!(v["plant"], "ideal");
    assert_eq!(v["seed"], 7);
    assert!(v["metrics"]["rho_rad"].as_f64().unwrap() < 0.03);
    assert_eq!(v["metrics"]["rho_window"], "maneuver");
    assert_eq!(v["metrics"]["crashed"], false);
}

#[test]
fn consecutive_maneuvers_are_listed() {
    let o = aerobat()
        .args([
            "simulate",
            "--preset",
            "assets/presets/triple-flip.json",
            "--consecutive",
            "3",
            "--summary",
            "json",
        ])
        .output()
        .unwrap();
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["metrics"]["maneuvers"].as_array().unwrap().len(), 3);
}

#[test]
fn exports_csv_with_units_and_json_run() {
    let d = out_dir();
    let csv = d.join("run.csv");
    let json = d.join("run.json");
    for f in [&csv, &json] {
        let o = aerobat()
            .args([
                "simulate",
                "--preset",
                "assets/presets/flip1-b1.json",
                "--out",
            ])
            .arg(f)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.lines().nth(1).unwrap().contains("zero-order hold"));
    let header = text.lines().find(|l| !l.starts_with('#')).unwrap();
    assert!(
        header.contains("t_s") && header.contains("omega_b1_rad_s") && header.contains("pos_n3_m")
    );
    let run: aerobat_sim::Run =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(run.kind, "simulation");
    assert_eq!(run.telemetry.len() + 3, text.lines().count());
}

#[test]
fn bad_input_exits_2_naming_the_field() {
    let d = out_dir();
    // An out-of-range field inside the preset.
    let mut cfg: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../assets/presets/triple-flip.json"
        ))
        .unwrap(),
    )
    .unwrap();
    cfg["maneuver"]["segments"][0]["omega_max_rad_s"] = serde_json::json!(-5.0);
    let bad = d.join("bad.json");
    std::fs::write(&bad, cfg.to_string()).unwrap();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec!["--preset".into(), bad.display().to_string()],
            "maneuver.segments[0].omega_max_rad_s",
        ),
        (
            vec![
                "--preset".into(),
                "assets/presets/triple-flip.json".into(),
                "--vehicle".into(),
                "crazyflie9".into(),
            ],
            "vehicle",
        ),
        (
            vec![
                "--preset".into(),
                "assets/presets/triple-flip.json".into(),
                "--consecutive".into(),
                "0".into(),
            ],
            "flight.consecutive",
        ),
        (
            vec![
                "--preset".into(),
                "assets/presets/triple-flip.json".into(),
                "--plant".into(),
                "warp".into(),
            ],
            "--plant",
        ),
        (
            vec![
                "--preset".into(),
                "assets/presets/triple-flip.json".into(),
                "--out".into(),
                d.join("x.txt").display().to_string(),
            ],
            "--out",
        ),
        (
            vec!["--preset".into(), "does/not/exist.json".into()],
            "--preset",
        ),
    ];
    for (args, field) in cases {
        let o = aerobat().arg("simulate").args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(field), "{args:?}: expected {field:?} in {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn certify_reports_a_bound_for_the_default_gains() {
    let o = aerobat()
        .args([
            "certify",
            "assets/presets/triple-flip.json",
            "--summary",
            "json",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["kind"], "bound");
    assert_eq!(v["certified"], true);
    let s = &v["segments"][0];
    assert!(s["rho_bound_rad"].as_f64().unwrap() > 0.0);
    assert!(s["certificate"]["decay_rate_per_s"].as_f64().unwrap() > 0.0);
}

#[test]
fn compare_and_render_reject_bad_input_with_exit_2() {
    let d = out_dir();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![
                "compare".into(),
                "--maneuver".into(),
                "assets/presets/cobra.json".into(),
                "--controllers".into(),
                "linear,warp".into(),
                "--runs".into(),
                "1".into(),
            ],
            "--controllers",
        ),
        (
            vec![
                "compare".into(),
                "--maneuver".into(),
                "assets/presets/cobra.json".into(),
                "--runs".into(),
                "0".into(),
            ],
            "runs",
        ),
        (
            vec![
                "certify".into(),
                "assets/presets/cobra.json".into(),
                "--e0=-1".into(),
            ],
            "e0",
        ),
        (
            vec![
                "render".into(),
                "assets/presets/cobra.json".into(),
                "--out".into(),
                d.join("x.png").display().to_string(),
            ],
            "not a run",
        ),
    ];
    for (args, field) in cases {
        let o = aerobat().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(field), "{args:?}: expected {field:?} in {err}");
    }
}

#[test]
fn compare_prints_the_bakeoff_table() {
    let o = aerobat()
        .args([
            "compare",
            "--maneuver",
            "assets/presets/cobra.json",
            "--controllers",
            "linear,lyapunov",
            "--runs",
            "2",
            "--summary",
            "json",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["kind"], "simulation");
    assert_eq!(v["results"].as_array().unwrap().len(), 2);
    assert_eq!(v["seeds"], serde_json::json!([1, 2]));
    assert_eq!(v["results"][0]["gains"], "default");
    // A named gain set, and the table says where each row's gains come from.
    let o = aerobat()
        .args([
            "compare",
            "--maneuver",
            "assets/presets/cobra.json",
            "--controllers",
            "linear,linear:seed-style",
            "--runs",
            "1",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(
        table.contains("linear seed-style: seed-style: hand-picked"),
        "{table}"
    );
    assert!(
        table.contains("linear default: tuned by the docs/adaptive.md §8 method"),
        "{table}"
    );
    assert_eq!(v["rho_window"], "maneuver");
}

fn monte_carlo(args: &[&str]) -> std::process::Output {
    let mut all = vec![
        "compare",
        "--maneuver",
        "assets/presets/flip1-b1.json",
        "--controllers",
        "linear,lyapunov",
        "--summary",
        "json",
    ];
    all.extend_from_slice(args);
    aerobat().args(&all).output().unwrap()
}

#[test]
fn compare_randomize_is_reproducible_and_refuses_bad_n() {
    let a = monte_carlo(&["--randomize", "3", "--seed", "5"]);
    assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
    let b = monte_carlo(&[
        "--randomize",
        "3",
        "--seed",
        "5",
        "--uncertainty",
        "crazyflie-typical",
    ]);
    assert!(b.status.success(), "{}", String::from_utf8_lossy(&b.stderr));
    // Same seed, same set: the same table, byte for byte.
    assert_eq!(a.stdout, b.stdout);
    let v: serde_json::Value = serde_json::from_slice(&a.stdout).unwrap();
    assert_eq!(v["kind"], "simulation");
    assert_eq!(v["draws"], 3);
    assert_eq!(v["truths"].as_array().unwrap().len(), 3);
    assert_eq!(v["rho_window"], "maneuver");
    for r in v["results"].as_array().unwrap() {
        assert_eq!(r["gains"], "default");
        assert!(r["gains_source"].as_str().unwrap().contains("§8"), "{r}");
        assert_eq!(r["flights"], 3);
        assert_eq!(r["rho_samples_rad"].as_array().unwrap().len(), 3);
    }
    let c = monte_carlo(&["--randomize", "3", "--seed", "6"]);
    assert_ne!(a.stdout, c.stdout, "another seed draws other truths");
    for n in ["0", "1001"] {
        let o = monte_carlo(&["--randomize", n]);
        assert_eq!(o.status.code(), Some(2));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("randomize") && err.contains("1 to 1000"),
            "{err}"
        );
    }
    let o = monte_carlo(&["--randomize", "2", "--uncertainty", "no/such/file.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--uncertainty"));
}

#[test]
fn sweep_writes_csv_and_parquet_with_rho_sim_and_resumes() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/grids/table-3-1.toml"
    ))
    .unwrap()
    .replace(
        "k_i = { start = 8e-6, stop = 8e-5, step = 4e-6 }",
        "k_i = { values = [8e-6, 6e-5] }",
    )
    .replace(
        "lambda_per_s = { start = 30.0, stop = 330.0, step = 30.0 }",
        "lambda_per_s = { values = [300.0] }",
    )
    .replace(
        "gamma_per_s = { start = 110.0, stop = 230.0, step = 10.0 }",
        "gamma_per_s = { values = [220.0] }",
    );
    let dir = out_dir().join("sweep-cli");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let grid = dir.join("grid.toml");
    std::fs::write(&grid, text).unwrap();
    let run = || {
        aerobat()
            .args(["sweep", "--grid"])
            .arg(&grid)
            .args([
                "--maneuver",
                "assets/presets/flip3-b1.json",
                "--simulate",
                "--out",
            ])
            .arg(dir.join("out"))
            .output()
            .unwrap()
    };
    let o = run();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["total"], 8);
    assert!(v["complete"].as_bool().unwrap());
    let csv = dir.join("out/sweep.csv");
    let (_, cols, rows) = aerobat_lmi::read_sweep(&csv).unwrap();
    assert_eq!(&cols[cols.len() - 2..], ["rho_sim_rad", "crashed"]);
    // the best point minimises f0 over the file (no index is pinned), and
    // the summary says whether it is on an edge
    let optimal: Vec<_> = rows
        .iter()
        .filter(|r| r.status == aerobat_lmi::PointStatus::Optimal)
        .collect();
    let min_f0 = optimal
        .iter()
        .filter_map(|r| r.f0)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(v["best"]["row"]["f0"].as_f64(), Some(min_f0));
    let best_index = v["best"]["row"]["index"].as_u64().unwrap();
    let best = rows.iter().find(|r| r.index == best_index).unwrap();
    assert_eq!(best.f0, Some(min_f0));
    let ch3 = &v["chapter3"];
    let on_edge = v["best"]["on_edge"].as_array().unwrap();
    assert_eq!(ch3["edge"].is_null(), on_edge.is_empty(), "{ch3}");
    if !on_edge.is_empty() {
        assert!(ch3["edge"]["message"].as_str().unwrap().contains("edge"));
    }
    assert!(ch3["assumptions"].as_array().unwrap().len() >= 10);
    // the rank correlation of ρ_bound and ρ_sim over the optimal points
    let rc = &ch3["rank_correlations"][0];
    assert_eq!(rc["column"], "rho_sim_rad");
    assert_eq!(rc["plant"], "rotor");
    assert_eq!(rc["n"].as_u64(), Some(optimal.len() as u64));
    // the maneuver matches the grid: checked, nothing forced
    assert_eq!(ch3["plant_check"]["mismatches"], serde_json::json!([]));
    assert_eq!(ch3["plant_check"]["forced"], false);
    assert!(String::from_utf8_lossy(&o.stderr).contains("Chapter 3 summary"));
    let rho_sim: f64 = best.extra[0].parse().unwrap();
    assert!(rho_sim > 0.0 && rho_sim < 10.0, "{rho_sim}");
    let (_, _, pq) = aerobat_lmi::read_parquet(&dir.join("out/sweep.parquet")).unwrap();
    assert_eq!(pq, rows);
    // run again: everything is resumed, nothing changes
    let before = std::fs::read(&csv).unwrap();
    let o = run();
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        (v["resumed"].as_u64(), v["computed"].as_u64()),
        (Some(8), Some(0))
    );
    assert_eq!(std::fs::read(&csv).unwrap(), before);
    // bad input: exit code 2, the flag named
    let o = aerobat()
        .args([
            "sweep",
            "--grid",
            "nope.toml",
            "--maneuver",
            "assets/presets/flip3-b1.json",
            "--out",
        ])
        .arg(dir.join("bad"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--grid"));
    // a maneuver about another axis than the grid's [plant]: refused, the
    // field named; forced, it runs and the summary says so
    let other = |extra: &[&str]| {
        aerobat()
            .args(["sweep", "--grid"])
            .arg(&grid)
            .args(["--maneuver", "assets/presets/flip3-45.json", "--out"])
            .arg(dir.join("other"))
            .args(extra)
            .output()
            .unwrap()
    };
    let o = other(&[]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("plant.flip_axis"), "{err}");
    assert!(err.contains("--force-plant-mismatch"), "{err}");
    let o = other(&["--force-plant-mismatch"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let pc = &v["chapter3"]["plant_check"];
    assert_eq!(pc["forced"], true);
    assert_eq!(pc["mismatches"][0]["field"], "plant.flip_axis");
    assert!(pc["message"].as_str().unwrap().contains("forced"), "{pc}");
    assert!(String::from_utf8_lossy(&o.stderr).contains("(FORCED)"));
    // more extensions than allowed: refused with the allowed range
    let o = other(&["--force-plant-mismatch", "--extend-until-interior", "99"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("1 to 8"));
}

/// A reader that goes away (`aerobat simulate | head -c 0`) ends the output
/// quietly: exit 0, no panic message.
#[test]
fn a_closed_stdout_is_not_a_panic() {
    for args in [
        vec!["simulate", "--preset", "assets/presets/triple-flip.json"],
        vec![
            "simulate",
            "--preset",
            "assets/presets/triple-flip.json",
            "--summary",
            "json",
        ],
    ] {
        let mut child = aerobat()
            .args(&args)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        // Close the read end before the run has finished: its writes fail
        // with EPIPE.
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(o.status.success(), "{args:?}: {} {err}", o.status);
    }
}

/// One blocking HTTP/1.1 GET: the status code and the body.
fn http_get(addr: &str, path: &str) -> (u16, String) {
    use std::io::{Read, Write};
    let mut s = std::net::TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(std::time::Duration::from_secs(10)))
        .unwrap();
    write!(
        s,
        "GET {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n"
    )
    .unwrap();
    let mut text = String::new();
    s.read_to_string(&mut text).unwrap();
    let status = text
        .split(' ')
        .nth(1)
        .and_then(|c| c.parse().ok())
        .unwrap_or_else(|| panic!("not an HTTP answer: {text:?}"));
    let body = text.split_once("\r\n\r\n").map_or("", |(_, b)| b);
    (status, body.to_string())
}

/// `aerobat serve` with no flags takes its configuration from the
/// environment (as the container image does: AEROBAT_ADDR, AEROBAT_DATA_DIR,
/// AEROBAT_WEB_DIR; no DATABASE_URL: SQLite in the data directory), and
/// SIGTERM stops it cleanly: exit status 0 within 15 s.
#[test]
fn serve_takes_its_configuration_from_the_environment_and_stops_on_sigterm() {
    use std::io::{BufRead, BufReader};
    use std::process::Stdio;
    use std::time::{Duration, Instant};

    let dir = out_dir().join("serve-env");
    let _ = std::fs::remove_dir_all(&dir);
    let (data, web) = (dir.join("data"), dir.join("web"));
    std::fs::create_dir_all(&web).unwrap();
    std::fs::write(
        web.join("index.html"),
        "<!doctype html><p>from AEROBAT_WEB_DIR</p>",
    )
    .unwrap();
    let mut child = aerobat()
        .arg("serve")
        .env("AEROBAT_ADDR", "127.0.0.1:0")
        .env("AEROBAT_DATA_DIR", &data)
        .env("AEROBAT_WEB_DIR", &web)
        .env_remove("DATABASE_URL")
        .env("RUST_LOG", "info")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The log goes to a pipe here: plain text, no terminal colour codes.
    let stderr = child.stderr.take().unwrap();
    let log = std::thread::spawn(move || {
        let mut text = String::new();
        std::io::Read::read_to_string(&mut BufReader::new(stderr), &mut text).unwrap();
        text
    });
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let line = lines.next().expect("the server printed nothing").unwrap();
    let addr = line
        .rsplit("http://")
        .next()
        .filter(|a| a.starts_with("127.0.0.1:") && !a.ends_with(":0"))
        .unwrap_or_else(|| panic!("not listening on AEROBAT_ADDR: {line:?}"))
        .trim()
        .to_string();
    std::thread::spawn(move || for _ in lines {});

    let (status, body) = http_get(&addr, "/healthz");
    assert_eq!(status, 200, "{body}");
    let health: serde_json::Value = serde_json::from_str(&body).unwrap();
    assert_eq!(health["status"], "ok", "{health}");
    assert_eq!(health["database"], "sqlite", "{health}");
    assert!(
        data.join("aerobat.db").is_file(),
        "no SQLite file in AEROBAT_DATA_DIR"
    );
    let (status, body) = http_get(&addr, "/");
    assert_eq!(status, 200, "{body}");
    assert!(body.contains("from AEROBAT_WEB_DIR"), "{body}");

    let ok = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok);
    let deadline = Instant::now() + Duration::from_secs(15);
    let st = loop {
        if let Some(st) = child.try_wait().unwrap() {
            break st;
        }
        assert!(Instant::now() < deadline, "no exit 15 s after SIGTERM");
        std::thread::sleep(Duration::from_millis(50));
    };
    assert!(st.success(), "exit status after SIGTERM: {st}");
    let log = log.join().unwrap();
    assert!(log.contains("INFO"), "no log lines: {log:?}");
    assert!(
        !log.contains('\u{1b}'),
        "ANSI escape codes in a log written to a pipe: {log:?}"
    );
}

/// A flapping-wing preset (Chapter 6) flies through `aerobat simulate` with
/// its own summary and exports; quadrotor-only flags and commands refuse it,
/// naming why.
#[test]
fn simulate_flies_a_flapping_wing_preset() {
    let dir = out_dir();
    let csv = dir.join("bee.csv");
    let o = aerobat()
        .args([
            "simulate",
            "--preset",
            "assets/presets/flapping/beeplus-position-hold.json",
            "--out",
        ])
        .arg(&csv)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    for key in [
        "Bee+ (four wings)",
        "(simulation)",
        "position RMS error n1 [m]",
        "pitch at the flapping frequency [deg]",
        "feasibility (estimate)",
        "landed",
    ] {
        assert!(text.contains(key), "missing {key:?} in\n{text}");
    }
    let table = std::fs::read_to_string(&csv).unwrap();
    let header = table.lines().nth(1).unwrap();
    assert!(header.starts_with("t_s,pos_n1_m,") && header.contains("drive1_v"));
    let o = aerobat()
        .args([
            "simulate",
            "--preset",
            "assets/presets/flapping/robobee-position-hold.json",
            "--summary",
            "json",
            "--vehicle",
            "beeplus",
            "--seed",
            "3",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["vehicle"], "beeplus");
    assert_eq!(v["seed"], 3);
    assert_eq!(v["kind"], "simulation");
    let o = aerobat()
        .args([
            "simulate",
            "--preset",
            "assets/presets/flapping/robobee-position-hold.json",
            "--plant",
            "ideal",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--plant"));
    let o = aerobat()
        .args([
            "certify",
            "assets/presets/flapping/robobee-position-hold.json",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("Proposition 2.5 does not apply"));
}
