//! `aerobat serve`: the HTTP and WebSocket API over the simulator (axum on
//! tokio), the presets store (SQLite by default, PostgreSQL when
//! `DATABASE_URL` says so), and the built web bundle. See docs/API.md for
//! the contract and docs/server.md for running and testing it.
//!
//! Layout: [`routes`] (one module per area), [`live`] (WebSocket),
//! [`error`] (the one error type), [`extract`] (extractors with that error
//! shape), [`limits`] (run pool, rates), [`store`] (presets), [`state`],
//! [`openapi`], [`web`], [`sweeps`] (sweep jobs), [`binary`] (the live
//! socket's result frames), [`render`] (the render thread and PNG cache of
//! thumbnails). The domain glue (configuration parsing, certificates, the
//! sweep's simulate hook, [`compact`] runs, excitation figures) is
//! `aerobat-analysis`, shared with the CLI; this module imports neither
//! `crate::cli` nor `crate::commands`.

pub mod binary;
pub mod error;
pub mod extract;
pub mod limits;
pub mod live;
pub mod live_messages;
pub mod openapi;
pub mod render;
pub mod routes;
pub mod schema;
pub mod schema_ranges;
pub mod schema_tags;
pub mod slurm;
pub mod state;
pub mod store;
pub mod sweeps;
pub mod web;

use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use axum::Router;
use axum::extract::DefaultBodyLimit;
use tower_http::compression::CompressionLayer;
use tower_http::trace::{DefaultMakeSpan, DefaultOnResponse, TraceLayer};
use tracing::Level;
use utoipa::OpenApi;
use utoipa_axum::router::OpenApiRouter;

pub use error::{ApiError, ApiResult};
pub use limits::Limits;
pub use state::AppState;

/// Downsampled runs ([`aerobat_analysis::compact`]), as the live socket sends them.
pub use aerobat_analysis::compact;

/// Log line format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LogFormat {
    Text,
    Json,
}

/// `aerobat serve`.
#[derive(Debug, Clone, clap::Args)]
pub struct ServeArgs {
    /// Address to listen on.
    #[arg(long, env = "AEROBAT_ADDR", default_value = "127.0.0.1:8080")]
    pub addr: SocketAddr,
    /// Directory of the embedded SQLite database (created if needed).
    #[arg(long, env = "AEROBAT_DATA_DIR", default_value = "./data")]
    pub data_dir: PathBuf,
    /// Built web bundle to serve (default: web/dist when it exists).
    #[arg(long, env = "AEROBAT_WEB_DIR")]
    pub web_dir: Option<PathBuf>,
    /// postgres://... to store presets in PostgreSQL (default: SQLite under --data-dir).
    #[arg(long, env = "DATABASE_URL", hide_env_values = true)]
    pub database_url: Option<String>,
    /// Log format on standard error (filter with RUST_LOG).
    #[arg(long, env = "AEROBAT_LOG_FORMAT", value_enum, default_value = "text")]
    pub log_format: LogFormat,
    /// Simulations running at once (default: the CPU count).
    #[arg(long, env = "AEROBAT_MAX_RUNNING")]
    pub max_running: Option<usize>,
    /// Runs admitted at once, running or waiting.
    #[arg(long, env = "AEROBAT_MAX_IN_FLIGHT", default_value_t = 64)]
    pub max_in_flight: usize,
    /// Runs admitted at once per client address (HTTP).
    #[arg(long, env = "AEROBAT_MAX_RUNS_PER_CLIENT", default_value_t = 4)]
    pub max_runs_per_client: usize,
    /// Sweep jobs running at once.
    #[arg(long, env = "AEROBAT_MAX_SWEEPS_RUNNING", default_value_t = 1)]
    pub max_sweeps_running: usize,
    /// Sweep jobs waiting beyond the running ones (more: 429).
    #[arg(long, env = "AEROBAT_MAX_SWEEPS_QUEUED", default_value_t = 2)]
    pub max_sweeps_queued: usize,
    /// Most points in one sweep job.
    #[arg(long, env = "AEROBAT_MAX_SWEEP_POINTS", default_value_t = 1_000_000)]
    pub max_sweep_points: u64,
    /// Worker threads of a running sweep (default: the CPU count).
    #[arg(long, env = "AEROBAT_SWEEP_THREADS")]
    pub sweep_threads: Option<usize>,
    /// Where sweep jobs run: in this process, or as Slurm job arrays
    /// (sbatch, squeue, sacct on PATH; the data directory on a file system
    /// the nodes share).
    #[arg(
        long,
        env = "AEROBAT_SWEEP_BACKEND",
        value_enum,
        default_value = "in-process"
    )]
    pub sweep_backend: SweepBackendArg,
    /// Slurm backend: array tasks per sweep job (1 to 100000).
    #[arg(long, env = "AEROBAT_SLURM_SHARDS", default_value_t = 4)]
    pub slurm_shards: u32,
    /// Slurm backend: partition.
    #[arg(long, env = "AEROBAT_SLURM_PARTITION")]
    pub slurm_partition: Option<String>,
    /// Slurm backend: time limit of each task (e.g. 02:00:00).
    #[arg(long, env = "AEROBAT_SLURM_TIME")]
    pub slurm_time: Option<String>,
    /// Slurm backend: CPUs per task (1 to 256).
    #[arg(long, env = "AEROBAT_SLURM_CPUS_PER_TASK", default_value_t = 1)]
    pub slurm_cpus_per_task: u32,
    /// Slurm backend: directory of sbatch, squeue, sacct and scancel
    /// (default: PATH).
    #[arg(long, env = "AEROBAT_SLURM_BIN_DIR")]
    pub slurm_bin_dir: Option<PathBuf>,
    /// Slurm backend: seconds between two looks at squeue.
    #[arg(long, env = "AEROBAT_SLURM_POLL_S", default_value_t = 5.0)]
    pub slurm_poll_s: f64,
}

