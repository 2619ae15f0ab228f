//! Sweep jobs (`/api/sweeps`): the Chapter 3 gain optimizer over a grid
//! (`aerobat_lmi::run_sweep`), run as server jobs off the async runtime.
//!
//! - **Admission**: at most `running` jobs run at once and `queued` wait
//!   (defaults 1 and 2); beyond that a create is refused with a 429 at once.
//!   A waiting job starts when a running one ends (FIFO).
//! - **Threads**: a job runs on one `spawn_blocking` thread, which drives
//!   `threads` sweep workers (std threads, default the CPU count).
//! - **Files**: everything of job `ID` is under `<data-dir>/sweeps/ID/`:
//!   `job.json` (what was asked: the grid as TOML text, the flown
//!   configuration, shard, simulate), `state.json` (status, summary, error;
//!   written with a temporary file and a rename at every transition),
//!   `sweep.csv` (the resumable journal of `run_sweep`) and, when complete,
//!   `sweep.parquet`. Nothing is deleted.
//! - **Restart**: at start-up every job directory is loaded; jobs that were
//!   queued or running when the server stopped are queued again and resume
//!   from their CSV (`run_sweep` keeps every complete row).
//! - **Cancel**: sets the job's `SweepOptions.cancel` flag; the CSV keeps
//!   what was done.
//! - **Progress**: a `watch` channel per job carries its latest state; the
//!   WebSocket of `routes::sweeps` and `GET /api/sweeps/{id}` read it.
//! - **Backend** ([`SweepBackend`]): the job runs in this process (the
//!   default) or, with `aerobat serve --sweep-backend slurm`, as a Slurm job
//!   array of `aerobat sweep --shard auto` tasks writing into
//!   `<job>/shards/` and a merge job after it writing `<job>/sweep.csv` and
//!   `sweep.parquet` (byte for byte the in-process files), see
//!   [`super::slurm`]. The job's blocking thread then follows the two Slurm
//!   jobs with `squeue`/`sacct` (ids in `<job>/slurm.json`, so a restarted
//!   server follows them instead of submitting again), counts the shards'
//!   rows for the progress, and `scancel`s them on `DELETE`. A job for a
//!   shard `i/n` of the grid is split the same way (task `t` runs shard
//!   `i + n·t` of `n·tasks`) and merged into the files of `i/n` alone.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::Duration;

use aerobat_analysis::sweep::SimulateHook;
use aerobat_lmi::{
    ExtendLimits, Grid, PointHook, Progress, Shard, SweepOptions, SweepRow, SweepSummary,
    run_sweep, run_sweep_extending,
};
use aerobat_sim::RunConfig;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use tokio::sync::{Semaphore, watch};
use utoipa::ToSchema;

use super::error::ApiError;

/// Where sweep jobs run.
#[derive(Debug, Clone, Default)]
pub enum SweepBackend {
    /// On this server's threads.
    #[default]
    InProcess,
    /// As Slurm job arrays.
    Slurm(SlurmBackend),
}

/// How the Slurm backend submits a job.
#[derive(Debug, Clone)]
pub struct SlurmBackend {
    /// The `aerobat` binary the tasks run (a path the nodes see).
    pub aerobat: PathBuf,
    /// Array tasks per job.
    pub shards: u32,
    /// `--partition`.
    pub partition: Option<String>,
    /// `--time` of each task.
    pub time: Option<String>,
    /// `--cpus-per-task`.
    pub cpus_per_task: u32,
    /// Time between two looks at the queue.
    pub poll: Duration,
    /// Where `sbatch`, `squeue`, `sacct` and `scancel` are.
    pub tools: super::slurm::SlurmTools,
}

/// Limits of the sweep jobs.
#[derive(Debug, Clone)]
pub struct SweepLimits {
    /// Jobs running at once (1).
    pub running: usize,
    /// Jobs waiting beyond those (2).
    pub queued: usize,
    /// Most points of one job (the shard's points), 1 000 000 (Table 3.1 has 980 837).
    pub max_points: u64,
    /// Sweep worker threads of a running job (the CPU count).
    pub threads: usize,
    /// Where jobs run.
    pub backend: SweepBackend,
}

