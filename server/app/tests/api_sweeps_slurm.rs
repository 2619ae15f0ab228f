//! The server's Slurm sweep backend against stand-ins for `sbatch`,
//! `squeue`, `sacct` and `scancel` (tests/fake_slurm: the jobs run at once,
//! the array's tasks with the SLURM_ARRAY_* variables of a real array), so
//! that it is tested where no Slurm is installed: a web-started sweep runs
//! as an array of `aerobat sweep --shard auto` tasks and a merge job, and
//! gives the same results (byte for byte) and summary as the in-process
//! backend; a failing array fails the job with its rows kept.
//! tools/slurm/cluster-test.sh runs the same against a real Slurm.
#![allow(clippy::unwrap_used)]

mod api_support;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use aerobat::server::slurm::SlurmTools;
use aerobat::server::sweeps::{SlurmBackend, SweepBackend, SweepJobs, SweepLimits};
use aerobat::server::{Limits, app};
use api_support::*;
use axum::Router;
use serde_json::{Value, json};

/// A 16-point grid with the Table 3.1 settings.
fn grid_toml() -> String {
    std::fs::read_to_string(format!(
        "{}/../../assets/grids/table-3-1.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
    .replace("name = \"table-3-1\"", "name = \"small\"")
    .replace(
        "k_i = { start = 8e-6, stop = 8e-5, step = 4e-6 }",
        "k_i = { values = [8e-6, 6e-5] }",
    )
    .replace(
        "lambda_per_s = { start = 30.0, stop = 330.0, step = 30.0 }",
        "lambda_per_s = { values = [150.0, 300.0] }",
    )
    .replace(
        "gamma_per_s = { start = 110.0, stop = 230.0, step = 10.0 }",
        "gamma_per_s = { values = [220.0] }",
    )
}

/// The stand-ins, copied into `dir` (their job state goes next to them).
fn fake_slurm(dir: &Path) -> PathBuf {
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fake_slurm");
    for name in ["sbatch", "squeue", "sacct", "scancel"] {
        std::fs::copy(src.join(name), bin.join(name)).unwrap();
    }
    bin
}

fn slurm_limits(bin: &Path, aerobat: &str) -> SweepLimits {
    SweepLimits {
        backend: SweepBackend::Slurm(SlurmBackend {
            aerobat: aerobat.into(),
            shards: 3,
            partition: None,
            time: None,
            cpus_per_task: 1,
            poll: Duration::from_millis(50),
            tools: SlurmTools {
                bin_dir: Some(bin.to_path_buf()),
            },
        }),
        ..SweepLimits::default()
    }
}

async fn sweep_app(data: &Path, limits: SweepLimits) -> Router {
    let jobs = SweepJobs::open(data, limits).unwrap();
    app(state_with(Limits::default()).await.with_sweeps(jobs))
}

async fn run_job(app: &Router, body: &Value) -> (String, Value) {
    let a = call_json(app, "POST", "/api/sweeps", body, &[]).await;
    assert_eq!(a.status, 202, "{}", String::from_utf8_lossy(&a.body));
    let id = a.json()["id"].as_str().unwrap().to_string();
    let t0 = Instant::now();
    loop {
        let v = call(app, "GET", &format!("/api/sweeps/{id}"), None, &[])
            .await
            .json();
        if ["done", "failed", "cancelled"].contains(&v["status"].as_str().unwrap_or("")) {
            return (id, v);
        }
        assert!(t0.elapsed() < Duration::from_secs(120), "{v}");
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
}

async fn body_of(app: &Router, path: &str) -> Vec<u8> {
    let a = call(app, "GET", path, None, &[]).await;
    assert_eq!(a.status, 200, "{path}");
    a.body
}

fn without_time(mut v: Value) -> Value {
    if let Some(o) = v.as_object_mut() {
        for k in ["elapsed_s", "resumed", "computed"] {
            o.remove(k);
        }
    }
    v
}

/// The same job run by the in-process backend and by the Slurm one (the
/// stand-ins in `dir`), each to its end: the two apps, ids and final views.
struct BothBackends {
    local: Router,
    lid: String,
    lv: Value,
    slurm: Router,
    sid: String,
    sv: Value,
}

async fn run_on_both(dir: &Path, body: &Value) -> BothBackends {
    let bin = fake_slurm(dir);
    let local = sweep_app(&dir.join("local"), SweepLimits::default()).await;
    let (lid, lv) = run_job(&local, body).await;
    assert_eq!(lv["status"], "done", "{lv}");
    let slurm = sweep_app(
        &dir.join("slurm"),
        slurm_limits(&bin, env!("CARGO_BIN_EXE_aerobat")),
    )
    .await;
    let (sid, sv) = run_job(&slurm, body).await;
    assert_eq!(sv["status"], "done", "{sv}");
    BothBackends {
        local,
        lid,
        lv,
        slurm,
        sid,
        sv,
    }
}

impl BothBackends {
    /// The downloads are the same bytes, the summaries the same (but for times).
    async fn assert_same_results(&self) {
        for f in ["results.csv", "results.parquet"] {
            let a = body_of(&self.local, &format!("/api/sweeps/{}/{f}", self.lid)).await;
            let b = body_of(&self.slurm, &format!("/api/sweeps/{}/{f}", self.sid)).await;
            assert!(a == b, "{f} differs between the backends");
        }
        assert_eq!(
            without_time(self.lv["summary"].clone()),
            without_time(self.sv["summary"].clone())
        );
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_web_sweep_on_slurm_equals_the_in_process_one() {
    let dir = temp_dir("slurm-backend");
    let body =
        json!({"grid": grid_toml(), "simulate": true, "maneuver": "flip3-b1", "plant": "rotor"});
    let both = run_on_both(&dir, &body).await;
    let (lid, sid) = (&both.lid, &both.sid);
    assert_eq!(both.sv["progress"]["done"], 16);
    both.assert_same_results().await;
    let a = body_of(&both.local, &format!("/api/sweeps/{lid}/points")).await;
    let b = body_of(&both.slurm, &format!("/api/sweeps/{sid}/points")).await;
    assert!(a == b, "points differ between the backends");
    // it ran as an array of three shards and a merge
    let job = dir.join("slurm/sweeps").join(sid);
    for k in 1..=3 {
        let f = job.join(format!("shards/sweep-shard-000{k}-of-0003.csv"));
        assert!(f.is_file(), "{}", f.display());
    }
    let ids: Value =
        serde_json::from_slice(&std::fs::read(job.join("slurm.json")).unwrap()).unwrap();
    assert!(
        ids["array"].is_string() && ids["merge"].is_string(),
        "{ids}"
    );
    let script = std::fs::read_to_string(job.join("slurm/job.sbatch")).unwrap();
    assert!(script.contains("#SBATCH --array=0-2"), "{script}");
    assert!(script.contains("--simulate --plant rotor"), "{script}");
}

/// A web sweep of one shard (2/3) of the grid runs on Slurm too: its three
/// tasks split that shard (2/9, 5/9, 8/9), and the merge gives the files
/// the in-process job writes for 2/3.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_web_sweep_of_one_shard_on_slurm_equals_the_in_process_one() {
    let dir = temp_dir("slurm-backend-shard");
    let body = json!({"grid": grid_toml(), "shard": "2/3"});
    let both = run_on_both(&dir, &body).await;
    assert_eq!(both.sv["shard"], "2/3");
    assert_eq!(both.sv["progress"]["done"], both.lv["progress"]["done"]);
    both.assert_same_results().await;
    let job = dir.join("slurm/sweeps").join(&both.sid);
    for k in [2, 5, 8] {
        let f = job.join(format!("shards/sweep-shard-000{k}-of-0009.csv"));
        assert!(f.is_file(), "{}", f.display());
    }
    let merge = std::fs::read_to_string(job.join("slurm/job-merge.sbatch")).unwrap();
    assert!(merge.contains("--shard 2/3"), "{merge}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_failing_array_fails_the_job() {
    let dir = temp_dir("slurm-backend-fail");
    let bin = fake_slurm(&dir);
    let slurm = sweep_app(&dir.join("data"), slurm_limits(&bin, "/bin/false")).await;
    let (_, v) = run_job(&slurm, &json!({"grid": grid_toml()})).await;
    assert_eq!(v["status"], "failed", "{v}");
    let e = v["error"].as_str().unwrap();
    assert!(e.contains("ended without a merged sweep"), "{e}");
}