/// `--sweep-backend`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SweepBackendArg {
    InProcess,
    Slurm,
}

/// The whole application router over `state`: the API, its spec, and the
/// web bundle (or a JSON 404 under `/api`).
pub fn app(state: AppState) -> Router {
    let (api, _spec) = OpenApiRouter::with_openapi(openapi::ApiDoc::openapi())
        .merge(routes::router())
        .merge(openapi::router())
        .split_for_parts();
    let body_limit = state.limits.body_bytes;
    api.method_not_allowed_fallback(|| async { ApiError::MethodNotAllowed })
        .fallback(web::fallback)
        .with_state(state)
        .layer(DefaultBodyLimit::max(body_limit))
        .layer(CompressionLayer::new())
        .layer(
            TraceLayer::new_for_http()
                .make_span_with(DefaultMakeSpan::new().level(Level::INFO))
                .on_response(DefaultOnResponse::new().level(Level::INFO)),
        )
}

fn init_tracing(format: LogFormat) {
    use tracing_subscriber::EnvFilter;
    let filter =
        EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("info,sqlx=warn"));
    // Colour only on a terminal: a log written to a file or a pipe is plain text.
    let ansi = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let b = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_ansi(ansi)
        .with_writer(std::io::stderr);
    let _ = match format {
        LogFormat::Text => b.try_init(),
        LogFormat::Json => b.json().flatten_event(true).try_init(),
    };
}

/// Resolves on SIGTERM or ctrl-c.
async fn shutdown_signal() {
    let ctrl_c = async {
        if tokio::signal::ctrl_c().await.is_err() {
            std::future::pending::<()>().await;
        }
    };
    #[cfg(unix)]
    let term = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    tokio::select! {
        _ = ctrl_c => {},
        _ = term => {},
    }
}

