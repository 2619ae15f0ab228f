//! Extractors whose rejections have the API's error shape: a JSON body
//! whose serde errors name the field path (400 for malformed JSON, 422 for a
//! field of the wrong type, 413 for a body over the limit), path and query
//! wrappers, and the client's address for per-client limits.

use std::net::{IpAddr, SocketAddr};

use aerobat_sim::{FieldError, ResolvedConfig, RunConfig};
use axum::body::Bytes;
use axum::extract::{ConnectInfo, FromRequest, FromRequestParts, Request};
use axum::http::StatusCode;
use axum::http::request::Parts;
use serde::de::DeserializeOwned;
use serde_json::Value;

use super::error::ApiError;

/// A JSON body; rejections are [`ApiError`]s naming the field.
#[derive(Debug, Clone)]
pub struct ApiJson<T>(pub T);

impl<S, T> FromRequest<S> for ApiJson<T>
where
    S: Send + Sync,
    T: DeserializeOwned,
{
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &S) -> Result<Self, Self::Rejection> {
        let bytes = Bytes::from_request(req, state).await.map_err(|e| {
            if e.status() == StatusCode::PAYLOAD_TOO_LARGE {
                ApiError::TooLarge {
                    message: "request body too large".into(),
                    field: None,
                }
            } else {
                ApiError::bad_request("malformed_body", e.body_text())
            }
        })?;
        parse_json(&bytes).map(ApiJson)
    }
}

/// Parses JSON text into `T`: 400 for a syntax error, 422 naming the field
/// for a value of the wrong shape.
pub fn parse_json<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, ApiError> {
    // Syntax first (400), then shape (422), so malformed JSON is never
    // reported as a missing field.
    let v: Value = serde_json::from_slice(bytes)
        .map_err(|e| ApiError::bad_request("malformed_json", format!("malformed JSON: {e}")))?;
    from_value(v).map_err(ApiError::Invalid)
}

/// Deserializes a JSON value into `T`, errors naming the field path (the
/// configuration parser's, [`aerobat_analysis::config::from_value`]).
pub use aerobat_analysis::config::from_value;

/// Prefixes a field error with `parent`; an error about the whole
/// document becomes an error about `parent` itself.
pub fn nest(e: FieldError, parent: &str) -> FieldError {
    if e.field == "(document)" {
        FieldError {
            field: parent.to_string(),
            ..e
        }
    } else {
        e.within(parent)
    }
}

/// Parses a run configuration inside a request and resolves it, once, by
/// the parser the CLI uses too ([`aerobat_analysis::config::load`]: older
/// schema versions migrated, every field checked); errors are prefixed by
/// `prefix`.
pub fn parse_config(v: Value, prefix: &str) -> Result<ResolvedConfig, FieldError> {
    aerobat_analysis::config::load(v).map_err(|e| nest(e, prefix))
}

/// Parses a run configuration inside a request without resolving it
/// ([`aerobat_analysis::config::parse`]), for a route that changes it (a
/// request's plant, sensors or telemetry rate) and then resolves the changed
/// configuration once; errors are prefixed by `prefix`.
pub fn parse_unresolved(v: Value, prefix: &str) -> Result<RunConfig, FieldError> {
    aerobat_analysis::config::parse(v).map_err(|e| nest(e, prefix))
}

/// `axum::extract::Path` with the API's error shape.
#[derive(Debug, FromRequestParts)]
#[from_request(via(axum::extract::Path), rejection(ApiError))]
pub struct ApiPath<T>(pub T);

/// `axum::extract::Query` with the API's error shape.
#[derive(Debug, FromRequestParts)]
#[from_request(via(axum::extract::Query), rejection(ApiError))]
pub struct ApiQuery<T>(pub T);

/// The client's IP address (from the connection), when known: the key of
/// the per-client limits. Tests driving the router with `oneshot` may insert
/// a `ConnectInfo<SocketAddr>` to act as a client.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ClientAddr(pub Option<IpAddr>);

impl<S: Send + Sync> FromRequestParts<S> for ClientAddr {
    type Rejection = std::convert::Infallible;

    async fn from_request_parts(parts: &mut Parts, _state: &S) -> Result<Self, Self::Rejection> {
        Ok(ClientAddr(
            parts
                .extensions
                .get::<ConnectInfo<SocketAddr>>()
                .map(|c| c.0.ip()),
        ))
    }
}
