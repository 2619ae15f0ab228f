//! The one cloneable context every handler gets through `State`.

use std::sync::Arc;

use aerobat_sim::RunConfig;
use serde::Serialize;
use tokio::sync::watch;
use utoipa::ToSchema;

use super::limits::{ConnectionCounter, Limits, RunPool};
use super::render::RenderService;
use super::store::PresetStore;
use super::sweeps::SweepJobs;

/// Shared server state.
#[derive(Clone)]
pub struct AppState {
    pub store: Arc<dyn PresetStore>,
    pub limits: Arc<Limits>,
    pub runs: RunPool,
    pub live_connections: ConnectionCounter,
    pub library: Arc<Vec<LibraryPreset>>,
    /// Turns true when the server starts shutting down (live sockets close).
    pub shutdown: watch::Receiver<bool>,
    /// The built web bundle, when served.
    pub web_dir: Option<Arc<std::path::PathBuf>>,
    /// Sweep jobs (`/api/sweeps`); disabled until [`AppState::with_sweeps`].
    pub sweeps: SweepJobs,
    /// The render thread and the PNG cache (thumbnails, `/api/render`).
    pub render: RenderService,
}

impl AppState {
    /// State over a store with the given limits. Returns the sender that
    /// starts the shutdown of live connections.
    pub fn new(store: Arc<dyn PresetStore>, limits: Limits) -> (AppState, watch::Sender<bool>) {
        let (tx, rx) = watch::channel(false);
        let state = AppState {
            store,
            runs: RunPool::new(&limits),
            limits: Arc::new(limits),
            live_connections: ConnectionCounter::default(),
            library: Arc::new(library()),
            shutdown: rx,
            web_dir: None,
            sweeps: SweepJobs::disabled(),
            render: RenderService::default(),
        };
        (state, tx)
    }
}

impl AppState {
    /// Serves the web bundle in `dir`.
    pub fn with_web_dir(mut self, dir: Option<std::path::PathBuf>) -> AppState {
        self.web_dir = dir.map(Arc::new);
        self
    }

    /// Serves sweep jobs from `jobs` (see [`SweepJobs::open`]).
    pub fn with_sweeps(mut self, jobs: SweepJobs) -> AppState {
        self.sweeps = jobs;
        self
    }
}

/// One shipped preset of `assets/presets/`.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct LibraryPreset {
    /// The file stem, e.g. `triple-flip`.
    pub id: String,
    pub title: String,
    pub description: String,
    /// A `RunConfig`.
    pub config: RunConfig,
}

/// The shipped presets, compiled in so one binary is the whole app (a test
/// checks this list against the directory).
pub const LIBRARY_FILES: &[(&str, &str)] = &[
    (
        "triple-flip",
        include_str!("../../../../assets/presets/triple-flip.json"),
    ),
    (
        "flip1-b1",
        include_str!("../../../../assets/presets/flip1-b1.json"),
    ),
    (
        "flip2-b1",
        include_str!("../../../../assets/presets/flip2-b1.json"),
    ),
    (
        "flip3-b1",
        include_str!("../../../../assets/presets/flip3-b1.json"),
    ),
    (
        "flip1-45",
        include_str!("../../../../assets/presets/flip1-45.json"),
    ),
    (
        "flip2-45",
        include_str!("../../../../assets/presets/flip2-45.json"),
    ),
    (
        "flip3-45",
        include_str!("../../../../assets/presets/flip3-45.json"),
    ),
    (
        "mixed-flip",
        include_str!("../../../../assets/presets/mixed-flip.json"),
    ),
    (
        "cobra",
        include_str!("../../../../assets/presets/cobra.json"),
    ),
];

/// Parses the shipped presets (one that fails to parse is logged and skipped).
pub fn library() -> Vec<LibraryPreset> {
    LIBRARY_FILES
        .iter()
        .filter_map(
            |(id, text)| match aerobat_analysis::config::parse_text(text) {
                Ok(config) => Some(LibraryPreset {
                    id: (*id).to_string(),
                    title: config.title.clone(),
                    description: config.description.clone(),
                    config,
                }),
                Err(e) => {
                    tracing::error!(preset = id, error = %e, "shipped preset does not load");
                    None
                }
            },
        )
        .collect()
}
