//! `aerobat sweep --grid assets/grids/table-3-1.toml --maneuver <preset> --out DIR
//! [--shard i/n | --shard auto [--shard-count N]] [--simulate] [--plant rotor]`:
//! the Chapter 3 optimizer over a grid (aerobat-lmi), streamed to
//! `DIR/sweep.csv` (the whole grid) or `DIR/sweep-shard-IIII-of-NNNN.csv`
//! (one shard, [`aerobat_lmi::shard_stem`]), resumable after a kill. With
//! `--simulate` every solution is also flown on the chosen plant and its
//! ρ_sim (a simulation) is written next to ρ_bound (a bound), as the seed's
//! Figs. 3.1–3.2. `--shard auto` reads the shard from a Slurm job array's or
//! a Kubernetes Indexed Job's environment ([`aerobat_lmi::shard_from_env`]).
//!
//! - `aerobat sweep merge DIR… --out OUT`: the shards of one sweep merged
//!   into `OUT/sweep.csv`, `OUT/sweep.parquet` (byte for byte a
//!   single-machine sweep's) and `OUT/summary.json`
//!   ([`aerobat_lmi::merge_shards`]).
//! - `aerobat sweep slurm … --shards N (--emit job.sbatch | --submit)`: a
//!   Slurm job array over the shards and a merge job after it
//!   ([`crate::server::slurm`]).
//!
//! The hook that flies the points is [`aerobat_analysis::sweep`], shared with
//! the server's sweep jobs: the flight flown for ρ_sim ends
//! [`SWEEP_SETTLE_S`](aerobat_analysis::sweep::SWEEP_SETTLE_S) after the
//! maneuver unless `--full-settle` (ρ_sim (2.75) is bit-for-bit the same).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Duration;

use aerobat_analysis::sweep::{SimulateHook, check_plant, label_plants};
use aerobat_lmi::{
    ExtendLimits, Grid, PointHook, Shard, ShardManifest, SweepOptions, merge_shards_of, run_sweep,
    run_sweep_extending, shard_csv, shard_from_env, write_manifest,
};
use clap::ValueEnum;

use super::simulate::SimulateArgs;
use super::{CliError, PlantArg, SummaryArg, apply_overrides, load_config};
use crate::server::slurm;

#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    pub command: Option<SweepCommand>,
    #[command(flatten)]
    pub run: SweepRunArgs,
}

#[derive(Debug, clap::Subcommand)]
pub enum SweepCommand {
    /// Merge the shards of one sweep (in one or more directories) into one
    /// CSV, one Parquet file and the global summary.
    Merge(MergeArgs),
    /// Write (or submit) a Slurm job array over the shards and a merge job
    /// that runs after it.
    Slurm(SlurmArgs),
}

#[derive(Debug, clap::Args)]
pub struct SweepRunArgs {
    /// Grid file (TOML), e.g. assets/grids/table-3-1.toml.
    #[arg(long, required = true)]
    pub grid: Option<PathBuf>,
    /// Maneuver preset flown by `--simulate` (needed with it only).
    #[arg(long, required_if_eq("simulate", "true"))]
    pub maneuver: Option<PathBuf>,
    /// Output directory (created, may be shared by the shards); results go
    /// to DIR/sweep.csv (1/1) or DIR/sweep-shard-IIII-of-NNNN.csv.
    #[arg(long, required = true)]
    pub out: Option<PathBuf>,
    /// Part of the grid, i/n (1-based), or `auto`: from the scheduler's
    /// environment (SLURM_ARRAY_TASK_ID…, JOB_COMPLETION_INDEX).
    #[arg(long, default_value = "1/1")]
    pub shard: String,
    /// Number of shards for `--shard auto` (a Kubernetes Indexed Job's
    /// completions; with Slurm the task ID is then the 0-based shard index).
    #[arg(long)]
    pub shard_count: Option<u64>,
    #[command(flatten)]
    pub flight: FlightArgs,
    /// With `--simulate`: fly every solution on the nominal plant (the ideal
    /// actuator) too (columns `rho_sim_nominal_rad`, `crashed_nominal`), for
    /// the rank correlation of ρ_bound and ρ_sim on both plants.
    #[arg(long)]
    pub also_nominal: bool,
    /// While the best point sits on a grid edge, grow the grid by one value
    /// along that axis and sweep again, at most N times (1 to 8, default 4;
    /// grids up to 3,000,000 points); the whole grid only (`--shard 1/1`).
    /// Grid k goes to DIR/sweep-ext-k.csv.
    #[arg(long, value_name = "N", num_args = 0..=1, default_missing_value = "4")]
    pub extend_until_interior: Option<u32>,
    /// Run although the maneuver (vehicle, flip axis, ω_max, horizon) does
    /// not match the grid's `[plant]`; the summary says so.
    #[arg(long)]
    pub force_plant_mismatch: bool,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
}