impl Default for SweepLimits {
    fn default() -> Self {
        SweepLimits {
            running: 1,
            queued: 2,
            max_points: 1_000_000,
            threads: std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1),
            backend: SweepBackend::InProcess,
        }
    }
}

/// Where a job is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum JobStatus {
    /// Waiting for a free slot.
    Queued,
    /// Being computed.
    Running,
    /// Every point of the shard has a row.
    Done,
    /// Stopped by `DELETE`; the rows done so far are kept.
    Cancelled,
    /// Stopped by an error (in `error`).
    Failed,
}

impl JobStatus {
    /// Done, cancelled or failed.
    pub fn is_final(self) -> bool {
        matches!(
            self,
            JobStatus::Done | JobStatus::Cancelled | JobStatus::Failed
        )
    }
}

/// Progress of a job (from `aerobat_lmi::Progress`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema, Default)]
pub struct JobProgress {
    /// Points of the shard with a row.
    pub done: u64,
    /// Points in the shard.
    pub total: u64,
    /// Points found done in the existing CSV (a resume after a restart).
    pub resumed: u64,
    /// Points per second in this run.
    pub rate_per_s: f64,
    /// Estimated seconds left (`null` while unknown).
    pub eta_s: Option<f64>,
}

impl From<&Progress> for JobProgress {
    fn from(p: &Progress) -> Self {
        JobProgress {
            done: p.done,
            total: p.total,
            resumed: p.resumed,
            rate_per_s: p.rate_per_s,
            eta_s: p.eta_s.is_finite().then_some(p.eta_s),
        }
    }
}

/// The state of a job, as stored in `state.json` and sent to clients.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JobState {
    pub status: JobStatus,
    pub progress: JobProgress,
    /// `aerobat_lmi::SweepSummary` (without file paths) once the job ended.
    pub summary: Option<Value>,
    pub error: Option<String>,
    pub created_at: String,
    pub started_at: Option<String>,
    pub finished_at: Option<String>,
}

/// What a job was asked to do (`job.json`).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct JobSpec {
    /// The grid's `name`.
    pub grid_name: String,
    /// The grid as TOML text (the fingerprint in the CSV hashes it).
    pub grid_toml: String,
    /// The shard, `i/n`.
    pub shard: String,
    /// Whether every solved point is flown (ρ_sim).
    pub simulate: bool,
    /// The configuration flown by `simulate` (plant already set).
    pub config: Option<RunConfig>,
    /// Points of the shard.
    pub points: u64,
    /// The plant `simulate` flies (its name; absent in older jobs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plant: Option<String>,
    /// `simulate` also flies the nominal plant (absent in older jobs).
    #[serde(default)]
    pub also_nominal: bool,
    /// Most extensions of `extend_until_interior` (absent: none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extend_until_interior: Option<u32>,
    /// The maneuver checked against the grid's `[plant]` at creation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plant_check: Option<aerobat_lmi::PlantCheck>,
}

impl JobSpec {
    /// The simulate hook of the job (none without `simulate`).
    fn hook(&self) -> Option<SimulateHook> {
        match (&self.config, self.simulate) {
            (Some(cfg), true) => {
                let h = SimulateHook::new(cfg.clone(), false);
                Some(if self.also_nominal {
                    h.with_nominal()
                } else {
                    h
                })
            }
            _ => None,
        }
    }

    /// The Chapter 3 fields only the job knows: the plant check and the
    /// plants the ρ_sim columns were flown on.
    fn complete_summary(&self, summary: &mut SweepSummary) {
        summary.chapter3.plant_check = self.plant_check.clone();
        aerobat_analysis::sweep::label_plants(summary, self.plant.as_deref().unwrap_or("rotor"));
    }
}

/// One job.
pub struct Job {
    pub id: String,
    pub spec: JobSpec,
    dir: PathBuf,
    grid: Grid,
    shard: Shard,
    cancel: AtomicBool,
    state: watch::Sender<JobState>,
    /// The optimal rows, read once after the job ended (for `/points`).
    plot_rows: OnceLock<Arc<Vec<SweepRow>>>,
    /// Held while a partial CSV is converted to Parquet.
    convert: Mutex<()>,
}

