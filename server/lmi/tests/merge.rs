//! Sharded sweeps in one shared directory and their merge: byte for byte a
//! single-machine sweep; shards of other grids or runs, missing and
//! incomplete shards refused by name; typed Parquet hook columns.

#![allow(
    clippy::unwrap_used,
    reason = "test helpers outside #[test] fns: a panic there is a test failure"
)]

use aerobat_lmi::{
    GainPoint, Grid, PointHook, Shard, ShardManifest, SubproblemSolution, SweepOptions,
    merge_shards, merge_shards_of, read_parquet, run_sweep, shard_csv, write_manifest,
};
use parquet::basic::Type as PhysicalType;
use parquet::file::reader::{FileReader, SerializedFileReader};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

fn table_3_1_text() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/grids/table-3-1.toml");
    std::fs::read_to_string(path).unwrap()
}

/// A 108-point grid with the Table 3.1 settings (k_I = 6e-5 is screened).
fn small_grid_text() -> String {
    table_3_1_text()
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

fn small_grid() -> Grid {
    Grid::from_toml_str(&small_grid_text()).unwrap()
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir()
        .join(format!("aerobat-lmi-merge-{}", std::process::id()))
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn opts(threads: usize, shard: Shard) -> SweepOptions<'static> {
    SweepOptions {
        threads,
        shard,
        progress_every: Duration::ZERO,
        ..SweepOptions::default()
    }
}

/// The simulate hook's columns, deterministic: ρ_sim from f0, `crashed`
/// true on every third point, a failed flight (`error: …`) on every 7th.
struct SimLike;
impl PointHook for SimLike {
    fn columns(&self) -> Vec<String> {
        vec!["rho_sim_rad".into(), "crashed".into()]
    }
    fn evaluate(&self, index: u64, _p: &GainPoint, s: &SubproblemSolution) -> Vec<String> {
        match s.f0 {
            None => vec![String::new(), String::new()],
            Some(_) if index.is_multiple_of(7) => vec![String::new(), "error: plant".into()],
            Some(f) => vec![
                format!("{}", f / 3.0),
                format!("{}", index.is_multiple_of(3)),
            ],
        }
    }
}

fn columns() -> Vec<String> {
    let mut c: Vec<String> = aerobat_lmi::COLUMNS.iter().map(|c| c.to_string()).collect();
    c.extend(SimLike.columns());
    c
}

/// Runs shard `k/n` of `grid` into `dir` as `aerobat sweep --shard` does.
fn shard(grid: &Grid, d: &Path, k: u32, n: u32, run: serde_json::Value) {
    let s = Shard {
        number: k,
        count: n,
    };
    write_manifest(d, &ShardManifest::new(grid, s, columns(), run)).unwrap();
    let r = run_sweep(
        grid,
        &shard_csv(d, s),
        &opts(1, s),
        Some(&SimLike),
        &mut |_| {},
    )
    .unwrap();
    assert!(r.complete);
}

fn run() -> serde_json::Value {
    json!({"maneuver": "flip3-b1.json", "plant": "rotor"})
}

#[test]
fn merged_shards_are_byte_identical_to_a_single_machine_sweep() {
    let g = small_grid();
    let single = dir("single");
    shard(&g, &single, 1, 1, run());
    // three shards split over two directories (two nodes' scratch, say)
    let (a, b) = (dir("a"), dir("b"));
    shard(&g, &a, 1, 3, run());
    shard(&g, &b, 2, 3, run());
    shard(&g, &a, 3, 3, run());
    for f in [
        "sweep-shard-0001-of-0003.csv",
        "sweep-shard-0001-of-0003.parquet",
        "sweep-shard-0001-of-0003.json",
        "sweep-shard-0003-of-0003.csv",
    ] {
        assert!(a.join(f).is_file(), "{f} not written");
    }
    let out = dir("merged");
    let m = merge_shards(&[a.clone(), b.clone()], &out).unwrap();
    for f in ["sweep.csv", "sweep.parquet"] {
        let (x, y) = (
            std::fs::read(out.join(f)).unwrap(),
            std::fs::read(single.join(f)).unwrap(),
        );
        assert!(x == y, "merged {f} differs from the single-machine one");
    }
    assert_eq!(m.points, 108);
    assert_eq!(m.shards, 3);
    // the summary is the single-machine one's (counts, best, edges)
    let one = run_sweep(
        &g,
        &shard_csv(&single, Shard::ALL),
        &opts(1, Shard::ALL),
        Some(&SimLike),
        &mut |_| {},
    )
    .unwrap();
    assert_eq!(m.counts, one.counts);
    assert_eq!(m.best, one.best);
    assert_eq!(m.prescreen_pass_rate, one.prescreen_pass_rate);
    assert!(m.counts.screened > 0 && m.counts.optimal > 0);
    assert_eq!(m.assumptions.run, run());
    assert_eq!(m.assumptions.bounds, g.file.bounds);
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["points"], 108);
    assert!(summary["best"]["on_edge"].is_array());
}

