//! The one HTTP error type: every handler returns `Result<_, ApiError>` and
//! [`ApiError::status`] alone decides the status code. Internal errors are
//! logged with their cause and answered with a generic message; bad input is
//! never a 500.

use aerobat_sim::FieldError;
use axum::Json;
use axum::extract::rejection::{JsonRejection, PathRejection, QueryRejection};
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::Serialize;
use utoipa::ToSchema;

use super::store::StoreError;

/// Result alias of the handlers.
pub type ApiResult<T> = Result<T, ApiError>;

/// Every way a request can fail.
#[derive(Debug, thiserror::Error)]
pub enum ApiError {
    /// Malformed JSON, query or header (400).
    #[error("{message}")]
    BadRequest { code: &'static str, message: String },
    /// No owner token given (401).
    #[error("this needs the preset's owner token: Authorization: Bearer <owner_token>")]
    Unauthorized,
    /// The owner token does not match (403).
    #[error("the owner token does not match this preset")]
    Forbidden,
    /// Unknown id (404).
    #[error("{0} not found")]
    NotFound(String),
    /// No route for this path (404).
    #[error("no route for {0}")]
    NoRoute(String),
    /// The path exists, the method does not (405).
    #[error("method not allowed here")]
    MethodNotAllowed,
    /// Revision conflict (409).
    #[error("{message}")]
    Conflict { code: &'static str, message: String },
    /// Body or run too large (413).
    #[error("{message}")]
    TooLarge {
        message: String,
        field: Option<FieldError>,
    },
    /// A field out of range or of the wrong shape (422).
    #[error("{0}")]
    Invalid(FieldError),
    /// Too many runs in flight or messages per second (429).
    #[error("{message}")]
    TooMany { message: String, retry_after_s: u64 },
    /// A subsystem is unavailable (503).
    #[error("{0}")]
    Unavailable(String),
    /// A bug or an infrastructure failure (500); the cause is logged only.
    #[error("internal error")]
    Internal(anyhow::Error),
}

/// The JSON error body: `{"error": {...}}`.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct ErrorBody {
    pub error: ErrorDetail,
}

/// One error, with the field at fault when there is one.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct ErrorDetail {
    /// The HTTP status code (repeated so WebSocket errors carry it too).
    pub status: u16,
    /// Machine-readable code, e.g. `invalid_field`, `malformed_json`.
    pub code: String,
    /// Human-readable message.
    pub message: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub field: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub value: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub allowed: Option<String>,
}

impl ApiError {
    pub fn bad_request(code: &'static str, message: impl Into<String>) -> Self {
        ApiError::BadRequest {
            code,
            message: message.into(),
        }
    }

    pub fn internal(e: impl Into<anyhow::Error>) -> Self {
        ApiError::Internal(e.into())
    }

    /// A 422 naming a field.
    pub fn field(
        field: impl Into<String>,
        value: impl ToString,
        allowed: impl Into<String>,
    ) -> Self {
        ApiError::Invalid(FieldError::new(field, value, allowed))
    }

    /// The status code of this error (the only place that decides it).
    pub fn status(&self) -> StatusCode {
        match self {
            ApiError::BadRequest { .. } => StatusCode::BAD_REQUEST,
            ApiError::Unauthorized => StatusCode::UNAUTHORIZED,
            ApiError::Forbidden => StatusCode::FORBIDDEN,
            ApiError::NotFound(_) | ApiError::NoRoute(_) => StatusCode::NOT_FOUND,
            ApiError::MethodNotAllowed => StatusCode::METHOD_NOT_ALLOWED,
            ApiError::Conflict { .. } => StatusCode::CONFLICT,
            ApiError::TooLarge { .. } => StatusCode::PAYLOAD_TOO_LARGE,
            ApiError::Invalid(_) => StatusCode::UNPROCESSABLE_ENTITY,
            ApiError::TooMany { .. } => StatusCode::TOO_MANY_REQUESTS,
            ApiError::Unavailable(_) => StatusCode::SERVICE_UNAVAILABLE,
            ApiError::Internal(_) => StatusCode::INTERNAL_SERVER_ERROR,
        }
    }

    fn code(&self) -> &'static str {
        match self {
            ApiError::BadRequest { code, .. } | ApiError::Conflict { code, .. } => code,
            ApiError::Unauthorized => "missing_token",
            ApiError::Forbidden => "wrong_token",
            ApiError::NotFound(_) => "not_found",
            ApiError::NoRoute(_) => "no_route",
            ApiError::MethodNotAllowed => "method_not_allowed",
            ApiError::TooLarge { .. } => "too_large",
            ApiError::Invalid(_) => "invalid_field",
            ApiError::TooMany { .. } => "too_many_requests",
            ApiError::Unavailable(_) => "unavailable",
            ApiError::Internal(_) => "internal",
        }
    }

    /// The JSON body (also sent in WebSocket `error` messages).
    pub fn body(&self) -> ErrorBody {
        let field = match self {
            ApiError::Invalid(f) => Some(f),
            ApiError::TooLarge { field, .. } => field.as_ref(),
            _ => None,
        };
        ErrorBody {
            error: ErrorDetail {
                status: self.status().as_u16(),
                code: self.code().to_string(),
                message: self.to_string(),
                field: field.map(|f| f.field.clone()),
                value: field.map(|f| f.value.clone()),
                allowed: field.map(|f| f.allowed.clone()),
            },
        }
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        if let ApiError::Internal(e) = &self {
            tracing::error!(error = ?e, "internal error");
        }
        let status = self.status();
        let retry = match &self {
            ApiError::TooMany { retry_after_s, .. } => Some(*retry_after_s),
            _ => None,
        };
        let mut resp = (status, Json(self.body())).into_response();
        if let Some(s) = retry
            && let Ok(v) = HeaderValue::from_str(&s.to_string())
        {
            resp.headers_mut().insert(header::RETRY_AFTER, v);
        }
        resp
    }
}

impl From<FieldError> for ApiError {
    fn from(e: FieldError) -> Self {
        ApiError::Invalid(e)
    }
}

impl From<StoreError> for ApiError {
    fn from(e: StoreError) -> Self {
        match e {
            StoreError::NotFound => ApiError::NotFound("preset".into()),
            StoreError::WrongToken => ApiError::Forbidden,
            StoreError::Conflict { current } => ApiError::Conflict {
                code: "revision_conflict",
                message: format!(
                    "If-Match names another revision: the current revision is {current}"
                ),
            },
            StoreError::Db(e) => ApiError::internal(e),
        }
    }
}

impl From<PathRejection> for ApiError {
    fn from(e: PathRejection) -> Self {
        ApiError::bad_request("malformed_path", e.body_text())
    }
}

impl From<QueryRejection> for ApiError {
    fn from(e: QueryRejection) -> Self {
        ApiError::bad_request("malformed_query", e.body_text())
    }
}

impl From<JsonRejection> for ApiError {
    fn from(e: JsonRejection) -> Self {
        if e.status() == StatusCode::PAYLOAD_TOO_LARGE {
            ApiError::TooLarge {
                message: "request body too large".into(),
                field: None,
            }
        } else {
            ApiError::bad_request("malformed_json", e.body_text())
        }
    }
}