impl std::fmt::Debug for Job {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Job").field("id", &self.id).finish()
    }
}

impl Job {
    /// The latest state.
    pub fn state(&self) -> JobState {
        self.state.borrow().clone()
    }

    /// A receiver of every state change.
    pub fn subscribe(&self) -> watch::Receiver<JobState> {
        self.state.subscribe()
    }

    /// The CSV journal.
    pub fn csv_path(&self) -> PathBuf {
        self.dir.join("sweep.csv")
    }

    /// The Parquet copy.
    pub fn parquet_path(&self) -> PathBuf {
        aerobat_lmi::parquet_path(&self.csv_path())
    }

    /// The job's directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The optimal rows of a finished job, read once from the CSV.
    pub fn plot_rows(&self) -> Result<Arc<Vec<SweepRow>>, ApiError> {
        if let Some(r) = self.plot_rows.get() {
            return Ok(r.clone());
        }
        let final_now = self.state().status.is_final();
        let rows = match aerobat_lmi::read_sweep(&self.csv_path()) {
            Ok((_, _, rows)) => rows,
            // a running job's file may end in a torn (even non-UTF-8) write:
            // no points this time, the next request reads it again
            Err(_) if !final_now => Vec::new(),
            Err(e) => return Err(ApiError::internal(e)),
        };
        let rows: Vec<SweepRow> = rows
            .into_iter()
            .filter(|r| r.status == aerobat_lmi::PointStatus::Optimal)
            .collect();
        let rows = Arc::new(rows);
        if final_now {
            let _ = self.plot_rows.set(rows.clone());
        }
        Ok(rows)
    }

    /// Makes sure the Parquet copy exists: a complete sweep wrote it; for a
    /// cancelled or failed one the partial CSV is converted (once).
    pub fn ensure_parquet(&self) -> Result<(), ApiError> {
        let _held = self
            .convert
            .lock()
            .map_err(|_| ApiError::internal(anyhow::anyhow!("parquet lock poisoned")))?;
        let path = self.parquet_path();
        if !path.exists() {
            aerobat_lmi::csv_to_parquet(&self.csv_path(), &path).map_err(ApiError::internal)?;
        }
        Ok(())
    }

    fn persist(&self) {
        self.write_state(&self.state());
    }

    fn write_state(&self, st: &JobState) {
        if let Err(e) = write_json(&self.dir.join("state.json"), st) {
            tracing::error!(job = %self.id, error = %e, "writing the sweep job state");
        }
    }

    /// Changes the state on disk first, then for clients: whoever reads a
    /// status from the API finds it in state.json too (a restart right after
    /// a cancel resumes nothing, and no late write overwrites a newer file).
    fn update_state(&self, f: impl FnOnce(&mut JobState)) {
        let mut st = self.state();
        f(&mut st);
        self.write_state(&st);
        self.state.send_replace(st);
    }
}

/// The sweep jobs of a server.
#[derive(Debug, Clone)]
pub struct SweepJobs {
    inner: Arc<Inner>,
}

#[derive(Debug)]
struct Inner {
    /// `<data-dir>/sweeps`, or `None` when the server has no data directory.
    dir: Option<PathBuf>,
    limits: SweepLimits,
    jobs: Mutex<HashMap<String, Arc<Job>>>,
    slots: Arc<Semaphore>,
}

fn now() -> String {
    super::store::now_rfc3339()
}

fn write_json<T: Serialize>(path: &Path, v: &T) -> anyhow::Result<()> {
    let tmp = path.with_extension("json.tmp");
    let text = serde_json::to_vec_pretty(v)?;
    {
        use std::io::Write;
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(&text)?;
        f.sync_all()?;
    }
    std::fs::rename(&tmp, path)?;
    Ok(())
}

impl SweepJobs {
    /// No data directory: every sweep request is answered 503.
    pub fn disabled() -> SweepJobs {
        SweepJobs {
            inner: Arc::new(Inner {
                dir: None,
                limits: SweepLimits::default(),
                jobs: Mutex::new(HashMap::new()),
                slots: Arc::new(Semaphore::new(1)),
            }),
        }
    }

