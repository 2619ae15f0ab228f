//! Routes, one module per area; each brings its own `OpenApiRouter`, so the
//! OpenAPI spec is generated from the same registrations that serve.

pub mod catalogue;
pub mod certify;
pub mod compare;
pub mod maneuvers;
pub mod presets;
pub mod render;
pub mod simulate;
pub mod sweeps;

use utoipa_axum::router::OpenApiRouter;

use super::state::AppState;

/// Every documented route (the live WebSocket and the spec included).
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .merge(catalogue::router())
        .merge(maneuvers::router())
        .merge(simulate::router())
        .merge(compare::router())
        .merge(certify::router())
        .merge(presets::router())
        .merge(sweeps::router())
        .merge(render::router())
        .merge(super::live::router())
        .merge(super::openapi::router())
}
