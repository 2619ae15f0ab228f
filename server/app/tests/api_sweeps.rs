//! Sweep jobs over HTTP and a real WebSocket: create, progress events,
//! results as CSV and Parquet (which agree), the plot points, cancel, bad
//! grids naming the field, too many jobs (429), and jobs surviving a
//! restart of the server (a job left running resumes from its CSV).
#![allow(clippy::unwrap_used)]

mod api_support;

use std::path::Path;
use std::time::{Duration, Instant};

use aerobat::server::sweeps::{SweepJobs, SweepLimits};
use aerobat::server::{Limits, app};
use api_support::*;
use axum::Router;
use futures_util::StreamExt;
use serde_json::{Value, json};
use tokio_tungstenite::tungstenite::Message;

fn table_3_1_text() -> String {
    std::fs::read_to_string(format!(
        "{}/../../assets/grids/table-3-1.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// A 108-point user grid with the Table 3.1 settings, as TOML text.
fn small_grid_toml() -> String {
    table_3_1_text()
        .replace("name = \"table-3-1\"", "name = \"small\"")
        .replace(
            "k_i = { start = 8e-6, stop = 8e-5, step = 4e-6 }",
            "k_i = { values = [1.2e-5, 2.4e-5, 6e-5] }",
        )
        .replace(
            "lambda_per_s = { start = 30.0, stop = 330.0, step = 30.0 }",
            "lambda_per_s = { values = [60.0, 150.0] }",
        )
        .replace(
            "gamma_per_s = { start = 110.0, stop = 230.0, step = 10.0 }",
            "gamma_per_s = { start = 150.0, stop = 200.0, step = 50.0 }",
        )
}

async fn sweep_app(data: &Path, limits: SweepLimits) -> Router {
    let jobs = SweepJobs::open(data, limits).unwrap();
    app(state_with(Limits::default()).await.with_sweeps(jobs))
}

fn limits(running: usize, queued: usize) -> SweepLimits {
    SweepLimits {
        running,
        queued,
        ..SweepLimits::default()
    }
}

async fn create(app: &Router, body: Value) -> Value {
    let a = call_json(app, "POST", "/api/sweeps", &body, &[]).await;
    assert_eq!(
        a.status,
        202,
        "{}",
        String::from_utf8_lossy(&a.body[..a.body.len().min(600)])
    );
    let v = a.json();
    assert_eq!(
        a.headers["location"].to_str().unwrap(),
        format!("/api/sweeps/{}", v["id"].as_str().unwrap())
    );
    v
}

async fn wait_final(app: &Router, id: &str) -> Value {
    let t0 = Instant::now();
    loop {
        let v = call(app, "GET", &format!("/api/sweeps/{id}"), None, &[])
            .await
            .json();
        if ["done", "cancelled", "failed"].contains(&v["status"].as_str().unwrap()) {
            return v;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(300),
            "job {id} never ended: {v}"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

#[tokio::test]
async fn a_small_user_grid_runs_streams_progress_and_downloads_agree() {
    let data = temp_dir("sweeps");
    let app = sweep_app(&data, limits(1, 2)).await;
    let addr = bind(app.clone()).await;
    // The 1/500 shard of Table 3.1 with every solution flown: long enough
    // (seconds) for progress events before the end.
    let job = create(
        &app,
        json!({"grid": "table-3-1", "shard": "1/500", "simulate": true, "maneuver": "flip3-b1"}),
    )
    .await;
    let id = job["id"].as_str().unwrap().to_string();
    assert_eq!(job["points"], 1962);
    assert_eq!(job["grid"], "table-3-1");
    let (mut ws, _) =
        tokio_tungstenite::connect_async(format!("ws://{addr}/api/sweeps/{id}/events"))
            .await
            .unwrap();
    let mut msgs = Vec::new();
    // Every event is a `SweepEvent` of the OpenAPI document (the web's type).
    let schema = component_validator("SweepEvent");
    loop {
        let m = tokio::time::timeout(Duration::from_secs(300), ws.next())
            .await
            .expect("no event in 300 s");
        match m {
            Some(Ok(Message::Text(t))) => {
                let v: Value = serde_json::from_str(t.as_str()).unwrap();
                assert_eq!(v["v"], 1, "{v}");
                assert_eq!(v["id"], id.as_str());
                let broken = schema_errors(&schema, &v);
                assert!(broken.is_empty(), "{v}: {broken:?}");
                msgs.push(v);
            }
            Some(Ok(Message::Close(f))) => {
                assert_eq!(u16::from(f.unwrap().code), 1000);
                break;
            }
            Some(Ok(_)) => {}
            None | Some(Err(_)) => break,
        }
    }
    let last = msgs.last().unwrap();
    assert_eq!(last["type"], "done", "{last}");
    assert_eq!(last["progress"]["done"], 1962);
    assert!(last["summary"]["best"]["row"]["f0"].as_f64().unwrap() > 0.0);
    // the Chapter 3 part: assumptions, the plant check, ρ_bound–ρ_sim ranks
    let ch3 = &last["summary"]["chapter3"];
    assert!(ch3["assumptions"].as_array().unwrap().len() >= 10, "{ch3}");
    assert_eq!(ch3["plant_check"]["mismatches"], json!([]), "{ch3}");
    assert_eq!(ch3["plant_check"]["forced"], false);
    assert_eq!(ch3["rank_correlations"][0]["plant"], "rotor");
    assert_eq!(
        ch3["rank_correlations"][0]["n"],
        last["summary"]["counts"]["optimal"]
    );
    assert_eq!(
        ch3["edge"].is_null(),
        last["summary"]["best"]["on_edge"]
            .as_array()
            .unwrap()
            .is_empty()
    );
    let progress: Vec<&Value> = msgs.iter().filter(|m| m["type"] == "progress").collect();
    assert!(
        !progress.is_empty(),
        "no progress event before done: {msgs:?}"
    );
    // done never goes down, and stays within the total
    let dones: Vec<u64> = msgs
        .iter()
        .map(|m| m["progress"]["done"].as_u64().unwrap())
        .collect();
    assert!(dones.windows(2).all(|w| w[0] <= w[1]), "{dones:?}");
    assert!(progress.iter().all(|m| m["progress"]["total"] == 1962));

    let v = wait_final(&app, &id).await;
    assert_eq!(v["status"], "done");
    assert_eq!(v["summary"]["rows"], 1962);
    assert!(v["summary"].get("path").is_none(), "no server paths leak");
    // CSV and Parquet downloads hold the same rows
    let csv = call(
        &app,
        "GET",
        &format!("/api/sweeps/{id}/results.csv"),
        None,
        &[],
    )
    .await;
    assert_eq!(csv.status, 200);
    assert!(
        csv.headers["content-type"]
            .to_str()
            .unwrap()
            .starts_with("text/csv")
    );
    let pq = call(
        &app,
        "GET",
        &format!("/api/sweeps/{id}/results.parquet"),
        None,
        &[],
    )
    .await;
    assert_eq!(pq.status, 200);
    assert_eq!(&pq.body[..4], b"PAR1");
    let dir = temp_dir("dl");
    std::fs::write(dir.join("a.csv"), &csv.body).unwrap();
    std::fs::write(dir.join("a.parquet"), &pq.body).unwrap();
    let (h1, c1, r1) = aerobat_lmi::read_sweep(&dir.join("a.csv")).unwrap();
    let (h2, c2, r2) = aerobat_lmi::read_parquet(&dir.join("a.parquet")).unwrap();
    assert_eq!(r1.len(), 1962);
    assert_eq!((h1, c1.clone()), (h2, c2));
    assert_eq!(r1, r2);
    assert_eq!(c1.last().unwrap(), "crashed");
    // the plot points: optimal rows, ρ_sim present, best point included
    let p = call(
        &app,
        "GET",
        &format!("/api/sweeps/{id}/points?max_points=10"),
        None,
        &[],
    )
    .await
    .json();
    let optimal = r1
        .iter()
        .filter(|r| r.status == aerobat_lmi::PointStatus::Optimal)
        .count();
    assert_eq!(p["optimal"], optimal);
    assert!(p["returned"].as_u64().unwrap() <= 10);
    assert!(p["simulated"].as_bool().unwrap());
    let best = v["summary"]["best"]["row"]["index"].as_u64().unwrap();
    assert_eq!(p["best_index"], best);
    let pts = p["points"].as_array().unwrap();
    let bp = pts
        .iter()
        .find(|x| x["index"] == best)
        .expect("best point kept");
    let row = r1.iter().find(|r| r.index == best).unwrap();
    assert_eq!(
        bp["rho3_over_rho2_per_s"].as_f64().unwrap(),
        row.rho3.unwrap() / row.rho2.unwrap()
    );
    assert_eq!(bp["gains"]["k_i"], json!(row.point.k_i));
    assert_eq!(bp["gains"]["k_p"], json!(row.k_p.unwrap()));
    assert_eq!(
        bp["rho_sim_rad"].as_f64().unwrap(),
        row.extra[0].parse::<f64>().unwrap()
    );
    let all = call(&app, "GET", &format!("/api/sweeps/{id}/points"), None, &[])
        .await
        .json();
    assert_eq!(all["returned"], optimal);
    // bad query
    let e = error_of(
        &call(
            &app,
            "GET",
            &format!("/api/sweeps/{id}/points?max_points=1"),
            None,
            &[],
        )
        .await,
        422,
    );
    assert_eq!(e["field"], "max_points");
}

#[tokio::test]
async fn inline_grids_toml_and_json_give_the_same_rows() {
    let data = temp_dir("sweeps");
    let app = sweep_app(&data, limits(1, 2)).await;
    let text = small_grid_toml();
    let a = create(&app, json!({"grid": text})).await;
    let ida = a["id"].as_str().unwrap().to_string();
    assert_eq!(a["points"], 108);
    assert_eq!(a["grid"], "small");
    assert!(!a["simulate"].as_bool().unwrap());
    let va = wait_final(&app, &ida).await;
    assert_eq!(va["status"], "done");
    let tv: toml::Value = toml::from_str(&text).unwrap();
    let obj = serde_json::to_value(tv).unwrap();
    let b = create(&app, json!({"grid": obj})).await;
    let idb = b["id"].as_str().unwrap().to_string();
    wait_final(&app, &idb).await;
    let rows = |body: &[u8]| {
        let d = temp_dir("cmp");
        std::fs::write(d.join("x.csv"), body).unwrap();
        aerobat_lmi::read_sweep(&d.join("x.csv")).unwrap().2
    };
    let ca = call(
        &app,
        "GET",
        &format!("/api/sweeps/{ida}/results.csv"),
        None,
        &[],
    )
    .await;
    let cb = call(
        &app,
        "GET",
        &format!("/api/sweeps/{idb}/results.csv"),
        None,
        &[],
    )
    .await;
    assert_eq!(rows(&ca.body), rows(&cb.body));
    assert_eq!(rows(&ca.body).len(), 108);
}

#[tokio::test]
async fn bad_requests_name_the_field() {
    let data = temp_dir("sweeps");
    let app = sweep_app(
        &data,
        SweepLimits {
            max_points: 50_000,
            ..limits(1, 2)
        },
    )
    .await;
    let post = |b: Value| {
        let app = app.clone();
        async move { call_json(&app, "POST", "/api/sweeps", &b, &[]).await }
    };
    let e = error_of(&post(json!({"grid": "no-such-grid"})).await, 422);
    assert_eq!(e["field"], "grid");
    assert!(e["allowed"].as_str().unwrap().contains("table-3-1"));
    // a value out of range inside a TOML grid
    let bad = small_grid_toml().replace("b_s = 10.0", "b_s = -1.0");
    let e = error_of(&post(json!({"grid": bad})).await, 422);
    assert_eq!(e["field"], "grid.subproblem.b_s", "{e}");
    // a bad axis in a JSON grid, with its value
    let mut obj =
        serde_json::to_value(toml::from_str::<toml::Value>(&small_grid_toml()).unwrap()).unwrap();
    obj["grid"]["lambda_per_s"] = json!({"start": 10.0, "stop": 5.0, "step": 1.0});
    let e = error_of(&post(json!({"grid": obj.clone()})).await, 422);
    assert_eq!(e["field"], "grid.grid.lambda_per_s", "{e}");
    // wrong type, unknown field
    obj["grid"]["lambda_per_s"] = json!("fast");
    let e = error_of(&post(json!({"grid": obj})).await, 422);
    assert!(
        e["field"]
            .as_str()
            .unwrap()
            .starts_with("grid.grid.lambda_per_s"),
        "{e}"
    );
    let e = error_of(&post(json!({"grid": "table-3-1", "colour": 1})).await, 422);
    assert_eq!(e["field"], "colour");
    // TOML syntax
    let e = error_of(&post(json!({"grid": "name = [unclosed"})).await, 422);
    assert_eq!(e["field"], "grid");
    // too many points (limit 50 000 here), with the count
    let e = error_of(&post(json!({"grid": "table-3-1"})).await, 422);
    assert_eq!(e["field"], "grid");
    assert_eq!(e["value"], "980837 points");
    assert!(e["allowed"].as_str().unwrap().contains("50000"));
    // shard, plant, maneuver
    let e = error_of(
        &post(json!({"grid": "table-3-1", "shard": "0/3"})).await,
        422,
    );
    assert_eq!(e["field"], "shard");
    let e = error_of(
        &post(json!({"grid": "table-3-1", "shard": "1/100", "simulate": true, "plant": "jet"}))
            .await,
        422,
    );
    assert_eq!(e["field"], "plant");
    let e = error_of(
        &post(json!({"grid": "table-3-1", "shard": "1/100", "simulate": true, "maneuver": "nope"}))
            .await,
        422,
    );
    assert_eq!(e["field"], "maneuver");
    let mut cfg = preset_json("flip3-b1");
    cfg["maneuver"]["segments"][0]["omega_max_rad_s"] = json!(-3.0);
    let e = error_of(
        &post(json!({"grid": "table-3-1", "shard": "1/100", "simulate": true, "maneuver": cfg}))
            .await,
        422,
    );
    assert_eq!(
        e["field"], "maneuver.maneuver.segments[0].omega_max_rad_s",
        "{e}"
    );
    // a maneuver that is not the grid's: refused naming the field
    let e = error_of(
        &post(json!({"grid": "table-3-1", "shard": "1/100", "simulate": true, "maneuver": "flip3-45"}))
            .await,
        422,
    );
    assert_eq!(e["field"], "grid.plant.flip_axis", "{e}");
    assert!(
        e["allowed"]
            .as_str()
            .unwrap()
            .contains("force_plant_mismatch"),
        "{e}"
    );
    // extensions beyond the limit, or of a shard; the nominal plant without flights
    let e = error_of(
        &post(json!({"grid": small_grid_toml(), "extend_until_interior": 99})).await,
        422,
    );
    assert_eq!(e["field"], "extend_until_interior");
    assert!(e["allowed"].as_str().unwrap().contains("1 to 8"), "{e}");
    let e = error_of(
        &post(json!({"grid": small_grid_toml(), "shard": "1/2", "extend_until_interior": 2})).await,
        422,
    );
    assert_eq!(e["field"], "extend_until_interior");
    let e = error_of(
        &post(json!({"grid": small_grid_toml(), "also_nominal": true})).await,
        422,
    );
    assert_eq!(e["field"], "also_nominal");
    // malformed JSON, unknown job
    let a = call(&app, "POST", "/api/sweeps", Some(b"{"), &[]).await;
    error_of(&a, 400);
    let e = error_of(
        &call(&app, "GET", "/api/sweeps/AAAAAAAAAAAA", None, &[]).await,
        404,
    );
    assert_eq!(e["code"], "not_found");
    // nothing was queued by any of these
    let grids = call(&app, "GET", "/api/sweeps/grids", None, &[])
        .await
        .json();
    assert_eq!(grids[0]["name"], "table-3-1");
    assert_eq!(grids[0]["points"], 980_837);
}

#[tokio::test]
async fn cancel_and_too_many_jobs() {
    let data = temp_dir("sweeps");
    let app = sweep_app(&data, limits(1, 1)).await;
    // two long jobs: one runs, one waits; a third is refused
    let a = create(&app, json!({"grid": "table-3-1", "simulate": true})).await;
    let b = create(&app, json!({"grid": "table-3-1"})).await;
    let r = call_json(
        &app,
        "POST",
        "/api/sweeps",
        &json!({"grid": "table-3-1"}),
        &[],
    )
    .await;
    let e = error_of(&r, 429);
    assert!(
        e["message"]
            .as_str()
            .unwrap()
            .contains("at most 1 running and 1 queued"),
        "{e}"
    );
    assert!(r.headers.contains_key("retry-after"));
    let (ida, idb) = (a["id"].as_str().unwrap(), b["id"].as_str().unwrap());
    // downloads wait for the end
    let e = error_of(
        &call(
            &app,
            "GET",
            &format!("/api/sweeps/{ida}/results.csv"),
            None,
            &[],
        )
        .await,
        409,
    );
    assert_eq!(e["code"], "sweep_not_finished");
    // the queued one is cancelled at once
    let vb = call(&app, "DELETE", &format!("/api/sweeps/{idb}"), None, &[]).await;
    assert_eq!(vb.status, 200);
    assert_eq!(vb.json()["status"], "cancelled");
    // the running one stops once it has done some points
    let t0 = Instant::now();
    loop {
        let v = call(&app, "GET", &format!("/api/sweeps/{ida}"), None, &[])
            .await
            .json();
        if v["status"] == "running" && v["progress"]["done"].as_u64().unwrap() > 0 {
            break;
        }
        assert!(t0.elapsed() < Duration::from_secs(120), "{v}");
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    call(&app, "DELETE", &format!("/api/sweeps/{ida}"), None, &[]).await;
    let va = wait_final(&app, ida).await;
    assert_eq!(va["status"], "cancelled", "{va}");
    let rows = va["summary"]["rows"].as_u64().unwrap();
    assert!(rows > 0 && rows < 980_837, "{rows}");
    assert!(!va["summary"]["complete"].as_bool().unwrap());
    // a new job is admitted now; the partial results download in both formats
    let c = create(&app, json!({"grid": small_grid_toml()})).await;
    wait_final(&app, c["id"].as_str().unwrap()).await;
    let csv = call(
        &app,
        "GET",
        &format!("/api/sweeps/{ida}/results.csv"),
        None,
        &[],
    )
    .await;
    let pq = call(
        &app,
        "GET",
        &format!("/api/sweeps/{ida}/results.parquet"),
        None,
        &[],
    )
    .await;
    assert_eq!((csv.status.as_u16(), pq.status.as_u16()), (200, 200));
    let d = temp_dir("partial");
    std::fs::write(d.join("p.csv"), &csv.body).unwrap();
    std::fs::write(d.join("p.parquet"), &pq.body).unwrap();
    let r1 = aerobat_lmi::read_sweep(&d.join("p.csv")).unwrap().2;
    let r2 = aerobat_lmi::read_parquet(&d.join("p.parquet")).unwrap().2;
    assert_eq!(r1.len() as u64, rows);
    assert_eq!(r1, r2);
    // cancelling an ended job changes nothing
    let again = call(&app, "DELETE", &format!("/api/sweeps/{ida}"), None, &[])
        .await
        .json();
    assert_eq!(again["status"], "cancelled");
    assert_eq!(again["summary"]["rows"], rows);
}

#[tokio::test]
async fn jobs_survive_a_restart_and_a_job_left_running_resumes() {
    let data = temp_dir("sweeps");
    let (id_done, id_cut, rows_cut) = {
        let app = sweep_app(&data, limits(1, 2)).await;
        let a = create(&app, json!({"grid": small_grid_toml()})).await;
        let id_done = a["id"].as_str().unwrap().to_string();
        wait_final(&app, &id_done).await;
        let b = create(&app, json!({"grid": "table-3-1", "shard": "1/40"})).await;
        let id_cut = b["id"].as_str().unwrap().to_string();
        let t0 = Instant::now();
        loop {
            let v = call(&app, "GET", &format!("/api/sweeps/{id_cut}"), None, &[])
                .await
                .json();
            if v["progress"]["done"].as_u64().unwrap() > 0 || v["status"] == "done" {
                break;
            }
            assert!(t0.elapsed() < Duration::from_secs(120));
            tokio::time::sleep(Duration::from_millis(10)).await;
        }
        call(&app, "DELETE", &format!("/api/sweeps/{id_cut}"), None, &[]).await;
        let v = wait_final(&app, &id_cut).await;
        (id_done, id_cut, v["summary"]["rows"].as_u64().unwrap_or(0))
    };
    // as if the server had been killed while the job ran
    let state_path = data.join("sweeps").join(&id_cut).join("state.json");
    let mut st: Value = serde_json::from_slice(&std::fs::read(&state_path).unwrap()).unwrap();
    let was_done = st["status"] == "done";
    st["status"] = json!("running");
    st["summary"] = Value::Null;
    std::fs::write(&state_path, serde_json::to_vec(&st).unwrap()).unwrap();
    let csv_before =
        std::fs::read_to_string(data.join("sweeps").join(&id_done).join("sweep.csv")).unwrap();

    let app = sweep_app(&data, limits(1, 2)).await;
    let v = call(&app, "GET", &format!("/api/sweeps/{id_done}"), None, &[])
        .await
        .json();
    assert_eq!(v["status"], "done");
    let csv = call(
        &app,
        "GET",
        &format!("/api/sweeps/{id_done}/results.csv"),
        None,
        &[],
    )
    .await;
    assert_eq!(String::from_utf8(csv.body).unwrap(), csv_before);
    let v = wait_final(&app, &id_cut).await;
    assert_eq!(v["status"], "done", "{v}");
    assert_eq!(v["summary"]["rows"], 24_521);
    if !was_done {
        assert_eq!(v["summary"]["resumed"], rows_cut);
        assert!(rows_cut > 0);
    }
    // the resumed file equals a fresh sweep of the same shard
    let fresh = temp_dir("fresh").join("sweep.csv");
    let g = aerobat_lmi::Grid::from_toml_str(&table_3_1_text()).unwrap();
    aerobat_lmi::run_sweep(
        &g,
        &fresh,
        &aerobat_lmi::SweepOptions {
            shard: aerobat_lmi::Shard::parse("1/40").unwrap(),
            ..aerobat_lmi::SweepOptions::default()
        },
        None,
        &mut |_| {},
    )
    .unwrap();
    let got = call(
        &app,
        "GET",
        &format!("/api/sweeps/{id_cut}/results.csv"),
        None,
        &[],
    )
    .await;
    assert_eq!(
        String::from_utf8(got.body).unwrap(),
        std::fs::read_to_string(&fresh).unwrap()
    );
}