    /// Jobs stored under `<data_dir>/sweeps` (created); jobs left queued or
    /// running by a previous server are queued again (they resume from
    /// their CSV). Must be called inside a tokio runtime.
    pub fn open(data_dir: &Path, limits: SweepLimits) -> anyhow::Result<SweepJobs> {
        let dir = data_dir.join("sweeps");
        std::fs::create_dir_all(&dir)
            .map_err(|e| anyhow::anyhow!("creating {}: {e}", dir.display()))?;
        let jobs = SweepJobs {
            inner: Arc::new(Inner {
                dir: Some(dir.clone()),
                slots: Arc::new(Semaphore::new(limits.running.max(1))),
                limits,
                jobs: Mutex::new(HashMap::new()),
            }),
        };
        let mut entries: Vec<(String, PathBuf)> = std::fs::read_dir(&dir)?
            .filter_map(|e| e.ok())
            .filter(|e| e.path().join("job.json").is_file())
            .map(|e| (e.file_name().to_string_lossy().into_owned(), e.path()))
            .collect();
        entries.sort();
        let mut requeue = Vec::new();
        for (id, path) in entries {
            match load_job(&id, &path) {
                Ok(job) => {
                    let job = Arc::new(job);
                    if !job.state().status.is_final() {
                        job.update_state(|s| {
                            s.status = JobStatus::Queued;
                            s.started_at = None;
                        });
                        requeue.push(job.clone());
                    }
                    jobs.lock()?.insert(id, job);
                }
                Err(e) => tracing::warn!(job = %id, error = %e, "skipping an unreadable sweep job"),
            }
        }
        for job in requeue {
            tracing::info!(job = %job.id, "resuming a sweep job left by the previous server");
            jobs.start(job);
        }
        Ok(jobs)
    }

    fn lock(&self) -> anyhow::Result<std::sync::MutexGuard<'_, HashMap<String, Arc<Job>>>> {
        self.inner
            .jobs
            .lock()
            .map_err(|_| anyhow::anyhow!("sweep job table lock poisoned"))
    }

    /// The limits in force.
    pub fn limits(&self) -> &SweepLimits {
        &self.inner.limits
    }

    fn dir(&self) -> Result<&Path, ApiError> {
        self.inner.dir.as_deref().ok_or_else(|| {
            ApiError::Unavailable("sweeps need a data directory (aerobat serve --data-dir)".into())
        })
    }

    /// A job by id.
    pub fn get(&self, id: &str) -> Result<Arc<Job>, ApiError> {
        self.dir()?;
        self.lock()
            .map_err(ApiError::internal)?
            .get(id)
            .cloned()
            .ok_or_else(|| ApiError::NotFound("sweep".into()))
    }

    /// Creates and queues a job, or refuses it (429) when `running + queued`
    /// jobs are already waiting or running.
    pub fn create(&self, spec: JobSpec, grid: Grid, shard: Shard) -> Result<Arc<Job>, ApiError> {
        let root = self.dir()?.to_path_buf();
        let lim = &self.inner.limits;
        let mut jobs = self.lock().map_err(ApiError::internal)?;
        let active = jobs
            .values()
            .filter(|j| !j.state().status.is_final())
            .count();
        if active >= lim.running + lim.queued {
            return Err(ApiError::TooMany {
                message: format!(
                    "too many sweeps: {active} running or queued (at most {} running and {} queued); \
                     wait for one to finish or cancel one with DELETE /api/sweeps/{{id}}",
                    lim.running, lim.queued
                ),
                retry_after_s: 10,
            });
        }
        let id = super::store::new_id().map_err(ApiError::internal)?;
        let dir = root.join(&id);
        std::fs::create_dir_all(&dir).map_err(ApiError::internal)?;
        write_json(&dir.join("job.json"), &spec).map_err(ApiError::internal)?;
        let state = JobState {
            status: JobStatus::Queued,
            progress: JobProgress {
                total: spec.points,
                ..JobProgress::default()
            },
            summary: None,
            error: None,
            created_at: now(),
            started_at: None,
            finished_at: None,
        };
        let job = Arc::new(Job {
            id: id.clone(),
            spec,
            dir,
            grid,
            shard,
            cancel: AtomicBool::new(false),
            state: watch::Sender::new(state),
            plot_rows: OnceLock::new(),
            convert: Mutex::new(()),
        });
        job.persist();
        jobs.insert(id, job.clone());
        drop(jobs);
        self.start(job.clone());
        Ok(job)
    }

    /// Cancels a queued or running job (a finished one is left as it is).
    pub fn cancel(&self, job: &Job) {
        job.cancel.store(true, Ordering::SeqCst);
        let mut changed = false;
        job.state.send_if_modified(|s| {
            if s.status == JobStatus::Queued {
                s.status = JobStatus::Cancelled;
                s.finished_at = Some(now());
                changed = true;
                true
            } else {
                false
            }
        });
        if changed {
            job.persist();
        }
    }

    /// Waits for a slot, then runs the job on a blocking thread.
    fn start(&self, job: Arc<Job>) {
        let slots = self.inner.slots.clone();
        let threads = self.inner.limits.threads.max(1);
        let backend = self.inner.limits.backend.clone();
        tokio::spawn(async move {
            let Ok(permit) = slots.acquire_owned().await else {
                return;
            };
            if job.cancel.load(Ordering::SeqCst) || job.state().status.is_final() {
                return;
            }
            let j = job.clone();
            let r = tokio::task::spawn_blocking(move || {
                let _permit = permit;
                match backend {
                    SweepBackend::Slurm(b) => execute_slurm(&j, &b),
                    SweepBackend::InProcess => execute(&j, threads),
                }
            })
            .await;
            if r.is_err() {
                job.update_state(|s| {
                    s.status = JobStatus::Failed;
                    s.error = Some("the sweep thread panicked".into());
                    s.finished_at = Some(now());
                });
            }
        });
    }
}

