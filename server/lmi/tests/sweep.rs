//! Grid files and the sweep engine: Table 3.1, validation, determinism,
//! resume after a kill, shards, hooks.

#![allow(
    clippy::unwrap_used,
    reason = "test helpers outside #[test] fns: a panic there is a test failure"
)]

use aerobat_lmi::{
    GainPoint, Grid, LmiError, PointHook, PointStatus, Shard, SubproblemSolution, SweepOptions,
    read_sweep, run_sweep,
};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

fn table_3_1_text() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/grids/table-3-1.toml");
    std::fs::read_to_string(path).unwrap()
}

/// A 108-point grid with the Table 3.1 settings (k_I = 6e-5 is screened by
/// the torque guard).
fn small_grid() -> Grid {
    let text = table_3_1_text()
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
        );
    Grid::from_toml_str(&text).unwrap()
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("aerobat-lmi-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    let _ = std::fs::remove_file(&p);
    p
}

fn opts(threads: usize) -> SweepOptions<'static> {
    SweepOptions {
        threads,
        progress_every: Duration::ZERO,
        ..SweepOptions::default()
    }
}

fn reference(grid: &Grid, name: &str) -> String {
    let out = tmp(&format!("reference-{name}.csv"));
    let s = run_sweep(grid, &out, &opts(2), None, &mut |_| {}).unwrap();
    assert!(s.complete);
    std::fs::read_to_string(out).unwrap()
}

#[test]
fn table_3_1_has_980837_points() {
    let g = Grid::from_toml_str(&table_3_1_text()).unwrap();
    assert_eq!(g.len(), 980_837);
    assert_eq!(g.k_i.len(), 19);
    assert_eq!(g.lambda.len(), 11);
    assert_eq!(g.gamma.len(), 13);
    assert_eq!(g.k_i[0], 8e-6);
    assert_eq!(g.k_i[18], 8e-5);
    assert!((g.k_i[9] - 4.4e-5).abs() < 1e-18);
    assert_eq!((g.lambda[0], g.lambda[10]), (30.0, 330.0));
    assert_eq!((g.gamma[0], g.gamma[12]), (110.0, 230.0));
    // index layout: γ fastest, k_I,1 slowest
    let last = g.point(g.len() - 1);
    assert_eq!(last.k_i, [8e-5; 3]);
    assert_eq!((last.lambda_per_s, last.gamma_per_s), (330.0, 230.0));
    let p = g.point(13);
    assert_eq!((p.lambda_per_s, p.gamma_per_s), (60.0, 110.0));
    assert!(g.edges(0).contains(&"gamma_per_s=min".to_string()));
    assert_eq!(g.edges(g.len() - 1).len(), 5);
}

#[test]
fn bad_grid_values_are_rejected_naming_the_field() {
    let text = table_3_1_text();
    let cases = [
        ("step = 30.0 }", "step = -30.0 }", "grid.lambda_per_s"),
        ("stop = 230.0", "stop = 235.0", "grid.gamma_per_s"),
        ("start = 8e-6", "start = -8e-6", "grid.k_i"),
        ("b_s = 10.0", "b_s = 0.5", "subproblem.b_s"),
        ("gamma0_s = 0.01", "gamma0_s = 0.0", "subproblem.gamma0_s"),
        ("horizon_s = 0.8378", "horizon_s = -1.0", "bounds.horizon_s"),
        (
            "flip_axis = [1.0, 0.0, 0.0]",
            "flip_axis = [0.0, 0.0, 0.0]",
            "plant.flip_axis",
        ),
    ];
    for (from, to, field) in cases {
        assert!(text.contains(from), "{from}");
        let e = Grid::from_toml_str(&text.replacen(from, to, 1)).unwrap_err();
        match &e {
            LmiError::BadInput { field: f, reason } => {
                assert_eq!(*f, field, "{to}: {reason}");
                assert!(!reason.is_empty());
            }
            other => panic!("{to}: {other}"),
        }
    }
    // unknown keys are errors, not silently ignored
    let e = Grid::from_toml_str(&text.replace("b_s = 10.0", "b_s = 10.0\nbs = 3.0")).unwrap_err();
    assert!(e.to_string().contains("bs"), "{e}");
}

