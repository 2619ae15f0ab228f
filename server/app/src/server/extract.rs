//! Extractors whose rejections have the API's error shape: a JSON body
//! whose serde errors name the field path (400 for malformed JSON, 422 for a
//! field of the wrong type, 413 for a body over the limit), path and query
//! wrappers, and the client's address for per-client limits.

use std::net::{IpAddr, SocketAddr};

use aerobat_sim::{FieldError, RunConfig};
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

/// Deserializes a JSON value into `T`, errors naming the field path.
pub fn from_value<T: DeserializeOwned>(v: Value) -> Result<T, FieldError> {
    serde_path_to_error::deserialize(v).map_err(|e| {
        let path = e.path().to_string();
        data_error(&path, &e.into_inner().to_string())
    })
}

/// Builds a field error from serde's message at `path`.
fn data_error(path: &str, msg: &str) -> FieldError {
    let mut field = if path == "." {
        String::new()
    } else {
        path.to_string()
    };
    // serde data messages without line info: strip " at line L column C".
    let msg = msg.split(" at line ").next().unwrap_or(msg).to_string();
    let named = msg.split('`').nth(1).map(str::to_string);
    if msg.starts_with("missing field") || msg.starts_with("unknown field") {
        // The path names the unknown field already; a missing one is named
        // in the message only.
        if msg.starts_with("missing field")
            && let Some(n) = &named
        {
            field = if field.is_empty() {
                n.clone()
            } else {
                format!("{field}.{n}")
            };
        }
        let allowed = if msg.starts_with("missing field") {
            "a value (the field is required)".to_string()
        } else {
            msg.split(", expected ")
                .nth(1)
                .map(|s| s.to_string())
                .unwrap_or_else(|| "no such field".into())
        };
        let value = if msg.starts_with("missing field") {
            "(missing)"
        } else {
            "(unknown field)"
        };
        return FieldError::new(or_document(field), value, allowed);
    }
    if msg.contains("untagged enum VehicleSpec") {
        return FieldError::new(
            or_document(field),
            "(neither an id nor a vehicle file)",
            format!(
                "a shipped vehicle id ({}) or a complete vehicle file",
                aerobat_sim::vehicle::builtin_ids().join(", ")
            ),
        );
    }
    let (value, allowed) = match msg.split_once(", expected ") {
        Some((v, a)) => (v.to_string(), a.to_string()),
        None => (msg.clone(), "(see message)".to_string()),
    };
    FieldError::new(or_document(field), value, allowed)
}

fn or_document(field: String) -> String {
    if field.is_empty() {
        "(document)".into()
    } else {
        field
    }
}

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

/// Parses a run configuration inside a request (migrating older schema
/// versions first) and checks every field; errors are prefixed by `prefix`.
pub fn parse_config(mut v: Value, prefix: &str) -> Result<RunConfig, FieldError> {
    aerobat_sim::migrate_config(&mut v).map_err(|e| nest(e, prefix))?;
    let cfg: RunConfig = from_value(v).map_err(|e| nest(e, prefix))?;
    cfg.resolve().map_err(|e| nest(e, prefix))?;
    Ok(cfg)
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