fn load_job(id: &str, dir: &Path) -> anyhow::Result<Job> {
    let spec: JobSpec = serde_json::from_slice(&std::fs::read(dir.join("job.json"))?)?;
    let grid = Grid::from_toml_str(&spec.grid_toml)?;
    let shard = Shard::parse(&spec.shard)?;
    let state: JobState = match std::fs::read(dir.join("state.json")) {
        Ok(b) => serde_json::from_slice(&b)?,
        Err(_) => JobState {
            status: JobStatus::Queued,
            progress: JobProgress::default(),
            summary: None,
            error: None,
            created_at: now(),
            started_at: None,
            finished_at: None,
        },
    };
    Ok(Job {
        id: id.to_string(),
        spec,
        dir: dir.to_path_buf(),
        grid,
        shard,
        cancel: AtomicBool::new(false),
        state: watch::Sender::new(state),
        plot_rows: OnceLock::new(),
        convert: Mutex::new(()),
    })
}

/// Runs one job to its end (on a blocking thread).
fn execute(job: &Job, threads: usize) {
    job.update_state(|s| {
        s.status = JobStatus::Running;
        s.started_at = Some(now());
    });
    let hook = job.spec.hook();
    let opts = SweepOptions {
        threads,
        shard: job.shard,
        progress_every: Duration::from_millis(250),
        cancel: Some(&job.cancel),
        ..SweepOptions::default()
    };
    let mut report = |p: &Progress| {
        let p = JobProgress::from(p);
        job.state.send_modify(|s| s.progress = p);
    };
    let out = job.csv_path();
    let hook_ref = hook.as_ref().map(|h| h as &dyn PointHook);
    let result = match job.spec.extend_until_interior.map(ExtendLimits::new) {
        Some(Ok(l)) => run_sweep_extending(&job.grid, &out, &opts, hook_ref, &mut report, l),
        Some(Err(e)) => Err(e),
        None => run_sweep(&job.grid, &out, &opts, hook_ref, &mut report),
    };
    job.update_state(|s| {
        s.finished_at = Some(now());
        match result {
            Ok(mut summary) => {
                job.spec.complete_summary(&mut summary);
                s.status = if summary.complete {
                    JobStatus::Done
                } else {
                    JobStatus::Cancelled
                };
                s.progress.done = summary.rows;
                s.progress.eta_s = if summary.complete { Some(0.0) } else { None };
                s.summary = job_summary(summary);
            }
            Err(e) => {
                tracing::error!(job = %job.id, error = %e, "sweep job failed");
                s.status = JobStatus::Failed;
                s.error = Some(e.to_string());
            }
        }
    });
}