#[test]
fn output_is_deterministic_across_thread_counts() {
    let g = small_grid();
    let a = reference(&g, "det");
    let out = tmp("one-thread.csv");
    let s = run_sweep(&g, &out, &opts(1), None, &mut |_| {}).unwrap();
    let b = std::fs::read_to_string(&out).unwrap();
    assert_eq!(a, b);
    assert_eq!(s.rows, 108);
    assert!(
        s.counts.screened > 0 && s.counts.optimal > 0,
        "{:?}",
        s.counts
    );
    assert!(s.prescreen_pass_rate > 0.0 && s.prescreen_pass_rate < 1.0);
    let best = s.best.unwrap();
    assert_eq!(best.row.status, PointStatus::Optimal);
    // rows are sorted, one per index
    let (_, _, rows) = read_sweep(&out).unwrap();
    let idx: Vec<u64> = rows.iter().map(|r| r.index).collect();
    assert_eq!(idx, (0..108).collect::<Vec<_>>());
}

#[test]
fn resume_after_a_torn_write_loses_and_duplicates_nothing() {
    let g = small_grid();
    let want = reference(&g, "torn");
    let lines: Vec<&str> = want.split_inclusive('\n').collect();
    // cut points: inside the header, after the header, mid-row, just after a row
    let mut cuts = vec![10, lines[0].len() + lines[1].len()];
    let upto = |n: usize| lines[..n].iter().map(|l| l.len()).sum::<usize>();
    cuts.push(upto(2 + 17) + lines[2 + 17].len() / 2);
    cuts.push(upto(2 + 60));
    cuts.push(upto(lines.len() - 1) + 3);
    for cut in cuts {
        let out = tmp(&format!("cut-{cut}.csv"));
        std::fs::write(&out, &want.as_bytes()[..cut]).unwrap();
        let s = run_sweep(&g, &out, &opts(2), None, &mut |_| {}).unwrap();
        let got = std::fs::read_to_string(&out).unwrap();
        assert_eq!(got, want, "cut at byte {cut}");
        assert_eq!(s.resumed + s.computed, 108, "cut at byte {cut}");
    }
}

#[test]
fn cancelled_then_killed_mid_line_sweep_resumes_exactly() {
    let g = small_grid();
    let want = reference(&g, "cancel");
    let out = tmp("cancelled.csv");
    let cancel = AtomicBool::new(false);
    let o = SweepOptions {
        cancel: Some(&cancel),
        ..opts(2)
    };
    let s = run_sweep(&g, &out, &o, None, &mut |p| {
        if p.done >= 40 {
            cancel.store(true, Ordering::Relaxed);
        }
    })
    .unwrap();
    assert!(!s.complete);
    assert!(s.rows >= 40 && s.rows < 108, "{}", s.rows);
    // a kill in the middle of writing the next row
    let mut text = std::fs::read_to_string(&out).unwrap();
    text.push_str("77,1.2e-5,2.4e-");
    std::fs::write(&out, text).unwrap();
    let mut last = None;
    let s2 = run_sweep(&g, &out, &opts(2), None, &mut |p| last = Some(*p)).unwrap();
    assert_eq!(s2.resumed, s.rows);
    assert_eq!(s2.resumed + s2.computed, 108);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), want);
    let p = last.unwrap();
    assert_eq!((p.done, p.total), (108, 108));
    // a finished sweep run again computes nothing and changes nothing
    let s3 = run_sweep(&g, &out, &opts(2), None, &mut |_| {}).unwrap();
    assert_eq!(s3.computed, 0);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), want);
}

#[test]
fn shards_partition_the_grid() {
    let g = small_grid();
    let want = reference(&g, "shards");
    let want_rows: Vec<&str> = want.lines().skip(2).collect();
    let mut got: Vec<String> = Vec::new();
    for i in 1..=3 {
        let shard = Shard::parse(&format!("{i}/3")).unwrap();
        let out = tmp(&format!("shard-{i}.csv"));
        let s = run_sweep(
            &g,
            &out,
            &SweepOptions { shard, ..opts(2) },
            None,
            &mut |_| {},
        )
        .unwrap();
        assert_eq!(s.total, 36);
        got.extend(
            std::fs::read_to_string(&out)
                .unwrap()
                .lines()
                .skip(2)
                .map(str::to_string),
        );
    }
    got.sort_by_key(|l| l.split(',').next().unwrap().parse::<u64>().unwrap());
    assert_eq!(got, want_rows);
    assert!(Shard::parse("0/3").is_err());
    assert!(Shard::parse("4/3").is_err());
    assert!(Shard::parse("x").is_err());
}

struct RhoSim;
impl PointHook for RhoSim {
    fn columns(&self) -> Vec<String> {
        vec!["rho_sim_rad".into()]
    }
    fn evaluate(&self, index: u64, _p: &GainPoint, s: &SubproblemSolution) -> Vec<String> {
        match s.f0 {
            Some(f) => vec![format!("{}", f * 0.5 + index as f64)],
            None => vec![String::new()],
        }
    }
}