/// Runs the server until SIGTERM or ctrl-c, then shuts down gracefully
/// (live sockets are closed, requests in progress finish, 10 s at most).
pub async fn serve(args: ServeArgs) -> anyhow::Result<()> {
    init_tracing(args.log_format);
    let store = store::open(args.database_url.as_deref(), &args.data_dir).await?;
    let backend = store::PresetStore::backend(&store);
    let mut limits = Limits {
        runs_in_flight: args.max_in_flight,
        runs_per_client: args.max_runs_per_client,
        ..Limits::default()
    };
    if let Some(n) = args.max_running {
        limits.runs_running = n;
    }
    let web_dir = web::resolve_dir(args.web_dir.clone());
    let (state, stop_live) = AppState::new(Arc::new(store.clone()), limits.clone());
    // The renderer is created on first use (its thread logs the adapter, or
    // the missing driver package); shutdown stops it before exit.
    let render = state.render.clone();
    let mut sweep_limits = sweeps::SweepLimits {
        running: args.max_sweeps_running.max(1),
        queued: args.max_sweeps_queued,
        max_points: args.max_sweep_points,
        ..sweeps::SweepLimits::default()
    };
    if let Some(n) = args.sweep_threads {
        sweep_limits.threads = n.clamp(1, 256);
    }
    if args.sweep_backend == SweepBackendArg::Slurm {
        if !(1..=100_000).contains(&args.slurm_shards) {
            anyhow::bail!(
                "--slurm-shards: {} is not allowed (allowed: 1 to 100000)",
                args.slurm_shards
            );
        }
        if !(1..=256).contains(&args.slurm_cpus_per_task) {
            anyhow::bail!(
                "--slurm-cpus-per-task: {} is not allowed (allowed: 1 to 256)",
                args.slurm_cpus_per_task
            );
        }
        if !(args.slurm_poll_s.is_finite() && (0.1..=3600.0).contains(&args.slurm_poll_s)) {
            anyhow::bail!(
                "--slurm-poll-s: {} is not allowed (allowed: 0.1 to 3600)",
                args.slurm_poll_s
            );
        }
        sweep_limits.backend = sweeps::SweepBackend::Slurm(sweeps::SlurmBackend {
            aerobat: std::env::current_exe()
                .map_err(|e| anyhow::anyhow!("finding this binary for the Slurm tasks: {e}"))?,
            shards: args.slurm_shards,
            partition: args.slurm_partition.clone(),
            time: args.slurm_time.clone(),
            cpus_per_task: args.slurm_cpus_per_task,
            poll: Duration::from_secs_f64(args.slurm_poll_s),
            tools: slurm::SlurmTools {
                bin_dir: args.slurm_bin_dir.clone(),
            },
        });
    }
    let jobs = sweeps::SweepJobs::open(&args.data_dir, sweep_limits)?;
    let router = app(state.with_web_dir(web_dir.clone()).with_sweeps(jobs));
    let listener = tokio::net::TcpListener::bind(args.addr)
        .await
        .map_err(|e| anyhow::anyhow!("binding --addr {}: {e}", args.addr))?;
    let addr = listener.local_addr()?;
    tracing::info!(
        %addr,
        database = backend,
        web_dir = ?web_dir,
        runs_running = limits.runs_running,
        runs_in_flight = limits.runs_in_flight,
        "aerobat serve listening"
    );
    // One line on stdout for scripts and tests that bind port 0.
    println!("aerobat serve: listening on http://{addr}");
    let (signalled_tx, mut signalled) = tokio::sync::watch::channel(false);
    let server = axum::serve(
        listener,
        router.into_make_service_with_connect_info::<SocketAddr>(),
    )
    .with_graceful_shutdown(async move {
        shutdown_signal().await;
        tracing::info!("shutting down");
        let _ = stop_live.send(true);
        let _ = signalled_tx.send(true);
    });
    tokio::select! {
        r = server => r.map_err(|e| anyhow::anyhow!("server: {e}"))?,
        _ = async {
            let _ = signalled.wait_for(|v| *v).await;
            tokio::time::sleep(Duration::from_secs(10)).await;
        } => tracing::warn!("connections still open after 10 s: stopping anyway"),
    }
    store.pool().close().await;
    render.shutdown(Duration::from_secs(30)).await;
    tracing::info!("stopped");
    Ok(())
}