/// The ids of a job's Slurm jobs (`slurm.json`).
#[derive(Debug, Clone, Serialize, Deserialize)]
struct SlurmIds {
    array: String,
    merge: String,
}

/// Rows in the shards' CSV journals (complete lines after the two header
/// lines of each file).
fn shard_rows(dir: &Path) -> u64 {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    entries
        .filter_map(|e| e.ok())
        .filter(|e| {
            let n = e.file_name();
            let n = n.to_string_lossy();
            n.starts_with("sweep-shard-") && n.ends_with(".csv")
        })
        .map(|e| {
            std::fs::read(e.path())
                .map(|b| {
                    let lines = b.iter().filter(|&&c| c == b'\n').count() as u64;
                    lines.saturating_sub(2)
                })
                .unwrap_or(0)
        })
        .sum()
}

/// The rows the shards of a cancelled or failed Slurm job hold, joined into
/// the job's CSV (what the results pages offer, as for an in-process job).
fn keep_partial(job: &Job) -> Option<u64> {
    let mut columns: Vec<String> = aerobat_lmi::COLUMNS.iter().map(|c| c.to_string()).collect();
    if let Some(h) = job.spec.hook() {
        columns.extend(h.columns());
    }
    match aerobat_lmi::join_partial(
        &job.grid,
        job.shard,
        &job.dir.join("shards"),
        &columns,
        &job.csv_path(),
    ) {
        Ok(n) => Some(n),
        Err(e) => {
            tracing::warn!(job = %job.id, error = %e, "joining the shards' rows");
            None
        }
    }
}

/// Submits the job's array and merge jobs (or finds them, after a restart).
fn submit_slurm(job: &Job, b: &SlurmBackend) -> anyhow::Result<SlurmIds> {
    let ids_path = job.dir.join("slurm.json");
    if let Ok(bytes) = std::fs::read(&ids_path) {
        return Ok(serde_json::from_slice(&bytes)?);
    }
    let inputs = job.dir.join("slurm");
    std::fs::create_dir_all(&inputs)?;
    let grid = inputs.join("grid.toml");
    std::fs::write(&grid, &job.spec.grid_toml)?;
    let maneuver = match &job.spec.config {
        Some(cfg) => {
            let p = inputs.join("maneuver.json");
            std::fs::write(&p, serde_json::to_vec_pretty(cfg)?)?;
            Some(p)
        }
        None => None,
    };
    let shards_dir = job.dir.join("shards");
    std::fs::create_dir_all(&shards_dir)?;
    let abs = |p: &Path| std::path::absolute(p);
    let array = super::slurm::ArrayJob {
        aerobat: b.aerobat.clone(),
        grid: abs(&grid)?,
        maneuver: maneuver.as_deref().map(abs).transpose()?,
        out: abs(&shards_dir)?,
        merge_out: abs(&job.dir)?,
        shards: b.shards.max(1),
        within: job.shard,
        simulate: job
            .spec
            .simulate
            .then(|| job.spec.plant.clone().unwrap_or_else(|| "rotor".into())),
        full_settle: false,
        partition: b.partition.clone(),
        time: b.time.clone(),
        cpus_per_task: b.cpus_per_task.max(1),
        name: format!("aerobat-sweep-{}", job.id),
    };
    let script = inputs.join("job.sbatch");
    let merge = super::slurm::write_scripts(&array, &script)?;
    let (a, m) = super::slurm::submit(&b.tools, &script, &merge)?;
    let ids = SlurmIds { array: a, merge: m };
    write_json(&ids_path, &ids)?;
    tracing::info!(job = %job.id, array = %ids.array, merge = %ids.merge, "sweep submitted to Slurm");
    Ok(ids)
}

/// A job's summary as the API shows it: the sweep's, without its file
/// paths (the job's files are its downloads).
fn job_summary(summary: SweepSummary) -> Option<Value> {
    serde_json::to_value(SweepSummary {
        path: PathBuf::new(),
        parquet_path: None,
        ..summary
    })
    .ok()
}

