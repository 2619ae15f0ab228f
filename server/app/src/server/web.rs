//! The built web bundle (`web/dist`), served from the same process with an
//! SPA fallback to `index.html`; unknown `/api/...` paths get the API's JSON
//! 404 instead.

use std::path::PathBuf;

use axum::body::Body;
use axum::extract::{Request, State};
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use tower::ServiceExt;
use tower_http::services::{ServeDir, ServeFile};

use super::error::ApiError;
use super::state::AppState;

/// The web bundle to serve: `explicit` when given, else `web/dist` when it
/// exists (relative to the working directory), else none.
pub fn resolve_dir(explicit: Option<PathBuf>) -> Option<PathBuf> {
    match explicit {
        Some(d) => Some(d),
        None => {
            let d = PathBuf::from("web/dist");
            d.join("index.html").is_file().then_some(d)
        }
    }
}

/// Everything the API routes do not match.
pub async fn fallback(State(s): State<AppState>, req: Request) -> Response {
    let path = req.uri().path().to_string();
    if path == "/api" || path.starts_with("/api/") || path == "/healthz" {
        return ApiError::NoRoute(path).into_response();
    }
    match &s.web_dir {
        Some(dir) => {
            let svc = ServeDir::new(dir.as_ref())
                .append_index_html_on_directories(true)
                .fallback(ServeFile::new(dir.join("index.html")));
            match svc.oneshot(req).await {
                Ok(r) => r.map(Body::new),
                Err(e) => match e {},
            }
        }
        None => (
            StatusCode::NOT_FOUND,
            "Aerobat server: no web bundle here (build web/ into web/dist or pass --web-dir); the API is under /api, its spec at /api/openapi.json\n",
        )
            .into_response(),
    }
}