/// The shards that split one shard `2/3` (tasks `2/6` and `5/6`) merge into
/// the files of a sweep of `2/3` alone; a shard outside it, or one of its
/// parts missing, is refused by name.
#[test]
fn the_parts_of_one_shard_merge_into_that_shard() {
    let g = small_grid();
    let within = Shard {
        number: 2,
        count: 3,
    };
    let alone = dir("alone");
    shard(&g, &alone, 2, 3, run());
    let parts = dir("parts");
    shard(&g, &parts, 2, 6, run());
    shard(&g, &parts, 5, 6, run());
    let out = dir("parts-merged");
    let m = merge_shards_of(std::slice::from_ref(&parts), &out, within).unwrap();
    assert_eq!(m.points, within.size(g.len()));
    for (merged, single) in [
        ("sweep.csv", "sweep-shard-0002-of-0003.csv"),
        ("sweep.parquet", "sweep-shard-0002-of-0003.parquet"),
    ] {
        let (x, y) = (
            std::fs::read(out.join(merged)).unwrap(),
            std::fs::read(alone.join(single)).unwrap(),
        );
        assert!(
            x == y,
            "merged {merged} differs from the sweep of 2/3 alone"
        );
    }
    // The whole grid is not what these shards hold.
    let e = merge_shards(std::slice::from_ref(&parts), &dir("not-all")).unwrap_err();
    assert!(e.to_string().contains("1/6"), "{e}");
    // A shard that is not a part of 2/3.
    shard(&g, &parts, 3, 6, run());
    let e = merge_shards_of(std::slice::from_ref(&parts), &dir("outside"), within).unwrap_err();
    assert!(
        e.to_string()
            .contains("shard 3/6 is not a part of shard 2/3"),
        "{e}"
    );
    // A part missing.
    let only = dir("only-one");
    shard(&g, &only, 2, 6, run());
    let e = merge_shards_of(&[only], &dir("missing-part"), within).unwrap_err();
    assert!(e.to_string().contains("missing shards: 5/6"), "{e}");
}

