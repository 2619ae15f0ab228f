//! Schema-only types: the OpenAPI shapes of request fields that a handler
//! reads as raw JSON (to migrate older configurations or to accept a name
//! beside an object) before parsing them into the library types. They carry
//! are never built (serde's `untagged` is derived only for the schema to read
//! it); each mirrors exactly what its parser accepts.

use aerobat_lmi::GridFile;
use aerobat_render::ImageSize;
use aerobat_sim::ControllerConfig;
use aerobat_sim::RunConfig;
use serde::Serialize;
use utoipa::ToSchema;

/// A controller of the bake-off: a kind (`"linear"`, `"adaptive"`, … with
/// the vehicle's default gains) or a whole controller configuration.
#[derive(Serialize, ToSchema)]
#[serde(untagged)]
#[allow(dead_code)]
pub enum ControllerChoice {
    Kind(String),
    Config(Box<ControllerConfig>),
}

/// A sweep grid: a shipped grid name (`table-3-1`), grid TOML text, or the
/// grid as a JSON object with the TOML schema of docs/lmi.md.
#[derive(Serialize, ToSchema)]
#[serde(untagged)]
#[allow(dead_code)]
pub enum GridChoice {
    NameOrToml(String),
    Grid(Box<GridFile>),
}

/// A shipped preset id or a whole `RunConfig`.
#[derive(Serialize, ToSchema)]
#[serde(untagged)]
#[allow(dead_code)]
pub enum PresetChoice {
    Id(String),
    Config(Box<RunConfig>),
}

/// `"1280x720"` or `{"width": 1280, "height": 720}`.
#[derive(Serialize, ToSchema)]
#[serde(untagged)]
#[allow(dead_code)]
pub enum SizeChoice {
    Text(String),
    Size(ImageSize),
}

/// The gains of a plotted sweep point.
#[derive(ToSchema)]
#[allow(dead_code)]
pub struct PlotGains {
    /// Diagonal of `K_P`, N·m·s/rad.
    #[schema(min_items = 3, max_items = 3)]
    pub k_p: Option<[f64; 3]>,
    /// Diagonal of `K_I`, N·m·s²/rad.
    #[schema(min_items = 3, max_items = 3)]
    pub k_i: [f64; 3],
    /// `λ`, 1/s.
    pub lambda_per_s: f64,
    /// `γ`, 1/s.
    pub gamma_per_s: f64,
    /// `ω_max`, rad/s.
    pub omega_max_rad_s: Option<f64>,
}