/// How the points are flown (shared by a sweep and its Slurm jobs).
#[derive(Debug, Clone, clap::Args)]
pub struct FlightArgs {
    /// Fly every solution and record ρ_sim.
    #[arg(long)]
    pub simulate: bool,
    /// Plant for `--simulate`.
    #[arg(long, value_enum, default_value = "rotor")]
    pub plant: PlantArg,
    /// Fly the preset's whole settle after the maneuver (default: cut to
    /// 0.5 s; ρ_sim is the same either way).
    #[arg(long)]
    pub full_settle: bool,
}

#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Directories holding the shards (their sweep-shard-*.json and .csv).
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Output directory: sweep.csv, sweep.parquet, summary.json.
    #[arg(long)]
    pub out: PathBuf,
    /// The part of the grid the shards split, i/n (default 1/1, the whole
    /// grid): the merged files are those of a sweep of that shard alone.
    #[arg(long, default_value = "1/1")]
    pub shard: String,
}

#[derive(Debug, clap::Args)]
pub struct SlurmArgs {
    /// Grid file (TOML).
    #[arg(long)]
    pub grid: PathBuf,
    /// Maneuver preset (needed with `--simulate` only).
    #[arg(long, required_if_eq("simulate", "true"))]
    pub maneuver: Option<PathBuf>,
    /// Shared output directory of the shards (on a file system every node
    /// sees); the merge goes to DIR/merged unless `--merge-out`.
    #[arg(long)]
    pub out: PathBuf,
    /// Where the merge job writes (default DIR/merged).
    #[arg(long)]
    pub merge_out: Option<PathBuf>,
    /// Array tasks (shards), 1 to 100000.
    #[arg(long)]
    pub shards: u32,
    /// Slurm partition.
    #[arg(long)]
    pub partition: Option<String>,
    /// Time limit of each task (Slurm syntax, e.g. 02:00:00).
    #[arg(long)]
    pub time: Option<String>,
    /// CPUs per task (the task's worker threads), 1 to 256.
    #[arg(long, default_value_t = 1)]
    pub cpus_per_task: u32,
    #[command(flatten)]
    pub flight: FlightArgs,
    /// Write the array job script here (and the merge job next to it,
    /// `<stem>-merge.sbatch`).
    #[arg(long)]
    pub emit: Option<PathBuf>,
    /// Submit both with sbatch (the scripts go to `--emit`, or DIR/job.sbatch).
    #[arg(long)]
    pub submit: bool,
    /// The `aerobat` binary the tasks run (default: this one).
    #[arg(long)]
    pub aerobat: Option<PathBuf>,
}

pub fn run(a: &SweepArgs) -> Result<(), CliError> {
    match &a.command {
        Some(SweepCommand::Merge(m)) => merge(m),
        Some(SweepCommand::Slurm(s)) => slurm_jobs(s),
        None => sweep(&a.run),
    }
}

fn required<'a>(v: &'a Option<PathBuf>, flag: &str) -> Result<&'a Path, CliError> {
    v.as_deref()
        .ok_or_else(|| CliError::Input(format!("{flag} is required")))
}