#[test]
fn missing_duplicated_and_incomplete_shards_are_refused_by_name() {
    let g = small_grid();
    let d = dir("missing");
    shard(&g, &d, 1, 4, run());
    shard(&g, &d, 3, 4, run());
    let e = merge_shards(std::slice::from_ref(&d), &dir("missing-out"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing shards"), "{e}");
    assert!(e.contains("2/4 (sweep-shard-0002-of-0004.csv)"), "{e}");
    assert!(e.contains("4/4 (sweep-shard-0004-of-0004.csv)"), "{e}");
    assert!(!e.contains("1/4"), "{e}");
    // shard 2 cancelled part-way, shard 4 with a torn last line
    let cancel = AtomicBool::new(false);
    let s2 = Shard {
        number: 2,
        count: 4,
    };
    write_manifest(&d, &ShardManifest::new(&g, s2, columns(), run())).unwrap();
    let o = SweepOptions {
        cancel: Some(&cancel),
        ..opts(1, s2)
    };
    let r = run_sweep(&g, &shard_csv(&d, s2), &o, Some(&SimLike), &mut |p| {
        if p.done >= 5 {
            cancel.store(true, Ordering::Relaxed);
        }
    })
    .unwrap();
    assert!(!r.complete);
    shard(&g, &d, 4, 4, run());
    let s4 = shard_csv(
        &d,
        Shard {
            number: 4,
            count: 4,
        },
    );
    let mut text = std::fs::read(&s4).unwrap();
    text.truncate(text.len() - 10);
    std::fs::write(&s4, text).unwrap();
    let e = merge_shards(std::slice::from_ref(&d), &dir("incomplete-out"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("incomplete shards"), "{e}");
    assert!(e.contains("sweep-shard-0002-of-0004.csv"), "{e}");
    assert!(
        e.contains("sweep-shard-0004-of-0004.csv (26 of 27 rows, torn last line)"),
        "{e}"
    );
    assert!(!e.contains("0001-of-0004"), "{e}");
    // both resume (the rerun task) and the merge then succeeds
    shard(&g, &d, 2, 4, run());
    shard(&g, &d, 4, 4, run());
    merge_shards(std::slice::from_ref(&d), &dir("resumed-out")).unwrap();
    // the same shard in two directories
    let other = dir("duplicate");
    shard(&g, &other, 3, 4, run());
    let e = merge_shards(&[d.clone(), other], &dir("dup-out"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("shard 3/4 is there twice"), "{e}");
    // a directory with no shard
    let e = merge_shards(&[dir("empty")], &dir("empty-out"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("holds no sweep shard"), "{e}");
}

#[test]
fn shards_of_other_grids_or_maneuvers_are_refused() {
    let g = small_grid();
    let other = Grid::from_toml_str(&small_grid_text().replace("b_s = 10.0", "b_s = 9.0")).unwrap();
    let d = dir("grids");
    shard(&g, &d, 1, 2, run());
    shard(&other, &d, 2, 2, run());
    let e = merge_shards(std::slice::from_ref(&d), &dir("grids-out"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("different sweeps: grid"), "{e}");
    assert!(e.contains("sweep-shard-0002-of-0002.json"), "{e}");
    let d = dir("maneuvers");
    shard(&g, &d, 1, 2, run());
    shard(
        &g,
        &d,
        2,
        2,
        json!({"maneuver": "cobra.json", "plant": "rotor"}),
    );
    let e = merge_shards(std::slice::from_ref(&d), &dir("maneuvers-out"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("maneuver"), "{e}");
    assert!(e.contains("cobra.json"), "{e}");
    let d = dir("counts");
    shard(&g, &d, 1, 2, run());
    shard(&g, &d, 2, 3, run());
    let e = merge_shards(std::slice::from_ref(&d), &dir("counts-out"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("shard count 2 vs 3"), "{e}");
    // a resume with another maneuver into the same directory is refused
    let e = write_manifest(
        &d,
        &ShardManifest::new(
            &g,
            Shard {
                number: 1,
                count: 2,
            },
            columns(),
            json!({"maneuver": "cobra.json"}),
        ),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("another sweep"), "{e}");
}

#[test]
fn parquet_types_rho_sim_as_double_and_crashed_as_boolean() {
    let g = small_grid();
    let d = dir("typed");
    shard(&g, &d, 1, 1, run());
    let pq = d.join("sweep.parquet");
    let reader = SerializedFileReader::new(std::fs::File::open(&pq).unwrap()).unwrap();
    let schema = reader.metadata().file_metadata().schema_descr();
    let ty = |name: &str| {
        schema
            .columns()
            .iter()
            .find(|c| c.name() == name)
            .map(|c| c.physical_type())
            .unwrap()
    };
    assert_eq!(ty("rho_sim_rad"), PhysicalType::DOUBLE);
    assert_eq!(ty("crashed"), PhysicalType::BOOLEAN);
    assert_eq!(ty("status"), PhysicalType::BYTE_ARRAY);
    // read back as the CSV writes them; a failed flight's text is null
    let (_, _, rows) = read_parquet(&pq).unwrap();
    let (_, _, csv) = aerobat_lmi::read_sweep(&d.join("sweep.csv")).unwrap();
    assert_eq!(rows.len(), csv.len());
    let mut seen = [false; 3];
    for (p, c) in rows.iter().zip(&csv) {
        assert_eq!(p.extra[0], c.extra[0]);
        if c.extra[1].starts_with("error:") {
            assert_eq!(p.extra[1], "");
            seen[2] = true;
        } else {
            assert_eq!(p.extra[1], c.extra[1]);
            seen[usize::from(c.extra[1] == "true")] = true;
        }
    }
    assert_eq!(seen, [true; 3], "false, true and a failed flight all seen");
}

#[test]
fn the_partial_rows_of_unfinished_shards_join_sorted() {
    let g = small_grid();
    let d = dir("partial");
    shard(&g, &d, 1, 3, run());
    shard(&g, &d, 3, 3, run());
    // a shard of another grid in the same directory is left out
    let other = Grid::from_toml_str(&small_grid_text().replace("b_s = 10.0", "b_s = 9.0")).unwrap();
    shard(&other, &d, 2, 3, run());
    let out = d.join("joined.csv");
    let n = aerobat_lmi::join_partial(&g, Shard::ALL, &d, &columns(), &out).unwrap();
    assert_eq!(n, 72);
    let (header, cols, rows) = aerobat_lmi::read_sweep(&out).unwrap();
    assert!(header.contains("shard=1/1"), "{header}");
    assert_eq!(cols, columns());
    assert_eq!(rows.len(), 72);
    assert!(rows.windows(2).all(|w| w[0].index < w[1].index));
    assert!(rows.iter().all(|r| r.index % 3 != 1));
}
