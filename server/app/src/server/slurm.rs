//! Sweeps on a Slurm cluster: the job scripts (a job array of `aerobat sweep
//! --shard auto` tasks and a merge job after it), their submission with
//! `sbatch --parsable` and the state of submitted jobs from `squeue` (and
//! `sacct` where the cluster keeps accounting). Used by `aerobat sweep
//! slurm` and by the server's Slurm sweep backend
//! ([`super::sweeps::SweepBackend::Slurm`]).

use std::path::{Path, PathBuf};
use std::process::Command;

use aerobat_lmi::Shard;

/// Where the Slurm commands (`sbatch`, `squeue`, `sacct`, `scancel`) are:
/// a directory, or `PATH` (`None`).
#[derive(Debug, Clone, Default)]
pub struct SlurmTools {
    /// The directory holding them.
    pub bin_dir: Option<PathBuf>,
}

impl SlurmTools {
    fn cmd(&self, name: &str) -> Command {
        match &self.bin_dir {
            Some(d) => Command::new(d.join(name)),
            None => Command::new(name),
        }
    }
}

/// What an array job runs.
#[derive(Debug, Clone)]
pub struct ArrayJob {
    /// The `aerobat` binary the tasks run (an absolute path on the nodes).
    pub aerobat: PathBuf,
    /// Grid file.
    pub grid: PathBuf,
    /// Maneuver preset (needed by `simulate`).
    pub maneuver: Option<PathBuf>,
    /// Shared output directory of the shards.
    pub out: PathBuf,
    /// Where the merge job writes the merged sweep.
    pub merge_out: PathBuf,
    /// Array tasks (= shards).
    pub shards: u32,
    /// The part of the grid the tasks split (`Shard::ALL`: the whole grid).
    /// Task `t` of a shard `i/n` runs shard `i + n·t` of `n·shards`, and
    /// the merge gives the files of a sweep of `i/n` alone.
    pub within: Shard,
    /// `--simulate` and its plant (`--plant`), when flown.
    pub simulate: Option<String>,
    /// `--full-settle`.
    pub full_settle: bool,
    /// `#SBATCH --partition`.
    pub partition: Option<String>,
    /// `#SBATCH --time`.
    pub time: Option<String>,
    /// `#SBATCH --cpus-per-task` (and the tasks' `--threads`).
    pub cpus_per_task: u32,
    /// `#SBATCH --job-name`.
    pub name: String,
}

/// Quotes `s` for a POSIX shell.
pub fn sh_quote(s: &str) -> String {
    if !s.is_empty()
        && s.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"/._-+=:,@%".contains(&b))
    {
        return s.to_string();
    }
    format!("'{}'", s.replace('\'', r"'\''"))
}

fn q(p: &Path) -> String {
    sh_quote(&p.display().to_string())
}

impl ArrayJob {
    fn directives(&self, name: &str, output: &str) -> String {
        let mut s = format!(
            "#SBATCH --job-name={}\n#SBATCH --output={}\n",
            sh_quote(name),
            q(&self.out.join(output))
        );
        if let Some(p) = &self.partition {
            s.push_str(&format!("#SBATCH --partition={}\n", sh_quote(p)));
        }
        if let Some(t) = &self.time {
            s.push_str(&format!("#SBATCH --time={}\n", sh_quote(t)));
        }
        s
    }

    /// The array job script: task `ID` (0-based) runs shard `ID+1` of
    /// `shards` (`--shard auto --shard-count N`), so a task resubmitted alone
    /// (`sbatch --array=ID script`) resumes its own shard.
    pub fn array_script(&self) -> String {
        let mut s = String::from("#!/bin/bash\n");
        s.push_str(&self.directives(&self.name, "slurm-%A_%a.out"));
        s.push_str(&format!(
            "#SBATCH --array=0-{}\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task={}\n",
            self.shards.saturating_sub(1),
            self.cpus_per_task
        ));
        s.push_str("set -euo pipefail\n");
        s.push_str(&format!(
            "exec {} sweep --grid {}",
            q(&self.aerobat),
            q(&self.grid)
        ));
        if let Some(m) = &self.maneuver {
            s.push_str(&format!(" --maneuver {}", q(m)));
        }
        let shard = if self.within == Shard::ALL {
            format!("auto --shard-count {}", self.shards)
        } else {
            // i + n·t of n·shards, t the 0-based task id: resubmitted alone,
            // a task still runs (and resumes) its own shard.
            let n = self.within.count;
            format!(
                "\"$(( {} + {n} * SLURM_ARRAY_TASK_ID ))/{}\"",
                self.within.number,
                u64::from(n) * u64::from(self.shards)
            )
        };
        s.push_str(&format!(
            " --out {} --shard {shard} --threads \"${{SLURM_CPUS_PER_TASK:-{}}}\"",
            q(&self.out),
            self.cpus_per_task
        ));
        if let Some(plant) = &self.simulate {
            s.push_str(&format!(" --simulate --plant {}", sh_quote(plant)));
        }
        if self.full_settle {
            s.push_str(" --full-settle");
        }
        s.push('\n');
        s
    }

