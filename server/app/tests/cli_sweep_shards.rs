//! `aerobat sweep --shard auto`, `aerobat sweep merge` and `aerobat sweep
//! slurm --emit` on the command line: shards from a Slurm array's or a
//! Kubernetes Indexed Job's environment, merged byte for byte into the
//! single-machine sweep; bad environments and missing shards refused with
//! exit code 2, the variable or the shard named.
#![allow(clippy::unwrap_used)] // test helpers may unwrap

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SCHEDULER_VARS: [&str; 6] = [
    "SLURM_ARRAY_TASK_ID",
    "SLURM_ARRAY_TASK_MIN",
    "SLURM_ARRAY_TASK_MAX",
    "SLURM_ARRAY_TASK_COUNT",
    "JOB_COMPLETION_INDEX",
    "AEROBAT_SHARD_COUNT",
];

fn aerobat() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_aerobat"));
    c.current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    for v in SCHEDULER_VARS {
        c.env_remove(v);
    }
    c
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir()
        .join(format!("aerobat-cli-shards-{}", std::process::id()))
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A 16-point grid with the Table 3.1 settings (k_I = 6e-5 is screened).
fn grid(d: &Path) -> PathBuf {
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
        "lambda_per_s = { values = [150.0, 300.0] }",
    )
    .replace(
        "gamma_per_s = { start = 110.0, stop = 230.0, step = 10.0 }",
        "gamma_per_s = { values = [220.0] }",
    );
    let p = d.join("grid.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn sweep(grid: &Path, out: &Path, extra: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = aerobat();
    c.args(["sweep", "--grid"])
        .arg(grid)
        .args([
            "--maneuver",
            "assets/presets/flip3-b1.json",
            "--simulate",
            "--threads",
            "1",
            "--out",
        ])
        .arg(out)
        .args(extra);
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().unwrap()
}

fn ok(o: &Output) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn refused(o: &Output, says: &[&str]) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for s in says {
        assert!(err.contains(s), "{s:?} missing from {err}");
    }
}

fn merge(dirs: &[&Path], out: &Path) -> Output {
    aerobat()
        .args(["sweep", "merge"])
        .args(dirs)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn slurm_array_shards_merge_into_the_single_machine_sweep() {
    let d = dir("slurm");
    let g = grid(&d);
    let single = d.join("single");
    ok(&sweep(&g, &single, &[], &[]));
    assert!(single.join("sweep.csv").is_file() && single.join("sweep.json").is_file());
    let shards = d.join("shards");
    for id in ["1", "2", "3", "4"] {
        // --array=1-4
        ok(&sweep(
            &g,
            &shards,
            &["--shard", "auto"],
            &[
                ("SLURM_ARRAY_TASK_ID", id),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_MAX", "4"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ],
        ));
        let f = format!("sweep-shard-000{id}-of-0004.csv");
        assert!(shards.join(&f).is_file(), "{f}");
    }
    assert!(!shards.join("sweep.csv").exists());
    let out = d.join("merged");
    let o = merge(&[&shards], &out);
    ok(&o);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["points"], 16);
    assert_eq!(v["assumptions"]["run"]["plant"], "rotor");
    for f in ["sweep.csv", "sweep.parquet"] {
        assert!(
            std::fs::read(out.join(f)).unwrap() == std::fs::read(single.join(f)).unwrap(),
            "merged {f} differs from the single-machine one"
        );
    }
    // a task's ID outside the array, or a missing count: refused by name
    refused(
        &sweep(
            &g,
            &shards,
            &["--shard", "auto"],
            &[
                ("SLURM_ARRAY_TASK_ID", "4"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ],
        ),
        &["SLURM_ARRAY_TASK_ID", "allowed: 0 to 3"],
    );
    refused(
        &sweep(&g, &shards, &["--shard", "auto"], &[]),
        &["SLURM_ARRAY_TASK_ID", "JOB_COMPLETION_INDEX"],
    );
    // another plant into the same directory is another sweep
    let mut c = aerobat();
    let o = c
        .args(["sweep", "--grid"])
        .arg(&g)
        .args(["--maneuver", "assets/presets/flip3-b1.json", "--simulate"])
        .args(["--plant", "ideal", "--out"])
        .arg(&single)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("another sweep"));
}

#[test]
fn indexed_job_shards_and_missing_shards() {
    let d = dir("k8s");
    let g = grid(&d);
    let shards = d.join("shards");
    for i in ["0", "2"] {
        ok(&sweep(
            &g,
            &shards,
            &["--shard", "auto", "--shard-count", "3"],
            &[("JOB_COMPLETION_INDEX", i)],
        ));
    }
    assert!(shards.join("sweep-shard-0003-of-0003.csv").is_file());
    let o = merge(&[&shards], &d.join("merged"));
    refused(
        &o,
        &["missing shards", "2/3 (sweep-shard-0002-of-0003.csv)"],
    );
    refused(
        &sweep(
            &g,
            &shards,
            &["--shard", "auto"],
            &[("JOB_COMPLETION_INDEX", "1")],
        ),
        &["JOB_COMPLETION_INDEX", "--shard-count"],
    );
    ok(&sweep(
        &g,
        &shards,
        &["--shard", "auto"],
        &[("JOB_COMPLETION_INDEX", "1"), ("AEROBAT_SHARD_COUNT", "3")],
    ));
    ok(&merge(&[&shards], &d.join("merged")));
}

#[test]
fn sweep_slurm_emits_an_array_and_a_merge_job() {
    let d = dir("emit");
    let g = grid(&d);
    let script = d.join("job.sbatch");
    let o = aerobat()
        .args(["sweep", "slurm", "--grid"])
        .arg(&g)
        .args(["--maneuver", "assets/presets/flip3-b1.json", "--simulate"])
        .args([
            "--shards",
            "4",
            "--partition",
            "short",
            "--time",
            "00:30:00",
        ])
        .args(["--cpus-per-task", "2", "--out"])
        .arg(d.join("run"))
        .arg("--emit")
        .arg(&script)
        .output()
        .unwrap();
    ok(&o);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("sbatch --dependency=afterok:$jid"), "{text}");
    let s = std::fs::read_to_string(&script).unwrap();
    for want in [
        "#SBATCH --array=0-3",
        "#SBATCH --partition=short",
        "#SBATCH --time=00:30:00",
        "#SBATCH --cpus-per-task=2",
        "--shard auto --shard-count 4",
        "--simulate --plant rotor",
    ] {
        assert!(s.contains(want), "{want:?} missing from\n{s}");
    }
    let m = std::fs::read_to_string(d.join("job-merge.sbatch")).unwrap();
    assert!(m.contains("sweep merge") && m.contains("merged"), "{m}");
    // neither --emit nor --submit, or no shards: refused
    let o = aerobat()
        .args(["sweep", "slurm", "--grid"])
        .arg(&g)
        .args(["--maneuver", "assets/presets/flip3-b1.json"])
        .args(["--shards", "0", "--out"])
        .arg(d.join("run"))
        .output()
        .unwrap();
    refused(&o, &["--shards", "allowed: 1 to 100000"]);
    let o = aerobat()
        .args(["sweep", "slurm", "--grid"])
        .arg(&g)
        .args(["--maneuver", "assets/presets/flip3-b1.json"])
        .args(["--shards", "2", "--out"])
        .arg(d.join("run"))
        .output()
        .unwrap();
    refused(&o, &["--emit", "--submit"]);
}