/// FNV-1a of `text` (16 hex digits).
fn fingerprint(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

fn sweep(a: &SweepRunArgs) -> Result<(), CliError> {
    let (grid_path, out_dir) = (required(&a.grid, "--grid")?, required(&a.out, "--out")?);
    let grid = Grid::from_path(grid_path)
        .map_err(|e| CliError::Input(format!("--grid {}: {e}", grid_path.display())))?;
    let shard = if a.shard.trim() == "auto" {
        let env: BTreeMap<String, String> = std::env::vars().collect();
        shard_from_env(&env, a.shard_count)
            .map_err(|e| CliError::Input(format!("--shard auto: {e}")))?
    } else {
        if a.shard_count.is_some() {
            return Err(CliError::Input(
                "--shard-count goes with --shard auto only".into(),
            ));
        }
        Shard::parse(&a.shard).map_err(|e| CliError::Input(format!("--shard: {e}")))?
    };
    let threads = a
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from));
    if threads == 0 || threads > 256 {
        return Err(CliError::Input(format!(
            "--threads: {threads} is not allowed (allowed: 1 to 256)"
        )));
    }
    let extend = match a.extend_until_interior {
        Some(n) => {
            let l = ExtendLimits::new(n)
                .map_err(|e| CliError::Input(format!("--extend-until-interior: {e}")))?;
            if shard != Shard::ALL {
                return Err(CliError::Input(
                    "--extend-until-interior works on the whole grid only (--shard 1/1)".into(),
                ));
            }
            Some(l)
        }
        None => None,
    };
    if a.also_nominal && !a.flight.simulate {
        return Err(CliError::Input(
            "--also-nominal goes with --simulate".into(),
        ));
    }
    let plant_name = a
        .flight
        .plant
        .to_possible_value()
        .map(|v| v.get_name().to_string())
        .unwrap_or_default();
    let flown = match &a.maneuver {
        Some(maneuver) => {
            let mut base = load_config(maneuver)?;
            let overrides = SimulateArgs {
                preset: maneuver.clone(),
                vehicle: None,
                plant: Some(a.flight.plant),
                sensors: None,
                seed: None,
                consecutive: None,
                out: None,
                summary: SummaryArg::Table,
            };
            apply_overrides(&mut base, &overrides)?;
            base.resolve()?;
            let json =
                serde_json::to_string(&base).map_err(|e| CliError::Failure(e.to_string()))?;
            Some((maneuver, fingerprint(&json), base))
        }
        None => None,
    };
    let plant_check = match &flown {
        Some((m, _, base)) => {
            let name = m.display().to_string();
            let check = check_plant(&grid, base, &name, a.force_plant_mismatch)?;
            if !check.mismatches.is_empty() && !a.force_plant_mismatch {
                return Err(CliError::Input(format!(
                    "--maneuver: {} (give a maneuver that matches, or --force-plant-mismatch)",
                    check.message
                )));
            }
            Some(check)
        }
        None => None,
    };
    std::fs::create_dir_all(out_dir)
        .map_err(|e| CliError::Failure(format!("--out {}: {e}", out_dir.display())))?;
    let out = shard_csv(out_dir, shard);
    // what the points are flown with: a merge refuses shards that differ
    let run = serde_json::json!({
        "maneuver": flown.as_ref().and_then(|(m, _, _)| m.file_name()).map(|n| n.to_string_lossy().into_owned()),
        "maneuver_fingerprint": flown.as_ref().map(|(_, f, _)| f.clone()),
        "plant": a.flight.plant.to_possible_value().map(|v| v.get_name().to_string()),
        "simulate": a.flight.simulate,
        "full_settle": a.flight.full_settle,
        "rho_window": flown.as_ref().map(|(_, _, base)| base.metrics.rho_window),
        "also_nominal": a.also_nominal,
    });
    let hook = match flown {
        Some((_, _, base)) if a.flight.simulate => {
            eprintln!(
                "rho_sim_rad: rho (2.75) over the window {} (simulation)",
                base.metrics.rho_window.label()
            );
            let h = SimulateHook::new(base, a.flight.full_settle);
            Some(if a.also_nominal { h.with_nominal() } else { h })
        }
        _ => None,
    };
    let hook_ref = hook.as_ref().map(|h| h as &dyn PointHook);
    let mut columns: Vec<String> = aerobat_lmi::COLUMNS.iter().map(|c| c.to_string()).collect();
    if let Some(h) = hook_ref {
        columns.extend(h.columns());
    }
    write_manifest(out_dir, &ShardManifest::new(&grid, shard, columns, run))
        .map_err(|e| CliError::Failure(e.to_string()))?;
    let opts = SweepOptions {
        threads,
        shard,
        progress_every: Duration::from_secs(2),
        ..SweepOptions::default()
    };
    let mut report = |p: &aerobat_lmi::Progress| {
        eprintln!(
            "{}/{} points ({} resumed), {:.0} points/s, ETA {:.0} s",
            p.done, p.total, p.resumed, p.rate_per_s, p.eta_s
        );
    };
    let mut summary = match extend {
        Some(l) => run_sweep_extending(&grid, &out, &opts, hook_ref, &mut report, l),
        None => run_sweep(&grid, &out, &opts, hook_ref, &mut report),
    }
    .map_err(|e| CliError::Failure(e.to_string()))?;
    summary.chapter3.plant_check = plant_check;
    label_plants(&mut summary, &plant_name);
    eprint!("{}", summary.chapter3.text());
    outln!(
        "{}",
        serde_json::to_string_pretty(&summary).map_err(|e| CliError::Failure(e.to_string()))?
    );
    eprintln!("wrote {}", summary.path.display());
    Ok(())
}