    /// The merge job script (submitted with `--dependency=afterok:<array>`;
    /// removed by Slurm if a task fails, `--kill-on-invalid-dep=yes`).
    pub fn merge_script(&self) -> String {
        let mut s = String::from("#!/bin/bash\n");
        s.push_str(&self.directives(&format!("{}-merge", self.name), "slurm-merge-%j.out"));
        s.push_str(
            "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n#SBATCH --kill-on-invalid-dep=yes\n",
        );
        s.push_str("set -euo pipefail\n");
        s.push_str(&format!(
            "exec {} sweep merge {} --out {}",
            q(&self.aerobat),
            q(&self.out),
            q(&self.merge_out)
        ));
        if self.within != Shard::ALL {
            s.push_str(&format!(
                " --shard {}/{}",
                self.within.number, self.within.count
            ));
        }
        s.push('\n');
        s
    }
}

/// The two scripts next to each other: `path` (the array) and
/// `<stem>-merge.<ext>` (the merge job). Returns the merge script's path.
pub fn write_scripts(job: &ArrayJob, path: &Path) -> std::io::Result<PathBuf> {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "job".into());
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    let merge = path.with_file_name(format!("{stem}-merge{ext}"));
    if let Some(d) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(d)?;
    }
    std::fs::write(path, job.array_script())?;
    std::fs::write(&merge, job.merge_script())?;
    Ok(merge)
}