#[test]
fn hook_adds_a_column_and_other_grids_are_refused() {
    let g = small_grid();
    let out = tmp("hook.csv");
    run_sweep(&g, &out, &opts(2), Some(&RhoSim), &mut |_| {}).unwrap();
    let (_, cols, rows) = read_sweep(&out).unwrap();
    assert_eq!(cols.last().map(String::as_str), Some("rho_sim_rad"));
    let r = rows
        .iter()
        .find(|r| r.status == PointStatus::Optimal)
        .unwrap();
    assert_eq!(
        r.extra[0],
        format!("{}", r.f0.unwrap() * 0.5 + r.index as f64)
    );
    // the same file without the hook, or for another grid, is refused
    assert!(matches!(
        run_sweep(&g, &out, &opts(2), None, &mut |_| {}),
        Err(LmiError::ResumeMismatch { .. })
    ));
    let other = Grid::from_toml_str(&table_3_1_text()).unwrap();
    assert!(matches!(
        run_sweep(&other, &out, &opts(2), Some(&RhoSim), &mut |_| {}),
        Err(LmiError::ResumeMismatch { .. })
    ));
}

/// Deterministic hook that makes each point take a few milliseconds, so a
/// sweep lasts long enough to be killed part-way.
struct Slow;
impl PointHook for Slow {
    fn columns(&self) -> Vec<String> {
        vec!["slow".into()]
    }
    fn evaluate(&self, index: u64, _p: &GainPoint, _s: &SubproblemSolution) -> Vec<String> {
        std::thread::sleep(Duration::from_millis(15));
        vec![format!("{}", index * 7)]
    }
}

/// Runs only as the child of `sigkill_mid_sweep_then_resume`.
#[test]
fn child_sweep_for_kill_test() {
    let Ok(out) = std::env::var("AEROBAT_LMI_KILL_CHILD_OUT") else {
        return;
    };
    let g = small_grid();
    let _ = run_sweep(&g, Path::new(&out), &opts(2), Some(&Slow), &mut |_| {});
}

