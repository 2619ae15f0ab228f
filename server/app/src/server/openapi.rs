//! The OpenAPI 3 document, generated from the handlers' annotations and the
//! same router registrations that serve them (utoipa-axum), at
//! `/api/openapi.json`.

use std::sync::LazyLock;

use axum::http::header;
use axum::response::{IntoResponse, Response};
use utoipa::openapi::security::{HttpAuthScheme, HttpBuilder, SecurityScheme};
use utoipa::{Modify, OpenApi};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use super::state::AppState;

#[derive(OpenApi)]
#[openapi(
    info(
        title = "Aerobat API",
        description = "Simulation, feasibility, live re-simulation and shared presets of Aerobat. \
                       Errors: `{\"error\": {status, code, message, field?, value?, allowed?}}`. \
                       The WebSocket messages are the components `LiveRequest` and `LiveReply` \
                       (`/api/live`) and `SweepEvent` (`/api/sweeps/{id}/events`); docs/API.md \
                       describes the protocols."
    ),
    modifiers(&OwnerToken),
    // The WebSocket messages: no HTTP operation names them as a body.
    components(schemas(
        super::live_messages::LiveRequest,
        super::live_messages::LiveReply,
        super::routes::sweeps::SweepEvent
    )),
    tags(
        (name = "catalogue", description = "Vehicles, shipped presets, controllers"),
        (name = "maneuvers", description = "Feasibility and reference profiles"),
        (name = "simulation", description = "Whole runs"),
        (name = "flapping", description = "Insect-scale flapping-wing robots (Chapter 6): catalogue, presets and runs (simulations; no certificate applies)"),
        (name = "certificates", description = "Stability certificates and the bounds they imply (bounds, not simulations)"),
        (name = "live", description = "Live re-simulation (WebSocket)"),
        (name = "presets", description = "Shared presets with immutable revisions"),
        (name = "sweeps", description = "Gain-optimizer sweeps over a grid (Chapter 3) as server jobs"),
        (name = "meta", description = "This document")
    )
)]
pub struct ApiDoc;

struct OwnerToken;

impl Modify for OwnerToken {
    fn modify(&self, openapi: &mut utoipa::openapi::OpenApi) {
        let components = openapi.components.get_or_insert_with(Default::default);
        components.add_security_scheme(
            "owner_token",
            SecurityScheme::Http(
                HttpBuilder::new()
                    .scheme(HttpAuthScheme::Bearer)
                    .description(Some("The owner token returned when the preset was created"))
                    .build(),
            ),
        );
    }
}

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(openapi_json))
}

/// The whole API as an OpenAPI document (built from the routes and this
/// document's own route, as [`super::app`] merges them).
pub fn spec() -> utoipa::openapi::OpenApi {
    let (_, api) = OpenApiRouter::<AppState>::with_openapi(ApiDoc::openapi())
        .merge(super::routes::router())
        .merge(router())
        .split_for_parts();
    api
}

/// The document as JSON with the tagged variants closed
/// ([`super::schema_tags`]) and the settings' ranges and units
/// ([`super::schema_ranges`]): what `/api/openapi.json` serves and
/// `aerobat openapi` prints.
pub fn spec_json() -> serde_json::Value {
    let mut doc = serde_json::to_value(spec()).unwrap_or_default();
    super::schema_tags::inline_tagged_variants(&mut doc);
    super::schema_ranges::add_ranges(&mut doc);
    doc
}

static SPEC_JSON: LazyLock<String> =
    LazyLock::new(|| serde_json::to_string(&spec_json()).unwrap_or_else(|_| "{}".to_string()));

/// This OpenAPI 3 document.
#[utoipa::path(get, path = "/api/openapi.json", tag = "meta",
    responses((status = 200, description = "The OpenAPI 3 document", body = Object)))]
pub async fn openapi_json() -> Response {
    (
        [(header::CONTENT_TYPE, "application/json")],
        SPEC_JSON.as_str(),
    )
        .into_response()
}
