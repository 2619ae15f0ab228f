//! Sweeps one shard of a grid file and projects the whole grid's time.
//! `target/release/lmi-sweep-slice [GRID] [SHARDS] [THREADS] [OUT]`
//! (defaults: assets/grids/table-3-1.toml, 100 shards → shard 1/100, 2 threads).

use aerobat_lmi::{Grid, Shard, SweepOptions, run_sweep};
use aerobat_tools::cpu_time::{Clock, Stopwatch};
use std::path::PathBuf;
use std::time::Duration;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let grid_path = args
        .get(1)
        .map(PathBuf::from)
        .unwrap_or(root.join("assets/grids/table-3-1.toml"));
    let shards: u32 = args.get(2).map(|s| s.parse()).transpose()?.unwrap_or(100);
    let threads: usize = args.get(3).map(|s| s.parse()).transpose()?.unwrap_or(2);
    let out = args
        .get(4)
        .map(PathBuf::from)
        .unwrap_or(std::env::temp_dir().join("aerobat-sweep-slice.csv"));
    let _ = std::fs::remove_file(&out);
    let grid = Grid::from_path(&grid_path)?;
    let opts = SweepOptions {
        threads,
        shard: Shard {
            number: 1,
            count: shards,
        },
        progress_every: Duration::from_secs(2),
        ..SweepOptions::default()
    };
    let cpu = Stopwatch::start(Clock::Process);
    let s = run_sweep(&grid, &out, &opts, None, &mut |p| {
        eprintln!(
            "{}/{} points, {:.0}/s, ETA {:.0} s",
            p.done, p.total, p.rate_per_s, p.eta_s
        );
    })?;
    let solved = s.rows - s.counts.screened;
    println!(
        "grid {} points, slice shard 1/{shards}: {} points, {threads} threads",
        grid.len(),
        s.total
    );
    println!(
        "elapsed {:.2} s, {:.1} µs per point, {:.1} µs per SDP point (wall, all threads)",
        s.elapsed_s,
        s.elapsed_s / s.rows as f64 * 1e6,
        s.elapsed_s / solved.max(1) as f64 * 1e6
    );
    println!(
        "pre-screen pass rate {:.4}; counts {:?}",
        s.prescreen_pass_rate, s.counts
    );
    let cpu = cpu.elapsed().cpu_s;
    let scale = grid.len() as f64 / s.total as f64;
    println!(
        "projected full grid: wall {:.0} s as measured; CPU {:.0} s in all ({:.1} µs CPU per SDP point), i.e. {:.0} s on {threads} idle cores",
        s.elapsed_s * scale,
        cpu * scale,
        cpu / solved.max(1) as f64 * 1e6,
        cpu * scale / threads as f64
    );
    if let Some(b) = s.best {
        println!(
            "best in slice: index {} f0 {:?} k_i {:?} lambda {} gamma {} edges {:?}",
            b.row.index,
            b.row.f0,
            b.row.point.k_i,
            b.row.point.lambda_per_s,
            b.row.point.gamma_per_s,
            b.on_edge
        );
    }
    println!("output {}", out.display());
    Ok(())
}