/// A real SIGKILL in the middle of a sweep (the child process is this test
/// binary running `child_sweep_for_kill_test`), then a resume: the result
/// is byte-identical to an uninterrupted sweep.
#[test]
fn sigkill_mid_sweep_then_resume() {
    if std::env::var("AEROBAT_LMI_KILL_CHILD_OUT").is_ok() {
        return;
    }
    let g = small_grid();
    let want_path = tmp("kill-reference.csv");
    run_sweep(&g, &want_path, &opts(2), Some(&Slow), &mut |_| {}).unwrap();
    let want = std::fs::read_to_string(&want_path).unwrap();
    let out = tmp("killed.csv");
    let mut child = std::process::Command::new(std::env::current_exe().unwrap())
        .args(["--exact", "child_sweep_for_kill_test", "--test-threads=1"])
        .env("AEROBAT_LMI_KILL_CHILD_OUT", &out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    loop {
        let rows = std::fs::read_to_string(&out)
            .map(|t| t.lines().count())
            .unwrap_or(0);
        if rows >= 2 + 30 || t0.elapsed() > Duration::from_secs(30) {
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap(); // SIGKILL on Unix
    child.wait().unwrap();
    let partial = std::fs::read_to_string(&out).unwrap();
    let n_partial = partial.lines().count().saturating_sub(2);
    assert!(
        (30..108).contains(&n_partial),
        "killed too late or too early: {n_partial} rows"
    );
    let s = run_sweep(&g, &out, &opts(2), Some(&Slow), &mut |_| {}).unwrap();
    assert!(s.complete);
    assert_eq!(s.resumed + s.computed, 108);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), want);
}

#[test]
fn table_3_1_torque_bound_matches_the_vehicle() {
    let g = Grid::from_toml_str(&table_3_1_text()).unwrap();
    let v = g.file.vehicle.unwrap();
    let tau = v.roll_pitch_torque_max_n_m();
    assert!((tau - 5.144e-3).abs() < 1e-6, "{tau}");
    for t in g.file.subproblem.tau_max_n_m {
        assert!((t - tau).abs() <= 1e-3 * tau, "{t} vs {tau}");
    }
    assert_eq!(g.file.subproblem.omega_max_hi_rad_s, 30.0);
    assert!(g.file.subproblem.omega_max_hi_rad_s < 2000f64.to_radians());
}

/// A hook that panics on some points: the sweep goes on, those rows get
/// empty hook columns.
struct Flaky;
impl PointHook for Flaky {
    fn columns(&self) -> Vec<String> {
        vec!["flaky".into()]
    }
    fn evaluate(&self, index: u64, _p: &GainPoint, _s: &SubproblemSolution) -> Vec<String> {
        assert!(!index.is_multiple_of(5), "hook failure on purpose");
        vec!["ok".into()]
    }
}

#[test]
fn a_panicking_hook_does_not_end_the_sweep() {
    let g = small_grid();
    let out = tmp("flaky.csv");
    let s = run_sweep(&g, &out, &opts(2), Some(&Flaky), &mut |_| {}).unwrap();
    assert!(s.complete);
    let (_, _, rows) = read_sweep(&out).unwrap();
    assert_eq!(rows.len(), 108);
    for r in rows {
        let want = if r.index.is_multiple_of(5) { "" } else { "ok" };
        assert_eq!(r.extra[0], want, "row {}", r.index);
    }
}

/// A hook whose text has commas and newlines (cleaned in both files) and an
/// empty value on some rows.
struct Texty;
impl PointHook for Texty {
    fn columns(&self) -> Vec<String> {
        vec!["note".into(), "rho_sim_rad".into()]
    }
    fn evaluate(&self, index: u64, _p: &GainPoint, s: &SubproblemSolution) -> Vec<String> {
        let rho = s.f0.map(|f| format!("{}", f / 3.0)).unwrap_or_default();
        vec![format!("a,b\nc{index}"), rho]
    }
}

#[test]
fn parquet_copy_matches_the_csv_rows_exactly() {
    let g = small_grid();
    let out = tmp("parquet.csv");
    let pq = aerobat_lmi::parquet_path(&out);
    let _ = std::fs::remove_file(&pq);
    let s = run_sweep(&g, &out, &opts(2), Some(&Texty), &mut |_| {}).unwrap();
    assert!(s.complete);
    assert_eq!(s.parquet_path.as_deref(), Some(pq.as_path()));
    let (h_csv, c_csv, r_csv) = read_sweep(&out).unwrap();
    let (h_pq, c_pq, r_pq) = aerobat_lmi::read_parquet(&pq).unwrap();
    assert_eq!(r_csv.len(), 108);
    assert_eq!(h_pq, h_csv);
    assert_eq!(c_pq, c_csv);
    // every field of every row, f64s bit for bit, nulls where the CSV is empty
    assert_eq!(r_pq, r_csv);
    assert!(r_pq.iter().any(|r| r.rho1.is_none()) && r_pq.iter().any(|r| r.rho1.is_some()));
    assert!(r_pq.iter().all(|r| !r.extra[0].contains(',')));
    // the CSV rows are the Parquet rows written as CSV, byte for byte
    let text = std::fs::read_to_string(&out).unwrap();
    let body: Vec<&str> = text.lines().skip(2).collect();
    let again: Vec<String> = r_pq.iter().map(|r| r.to_csv()).collect();
    assert_eq!(body, again);
    // a corrupted value would be seen
    let mut bad = r_csv.clone();
    bad[5].point.gamma_per_s = f64::from_bits(bad[5].point.gamma_per_s.to_bits() + 1);
    assert_ne!(r_pq, bad);
}

#[test]
fn parquet_is_written_by_the_resume_that_completes_a_cancelled_sweep() {
    let g = small_grid();
    let out = tmp("parquet-resume.csv");
    let pq = aerobat_lmi::parquet_path(&out);
    let _ = std::fs::remove_file(&pq);
    let cancel = AtomicBool::new(false);
    let o = SweepOptions {
        cancel: Some(&cancel),
        ..opts(2)
    };
    let s = run_sweep(&g, &out, &o, None, &mut |p| {
        if p.done >= 30 {
            cancel.store(true, Ordering::Relaxed);
        }
    })
    .unwrap();
    assert!(!s.complete && s.parquet_path.is_none());
    assert!(!pq.exists(), "no Parquet file for an incomplete sweep");
    // a partial CSV converts too (what the server offers for a cancelled job)
    let partial = tmp("parquet-partial.parquet");
    let n = aerobat_lmi::csv_to_parquet(&out, &partial).unwrap();
    assert_eq!(n, s.rows);
    assert_eq!(
        aerobat_lmi::read_parquet(&partial).unwrap().2,
        read_sweep(&out).unwrap().2
    );
    let s2 = run_sweep(&g, &out, &opts(2), None, &mut |_| {}).unwrap();
    assert!(s2.complete);
    let (_, _, rows) = aerobat_lmi::read_parquet(&pq).unwrap();
    assert_eq!(rows, read_sweep(&out).unwrap().2);
    assert_eq!(rows.len(), 108);
    assert!(rows.windows(2).all(|w| w[0].index < w[1].index));
    assert!(!pq.with_extension("parquet.tmp").exists());
}

#[test]
fn a_file_that_is_not_a_sweep_parquet_is_refused() {
    let p = tmp("garbage.parquet");
    std::fs::write(&p, b"PAR1 not really").unwrap();
    assert!(aerobat_lmi::read_parquet(&p).is_err());
}

/// Every fixed column name carries its unit (or `_ratio`), but for the
/// three that are no quantities.
#[test]
fn every_quantity_column_names_its_unit() {
    const UNITS: [&str; 7] = [
        "_kg_m2",
        "_kg_m2_s",
        "_n_m_s_rad",
        "_per_s",
        "_rad_s",
        "_rad",
        "_ratio",
    ];
    for c in aerobat_lmi::COLUMNS {
        if ["index", "status", "detail"].contains(&c) {
            continue;
        }
        assert!(UNITS.iter().any(|u| c.ends_with(u)), "{c} names no unit");
    }
}

/// A file written with the column names of before the units (a sweep
/// cancelled then resumed by a newer binary) is read and resumed: the
/// completed file is the uninterrupted one, with the new names.
#[test]
fn a_sweep_file_with_the_legacy_column_names_resumes() {
    let g = small_grid();
    let want = reference(&g, "legacy");
    let out = tmp("legacy.csv");
    let cancel = AtomicBool::new(false);
    let o = SweepOptions {
        cancel: Some(&cancel),
        ..opts(2)
    };
    let s = run_sweep(&g, &out, &o, None, &mut |p| {
        if p.done >= 20 {
            cancel.store(true, Ordering::Relaxed);
        }
    })
    .unwrap();
    assert!(!s.complete);
    let text = std::fs::read_to_string(&out).unwrap();
    let new_cols = aerobat_lmi::COLUMNS.join(",");
    let old_cols = aerobat_lmi::LEGACY_COLUMNS.join(",");
    assert!(text.contains(&new_cols));
    std::fs::write(&out, text.replacen(&new_cols, &old_cols, 1)).unwrap();
    let (_, cols, rows) = read_sweep(&out).unwrap();
    assert_eq!(cols, aerobat_lmi::COLUMNS);
    assert_eq!(rows.len() as u64, s.rows);
    let s2 = run_sweep(&g, &out, &opts(2), None, &mut |_| {}).unwrap();
    assert!(s2.complete);
    assert_eq!(s2.resumed, s.rows);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), want);
    // other column names are still refused
    let text = std::fs::read_to_string(&out).unwrap();
    std::fs::write(&out, text.replacen("rho1_kg_m2", "rho_one", 1)).unwrap();
    assert!(matches!(
        run_sweep(&g, &out, &opts(2), None, &mut |_| {}),
        Err(LmiError::ResumeMismatch { .. })
    ));
}

