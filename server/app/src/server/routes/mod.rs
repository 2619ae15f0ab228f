//! Routes, one module per area; each brings its own `OpenApiRouter`, so the
//! OpenAPI spec is generated from the same registrations that serve.

pub mod catalogue;
pub mod certify;
pub mod compare;
pub mod flapping;
pub mod maneuvers;
pub mod presets;
pub mod region;
pub mod render;
pub mod reproduce;
pub mod simulate;
pub mod sweeps;

use utoipa_axum::router::OpenApiRouter;

use super::state::AppState;

/// Every documented route of an area, the live WebSocket included; the
/// spec's own route ([`super::openapi::router`]) is merged beside these by
/// [`super::app`] and [`super::openapi::spec`], so this module does not
/// import the one that imports it.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .merge(catalogue::router())
        .merge(maneuvers::router())
        .merge(simulate::router())
        .merge(compare::router())
        .merge(flapping::router())
        .merge(certify::router())
        .merge(presets::router())
        .merge(region::router())
        .merge(sweeps::router())
        .merge(render::router())
        .merge(reproduce::router())
        .merge(super::live::router())
}