/// Runs `sbatch --parsable ARGS… SCRIPT` and returns the job id.
pub fn sbatch(tools: &SlurmTools, args: &[String], script: &Path) -> anyhow::Result<String> {
    let out = tools
        .cmd("sbatch")
        .arg("--parsable")
        .args(args)
        .arg(script)
        .output()
        .map_err(|e| anyhow::anyhow!("running sbatch: {e} (is Slurm installed and on PATH?)"))?;
    if !out.status.success() {
        anyhow::bail!(
            "sbatch {} failed: {}",
            script.display(),
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    // `--parsable` prints `id` or `id;cluster`
    let text = String::from_utf8_lossy(&out.stdout);
    let id = text
        .trim()
        .split(';')
        .next()
        .unwrap_or_default()
        .to_string();
    if id.is_empty() || !id.bytes().all(|b| b.is_ascii_digit()) {
        anyhow::bail!("sbatch printed no job id: {text:?}");
    }
    Ok(id)
}

/// Submits the array and the merge job after it; returns both ids.
pub fn submit(tools: &SlurmTools, array: &Path, merge: &Path) -> anyhow::Result<(String, String)> {
    let a = sbatch(tools, &[], array)?;
    let m = sbatch(tools, &[format!("--dependency=afterok:{a}")], merge)?;
    Ok((a, m))
}

/// How to follow submitted jobs (printed by `aerobat sweep slurm --submit`).
pub fn follow_lines(ids: &[&str]) -> String {
    let ids = ids.join(",");
    format!(
        "follow them with:\n  squeue -j {ids}\n  sacct -j {ids} --format=JobID,JobName,State,Elapsed,ExitCode\n"
    )
}

/// Where a submitted job is, from `squeue` and `sacct`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SlurmState {
    /// In the queue, not started (every task).
    Pending,
    /// At least one task running, or some pending.
    Running,
    /// Left the queue; `sacct` says it completed, or has no record.
    Gone,
    /// `sacct` reports a failed, cancelled or timed-out task.
    Failed,
}

/// Parses `squeue -h -o %T` lines of one job (its tasks): `None` when no
/// task is pending or active any more (finished ones may still be listed).
pub fn parse_squeue(text: &str) -> Option<SlurmState> {
    const ACTIVE: [&str; 10] = [
        "RUNNING",
        "CONFIGURING",
        "COMPLETING",
        "SUSPENDED",
        "REQUEUED",
        "REQUEUE_FED",
        "REQUEUE_HOLD",
        "RESIZING",
        "SIGNALING",
        "STAGE_OUT",
    ];
    let states: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    if states.iter().any(|s| ACTIVE.contains(s)) {
        Some(SlurmState::Running)
    } else if states.contains(&"PENDING") {
        Some(SlurmState::Pending)
    } else {
        None
    }
}

/// Parses `sacct -n -X -P -o State` lines: any FAILED, CANCELLED, TIMEOUT,
/// NODE_FAIL, OUT_OF_MEMORY, PREEMPTED, BOOT_FAIL or DEADLINE is a failure.
pub fn parse_sacct(text: &str) -> SlurmState {
    const BAD: [&str; 8] = [
        "FAILED",
        "CANCELLED",
        "TIMEOUT",
        "NODE_FAIL",
        "OUT_OF_MEMORY",
        "PREEMPTED",
        "BOOT_FAIL",
        "DEADLINE",
    ];
    let failed = text
        .lines()
        .any(|l| BAD.iter().any(|b| l.trim().starts_with(b)));
    if failed {
        SlurmState::Failed
    } else {
        SlurmState::Gone
    }
}

/// The state of job `id` (all its array tasks).
pub fn job_state(tools: &SlurmTools, id: &str) -> anyhow::Result<SlurmState> {
    let out = tools
        .cmd("squeue")
        .args(["-h", "-j", id, "-o", "%T"])
        .output()
        .map_err(|e| anyhow::anyhow!("running squeue: {e}"))?;
    if out.status.success() {
        if let Some(s) = parse_squeue(&String::from_utf8_lossy(&out.stdout)) {
            return Ok(s);
        }
    } else {
        // squeue fails for a job id it no longer knows (gone); any other
        // failure (the controller unreachable) is an error, to retry
        let err = String::from_utf8_lossy(&out.stderr);
        if !err.contains("Invalid job id") {
            anyhow::bail!("squeue -j {id}: {}", err.trim());
        }
    }
    // accounting, where the cluster has it (else no lines: gone)
    let acct = tools
        .cmd("sacct")
        .args(["-n", "-X", "-P", "-o", "State", "-j", id])
        .output();
    Ok(match acct {
        Ok(o) if o.status.success() => parse_sacct(&String::from_utf8_lossy(&o.stdout)),
        _ => SlurmState::Gone,
    })
}

/// Cancels job `id` (`scancel`).
pub fn cancel(tools: &SlurmTools, id: &str) -> anyhow::Result<()> {
    let st = tools
        .cmd("scancel")
        .arg(id)
        .status()
        .map_err(|e| anyhow::anyhow!("running scancel: {e}"))?;
    if !st.success() {
        anyhow::bail!("scancel {id} failed");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn job() -> ArrayJob {
        ArrayJob {
            aerobat: "/opt/aerobat/bin/aerobat".into(),
            grid: "/data/grids/table 3.1.toml".into(),
            maneuver: Some("/data/flip3-b1.json".into()),
            out: "/scratch/sweep".into(),
            merge_out: "/scratch/sweep/merged".into(),
            shards: 4,
            within: Shard::ALL,
            simulate: Some("rotor".into()),
            full_settle: false,
            partition: Some("short".into()),
            time: Some("01:00:00".into()),
            cpus_per_task: 8,
            name: "aerobat-sweep".into(),
        }
    }

    #[test]
    fn the_array_script_runs_every_shard_from_its_task_id() {
        let s = job().array_script();
        assert!(s.starts_with("#!/bin/bash\n"));
        for line in [
            "#SBATCH --array=0-3\n",
            "#SBATCH --cpus-per-task=8\n",
            "#SBATCH --partition=short\n",
            "#SBATCH --time=01:00:00\n",
            "#SBATCH --output=/scratch/sweep/slurm-%A_%a.out\n",
        ] {
            assert!(s.contains(line), "{line:?} missing from\n{s}");
        }
        assert!(s.contains("--grid '/data/grids/table 3.1.toml'"), "{s}");
        assert!(s.contains("--shard auto --shard-count 4"), "{s}");
        assert!(s.contains("--threads \"${SLURM_CPUS_PER_TASK:-8}\""), "{s}");
        assert!(s.contains("--simulate --plant rotor"), "{s}");
        let mut plain = job();
        plain.simulate = None;
        plain.partition = None;
        plain.time = None;
        let p = plain.array_script();
        assert!(!p.contains("--simulate") && !p.contains("--partition") && !p.contains("--time"));
    }

    #[test]
    fn the_merge_script_merges_the_shared_directory() {
        let s = job().merge_script();
        assert!(s.contains("#SBATCH --kill-on-invalid-dep=yes\n"), "{s}");
        assert!(
            s.contains("sweep merge /scratch/sweep --out /scratch/sweep/merged\n"),
            "{s}"
        );
        assert!(!s.contains("--array"));
    }

    #[test]
    fn quoting_and_scheduler_output() {
        assert_eq!(sh_quote("a b"), "'a b'");
        assert_eq!(sh_quote("it's"), r"'it'\''s'");
        assert_eq!(sh_quote("/x/y.toml"), "/x/y.toml");
        assert_eq!(sh_quote(""), "''");
        assert_eq!(parse_squeue(""), None);
        assert_eq!(
            parse_squeue("PENDING\nPENDING\n"),
            Some(SlurmState::Pending)
        );
        assert_eq!(
            parse_squeue("RUNNING\nPENDING\n"),
            Some(SlurmState::Running)
        );
        assert_eq!(parse_sacct("COMPLETED\nCOMPLETED\n"), SlurmState::Gone);
        assert_eq!(
            parse_sacct("COMPLETED\nCANCELLED by 0\n"),
            SlurmState::Failed
        );
        assert_eq!(parse_sacct(""), SlurmState::Gone);
        assert!(follow_lines(&["12", "13"]).contains("squeue -j 12,13"));
    }
}