/// The summary of a merged job, as an in-process job of the same grid has it.
fn merged_summary(job: &Job, elapsed_s: f64) -> anyhow::Result<Option<Value>> {
    let m: aerobat_lmi::MergeSummary =
        serde_json::from_slice(&std::fs::read(job.dir.join("summary.json"))?)?;
    let mut summary = SweepSummary {
        total: m.points,
        rows: m.points,
        resumed: 0,
        computed: m.points,
        complete: true,
        counts: m.counts,
        prescreen_pass_rate: m.prescreen_pass_rate,
        best: m.best,
        elapsed_s,
        path: PathBuf::new(),
        parquet_path: None,
        chapter3: m.chapter3,
    };
    job.spec.complete_summary(&mut summary);
    Ok(job_summary(summary))
}

/// Runs one job on Slurm and follows it to its end (on a blocking thread).
fn execute_slurm(job: &Job, b: &SlurmBackend) {
    use super::slurm::{SlurmState, cancel, job_state};
    let t0 = std::time::Instant::now();
    job.update_state(|s| {
        s.status = JobStatus::Running;
        s.started_at = Some(now());
    });
    let fail = |e: String| {
        tracing::error!(job = %job.id, error = %e, "slurm sweep job failed");
        keep_partial(job);
        job.update_state(|s| {
            s.status = JobStatus::Failed;
            s.error = Some(e);
            s.finished_at = Some(now());
        });
    };
    let ids = match submit_slurm(job, b) {
        Ok(ids) => ids,
        Err(e) => return fail(format!("submitting to Slurm: {e:#}")),
    };
    let shards_dir = job.dir.join("shards");
    let total = job.spec.points;
    let mut last_rows = shard_rows(&shards_dir);
    let resumed = last_rows;
    let mut errors = 0u32;
    loop {
        if job.cancel.load(Ordering::SeqCst) {
            for id in [&ids.merge, &ids.array] {
                if let Err(e) = cancel(&b.tools, id) {
                    tracing::warn!(job = %job.id, error = %e, "scancel");
                }
            }
            let rows = keep_partial(job);
            job.update_state(|s| {
                s.status = JobStatus::Cancelled;
                s.progress.done = rows.unwrap_or(s.progress.done);
                s.progress.eta_s = None;
                s.finished_at = Some(now());
            });
            return;
        }
        let rows = shard_rows(&shards_dir).min(total);
        let el = t0.elapsed().as_secs_f64().max(1e-9);
        let rate = (rows.saturating_sub(resumed)) as f64 / el;
        last_rows = last_rows.max(rows);
        job.state.send_modify(|s| {
            s.progress = JobProgress {
                done: last_rows,
                total,
                resumed,
                rate_per_s: rate,
                eta_s: (rate > 0.0).then(|| (total - last_rows) as f64 / rate),
            }
        });
        let merge = match job_state(&b.tools, &ids.merge) {
            Ok(st) => {
                errors = 0;
                st
            }
            // a controller briefly unreachable: look again, up to 20 times
            Err(e) if errors < 20 => {
                errors += 1;
                tracing::warn!(job = %job.id, error = %e, "following the Slurm jobs");
                SlurmState::Running
            }
            Err(e) => return fail(format!("following Slurm job {}: {e:#}", ids.merge)),
        };
        match merge {
            SlurmState::Pending | SlurmState::Running => {}
            SlurmState::Gone
                if job.csv_path().is_file() && job.dir.join("summary.json").is_file() =>
            {
                let summary = match merged_summary(job, t0.elapsed().as_secs_f64()) {
                    Ok(v) => v,
                    Err(e) => return fail(format!("reading the merged summary: {e:#}")),
                };
                job.update_state(|s| {
                    s.status = JobStatus::Done;
                    s.progress.done = total;
                    s.progress.eta_s = Some(0.0);
                    s.summary = summary;
                    s.finished_at = Some(now());
                });
                return;
            }
            SlurmState::Gone | SlurmState::Failed => {
                return fail(format!(
                    "Slurm job {} (merge of array {}) ended without a merged sweep ({} of {total} \
                     rows in the shards); see {}/slurm-*.out",
                    ids.merge,
                    ids.array,
                    shard_rows(&shards_dir),
                    shards_dir.display()
                ));
            }
        }
        std::thread::sleep(b.poll);
    }
}