/// The sweep's component split (the default) against one SDP per point on
/// the small grid: the same statuses and counts, the same `f0` within the
/// solver's tolerance, and the split is deterministic across thread counts.
#[test]
fn split_sweep_matches_one_sdp_per_point() {
    let g = small_grid();
    let run = |split: bool, threads: usize, name: &str| {
        let out = tmp(name);
        let o = SweepOptions {
            split,
            ..opts(threads)
        };
        let s = run_sweep(&g, &out, &o, None, &mut |_| {}).unwrap();
        assert!(s.complete);
        (s, read_sweep(&out).unwrap().2)
    };
    let (s_own, own) = run(false, 2, "own.csv");
    let (s_split, split) = run(true, 2, "split.csv");
    let (_, split1) = run(true, 1, "split1.csv");
    assert_eq!(split, split1, "split sweep depends on the thread count");
    assert_eq!(s_own.counts, s_split.counts);
    assert!(s_own.counts.optimal > 10, "{:?}", s_own.counts);
    for (a, b) in own.iter().zip(&split) {
        assert_eq!((a.index, a.status), (b.index, b.status));
        if let (Some(x), Some(y)) = (a.f0, b.f0) {
            assert!((x - y).abs() <= 1e-6 * x, "point {}: {x} vs {y}", a.index);
        }
    }
}