fn merge(m: &MergeArgs) -> Result<(), CliError> {
    let within = Shard::parse(&m.shard).map_err(|e| CliError::Input(format!("--shard: {e}")))?;
    let summary = merge_shards_of(&m.dirs, &m.out, within).map_err(|e| match e {
        aerobat_lmi::LmiError::BadInput { .. } | aerobat_lmi::LmiError::ResumeMismatch { .. } => {
            CliError::Input(e.to_string())
        }
        other => CliError::Failure(other.to_string()),
    })?;
    outln!(
        "{}",
        serde_json::to_string_pretty(&summary).map_err(|e| CliError::Failure(e.to_string()))?
    );
    eprintln!(
        "wrote {}, {} and {}",
        summary.csv.display(),
        summary.parquet.display(),
        m.out.join("summary.json").display()
    );
    Ok(())
}

fn absolute(p: &Path, flag: &str) -> Result<PathBuf, CliError> {
    std::fs::canonicalize(p).map_err(|e| CliError::Input(format!("{flag} {}: {e}", p.display())))
}

fn slurm_jobs(s: &SlurmArgs) -> Result<(), CliError> {
    if s.shards == 0 || s.shards > 100_000 {
        return Err(CliError::Input(format!(
            "--shards: {} is not allowed (allowed: 1 to 100000)",
            s.shards
        )));
    }
    if s.cpus_per_task == 0 || s.cpus_per_task > 256 {
        return Err(CliError::Input(format!(
            "--cpus-per-task: {} is not allowed (allowed: 1 to 256)",
            s.cpus_per_task
        )));
    }
    if s.emit.is_none() && !s.submit {
        return Err(CliError::Input(
            "give --emit job.sbatch (write the scripts) or --submit (and submit them)".into(),
        ));
    }
    // the tasks read these on the nodes: check them here, once
    let grid = Grid::from_path(&s.grid)
        .map_err(|e| CliError::Input(format!("--grid {}: {e}", s.grid.display())))?;
    if let Some(m) = &s.maneuver {
        load_config(m)?;
    }
    std::fs::create_dir_all(&s.out)
        .map_err(|e| CliError::Failure(format!("--out {}: {e}", s.out.display())))?;
    let out = absolute(&s.out, "--out")?;
    let merge_out = match &s.merge_out {
        Some(p) => std::path::absolute(p)
            .map_err(|e| CliError::Input(format!("--merge-out {}: {e}", p.display())))?,
        None => out.join("merged"),
    };
    let aerobat = match &s.aerobat {
        Some(p) => absolute(p, "--aerobat")?,
        None => std::env::current_exe()
            .map_err(|e| CliError::Failure(format!("finding this binary: {e}")))?,
    };
    let job = slurm::ArrayJob {
        aerobat,
        grid: absolute(&s.grid, "--grid")?,
        maneuver: match &s.maneuver {
            Some(m) => Some(absolute(m, "--maneuver")?),
            None => None,
        },
        out: out.clone(),
        merge_out: merge_out.clone(),
        shards: s.shards,
        within: Shard::ALL,
        simulate: s.flight.simulate.then(|| {
            s.flight
                .plant
                .to_possible_value()
                .map(|v| v.get_name().to_string())
                .unwrap_or_default()
        }),
        full_settle: s.flight.full_settle,
        partition: s.partition.clone(),
        time: s.time.clone(),
        cpus_per_task: s.cpus_per_task,
        name: format!(
            "aerobat-sweep-{}",
            grid.file.name.replace(char::is_whitespace, "_")
        ),
    };
    let script = s.emit.clone().unwrap_or_else(|| out.join("job.sbatch"));
    let merge = slurm::write_scripts(&job, &script)
        .map_err(|e| CliError::Failure(format!("writing {}: {e}", script.display())))?;
    outln!(
        "wrote {} (array of {} tasks over {} points) and {} (the merge)",
        script.display(),
        s.shards,
        grid.len(),
        merge.display()
    );
    if !s.submit {
        outln!(
            "submit them with:\n  jid=$(sbatch --parsable {})\n  sbatch --dependency=afterok:$jid {}",
            slurm::sh_quote(&script.display().to_string()),
            slurm::sh_quote(&merge.display().to_string())
        );
        outln!(
            "a task that failed or was cancelled resumes alone: sbatch --array=ID {}",
            slurm::sh_quote(&script.display().to_string())
        );
        return Ok(());
    }
    let (a, m) = slurm::submit(&slurm::SlurmTools::default(), &script, &merge)
        .map_err(|e| CliError::Failure(format!("{e:#}")))?;
    outln!(
        "submitted array job {a} ({} tasks) and merge job {m} (after it)",
        s.shards
    );
    out!("{}", slurm::follow_lines(&[&a, &m]));
    outln!(
        "merged results: {}/sweep.csv, sweep.parquet, summary.json",
        merge_out.display()
    );
    Ok(())
}
