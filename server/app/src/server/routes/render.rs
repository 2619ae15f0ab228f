//! Pictures of runs: `GET /api/presets/{id}/thumbnail.png` and
//! `POST /api/render` (issue 7). The run is simulated on the bounded pool
//! of blocking threads, drawn on the render thread (see
//! [`crate::server::render`]) and cached by a hash of what determines the
//! picture: the resolved configuration, the render options and the server
//! version. The hash is the `ETag`; `If-None-Match` with it answers 304
//! without rendering.

use aerobat_render::{
    CameraPreset, CameraSpec, ColorBy, FrameRequest, ImageSize, Layers, POSES_RANGE, RenderError,
    TimelapseRequest,
};
use aerobat_sim::{ResolvedConfig, RunConfig};
use axum::body::{Body, Bytes};
use axum::extract::State;
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::response::Response;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use sha2::{Digest, Sha256};
use utoipa::{IntoParams, ToSchema};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use crate::server::error::{ApiError, ApiResult, ErrorBody};
use crate::server::extract::{ApiJson, ApiPath, ApiQuery, ClientAddr, from_value, parse_config};
use crate::server::state::AppState;
use crate::server::store::valid_id;

/// Response header saying whether the PNG came from the cache (`hit`) or was rendered (`miss`).
pub const CACHE_HEADER: &str = "x-aerobat-cache";

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(preset_thumbnail))
        .routes(routes!(render))
}

/// Query of `GET /api/presets/{id}/thumbnail.png`.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
#[serde(deny_unknown_fields)]
pub struct ThumbnailQuery {
    /// `WIDTHxHEIGHT`, 320x180 to 3840x2160 (default 320x180).
    pub size: Option<String>,
    /// side | oblique | top | follow (default oblique).
    pub camera: Option<String>,
    /// time | e_omega | phase (default time).
    pub color_by: Option<String>,
}

/// Body of `POST /api/render`: what to fly (`config` or `preset`) and how to draw it.
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct RenderBody {
    /// A `RunConfig` to simulate (give this or `preset`).
    #[schema(value_type = Option<aerobat_sim::RunConfig>)]
    pub config: Option<Value>,
    /// A stored preset's id or a shipped preset's id (e.g. `triple-flip`).
    pub preset: Option<String>,
    /// Revision of the stored preset (default: the current one).
    pub revision: Option<i64>,
    /// `"1280x720"` or `{"width": 1280, "height": 720}`; 320x180 to 3840x2160 (default 1280x720).
    #[schema(value_type = Option<crate::server::schema::SizeChoice>)]
    pub size: Option<Value>,
    /// `"side" | "oblique" | "top" | "follow"` or `{"eye_world_m", "target_world_m", "up_world"?, "vfov_deg"?}`
    /// (default oblique for a frame, side for a time-lapse).
    #[schema(value_type = Option<aerobat_render::CameraSpec>)]
    pub camera: Option<Value>,
    /// time | e_omega | phase (default time).
    pub color_by: Option<String>,
    /// `{"grid", "trajectory", "vehicle", "thrust", "body_axes", "legend"}` booleans (all true by default).
    #[schema(value_type = Option<aerobat_render::Layers>)]
    pub layers: Option<Value>,
    /// A single frame with the vehicle at this time, s (default: the last sample).
    pub t_s: Option<f64>,
    /// A time-lapse of this many evenly spaced poses (1 to 64) instead of one frame.
    pub timelapse: Option<u32>,
    /// First time-lapse pose, s (default: start of the run).
    pub start_s: Option<f64>,
    /// Last time-lapse pose, s (default: end of the run).
    pub end_s: Option<f64>,
    /// Vehicle drawn this many times its size (1 to 200; default: chosen to be visible).
    pub vehicle_scale: Option<f64>,
}

/// What is drawn (serialised into the cache key).
#[derive(Debug, Clone, Copy, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
enum Picture {
    Frame(FrameRequest),
    Timelapse(TimelapseRequest),
}

/// A render error as an API error (field names as in the request).
fn api_error(e: RenderError) -> ApiError {
    match e {
        RenderError::BadField {
            field,
            value,
            allowed,
        } => {
            let field = if field == "poses" { "timelapse" } else { field };
            ApiError::field(field, value, allowed)
        }
        RenderError::BadRun(m) => ApiError::field("config", "(the simulated run)", m),
        e @ (RenderError::NoAdapter { .. } | RenderError::Device { .. }) => {
            ApiError::Unavailable(e.to_string())
        }
        e @ (RenderError::Gpu(_) | RenderError::Png(_)) => ApiError::internal(e),
    }
}

fn parse_size(text: &str) -> ApiResult<ImageSize> {
    text.parse().map_err(api_error)
}

/// The configuration of a shipped (`triple-flip`) or stored preset.
async fn preset_config(s: &AppState, id: &str, revision: Option<i64>) -> ApiResult<ResolvedConfig> {
    if let Some(p) = s.library.iter().find(|p| p.id == id) {
        if let Some(r) = revision
            && r != 1
        {
            return Err(ApiError::field(
                "revision",
                r,
                "1 (shipped presets have one revision)",
            ));
        }
        return Ok(p.config.resolve().map_err(|e| e.within("config"))?);
    }
    if !valid_id(id) {
        return Err(ApiError::NotFound("preset".into()));
    }
    let row = s.store.get(id, revision).await?;
    let v: Value = serde_json::from_str(&row.content.config_json).map_err(ApiError::internal)?;
    parse_config(v, "config").map_err(|e| {
        ApiError::internal(anyhow::anyhow!(
            "stored preset {id} revision {} does not load: {e}",
            row.revision
        ))
    })
}

/// The content hash of a picture: hex SHA-256 of the canonical JSON of the
/// configuration, the request and the server version.
fn content_key(cfg: &RunConfig, pic: &Picture) -> ApiResult<String> {
    let canonical = serde_json::to_vec(&serde_json::json!({
        "aerobat": env!("CARGO_PKG_VERSION"),
        "config": cfg,
        "picture": pic,
    }))
    .map_err(ApiError::internal)?;
    let digest = Sha256::digest(&canonical);
    Ok(digest.iter().map(|b| format!("{b:02x}")).collect())
}

fn etag_of(key: &str) -> String {
    format!("\"{}\"", &key[..key.len().min(32)])
}

/// Whether `If-None-Match` names `etag` (or is `*`).
fn not_modified(headers: &HeaderMap, etag: &str) -> bool {
    headers
        .get_all(header::IF_NONE_MATCH)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(','))
        .map(|t| t.trim())
        .any(|t| t == "*" || t.strip_prefix("W/").unwrap_or(t) == etag)
}

fn png_response(status: StatusCode, etag: &str, hit: Option<bool>, body: Bytes) -> Response {
    let mut resp = Response::new(Body::from(body));
    *resp.status_mut() = status;
    let h = resp.headers_mut();
    if status == StatusCode::OK {
        h.insert(header::CONTENT_TYPE, HeaderValue::from_static("image/png"));
    }
    // The picture of an id may change (a new revision): revalidate every
    // time; the ETag makes that a cheap 304.
    h.insert(
        header::CACHE_CONTROL,
        HeaderValue::from_static("public, no-cache"),
    );
    if let Ok(v) = HeaderValue::from_str(etag) {
        h.insert(header::ETAG, v);
    }
    if let Some(hit) = hit {
        h.insert(
            CACHE_HEADER,
            HeaderValue::from_static(if hit { "hit" } else { "miss" }),
        );
    }
    resp
}

/// Answers the PNG of `pic` for `cfg`: 304, from the cache, or simulated and rendered.
async fn picture(
    s: &AppState,
    client: ClientAddr,
    headers: &HeaderMap,
    resolved: ResolvedConfig,
    pic: Picture,
) -> ApiResult<Response> {
    let key = content_key(&resolved.config, &pic)?;
    let etag = etag_of(&key);
    if not_modified(headers, &etag) {
        return Ok(png_response(
            StatusCode::NOT_MODIFIED,
            &etag,
            None,
            Bytes::new(),
        ));
    }
    if let Some(png) = s.render.cached(&key) {
        return Ok(png_response(StatusCode::OK, &etag, Some(true), png));
    }
    s.render.check_available()?;
    // The same bound on the run's telemetry as `POST /api/simulate`.
    let duration = resolved.duration_s()?;
    let rate_hz = resolved.config.sim.telemetry_rate_hz;
    let samples = duration * rate_hz;
    let limit = s.limits.telemetry_samples;
    if samples > limit as f64 {
        return Err(ApiError::TooLarge {
            message: format!(
                "the run would have {samples:.0} telemetry samples (at most {limit}): lower config.sim.telemetry_rate_hz"
            ),
            field: Some(aerobat_sim::FieldError::new(
                "config.sim.telemetry_rate_hz",
                rate_hz,
                format!(
                    "at most {:.3} Hz for {duration:.2} s of flight",
                    limit as f64 / duration
                ),
            )),
        });
    }
    let ticket = s.runs.admit(client.0)?;
    let run = s
        .runs
        .run(ticket, move || {
            aerobat_sim::simulation::simulate_resolved(&resolved)
        })
        .await??;
    let png = s
        .render
        .run(move |r| {
            let img = match pic {
                Picture::Frame(req) => r.render_frame(&run, &req),
                Picture::Timelapse(req) => r.render_timelapse(&run, &req),
            }
            .map_err(api_error)?;
            img.to_png().map_err(api_error)
        })
        .await?;
    let png = Bytes::from(png);
    s.render.store(key, png.clone());
    Ok(png_response(StatusCode::OK, &etag, Some(false), png))
}

/// A PNG thumbnail of the preset's run (shipped or stored, current revision):
/// 320x180, oblique camera, unless `size`/`camera` say otherwise.
#[utoipa::path(get, path = "/api/presets/{id}/thumbnail.png", tag = "presets",
    params(("id" = String, Path, description = "Share id or shipped preset id"), ThumbnailQuery,
           ("If-None-Match" = Option<String>, Header, description = "ETag of a copy held")),
    responses((status = 200, description = "PNG (`ETag`, `X-Aerobat-Cache: hit|miss`)", content_type = "image/png", body = Vec<u8>),
              (status = 304, description = "Not modified (the ETag matches)"),
              (status = 400, body = ErrorBody), (status = 404, body = ErrorBody),
              (status = 422, body = ErrorBody), (status = 429, body = ErrorBody),
              (status = 503, description = "No GPU adapter (the message names the driver packages) or the renderer is busy", body = ErrorBody)))]
pub async fn preset_thumbnail(
    State(s): State<AppState>,
    ApiPath(id): ApiPath<String>,
    ApiQuery(q): ApiQuery<ThumbnailQuery>,
    headers: HeaderMap,
) -> ApiResult<Response> {
    let size = q
        .size
        .as_deref()
        .map(parse_size)
        .transpose()?
        .unwrap_or(ImageSize::THUMBNAIL);
    let camera: CameraPreset = q
        .camera
        .as_deref()
        .map(str::parse)
        .transpose()
        .map_err(api_error)?
        .unwrap_or(CameraPreset::Oblique);
    let color_by: ColorBy = q
        .color_by
        .as_deref()
        .map(str::parse)
        .transpose()
        .map_err(api_error)?
        .unwrap_or_default();
    let cfg = preset_config(&s, &id, None).await?;
    let req = FrameRequest {
        size,
        color_by,
        ..FrameRequest::thumbnail(camera)
    };
    // A library page asks for many thumbnails at once: they count against
    // the server's total of runs in flight, not the per-client limit.
    picture(&s, ClientAddr(None), &headers, cfg, Picture::Frame(req)).await
}

fn body_size(v: Option<Value>) -> ApiResult<ImageSize> {
    let size = match v {
        None => return Ok(ImageSize::HD),
        Some(Value::String(t)) => return parse_size(&t),
        Some(v) => from_value::<ImageSize>(v).map_err(|e| {
            ApiError::field(
                if e.field.is_empty() || e.field == "(document)" {
                    "size".to_string()
                } else {
                    format!("size.{}", e.field)
                },
                e.value,
                "\"WIDTHxHEIGHT\" or {\"width\", \"height\"}, 320x180 to 3840x2160",
            )
        })?,
    };
    size.validate().map_err(api_error)?;
    Ok(size)
}

/// Renders a run (a configuration, or a preset's) as a PNG: one frame at
/// `t_s`, or a time-lapse of `timelapse` poses.
#[utoipa::path(post, path = "/api/render", tag = "simulation", request_body = RenderBody,
    params(("If-None-Match" = Option<String>, Header, description = "ETag of a copy held")),
    responses((status = 200, description = "PNG (`ETag`, `X-Aerobat-Cache: hit|miss`)", content_type = "image/png", body = Vec<u8>),
              (status = 304, description = "Not modified (the ETag matches)"),
              (status = 400, body = ErrorBody), (status = 404, body = ErrorBody),
              (status = 413, body = ErrorBody), (status = 422, body = ErrorBody),
              (status = 429, body = ErrorBody),
              (status = 503, description = "No GPU adapter (the message names the driver packages) or the renderer is busy", body = ErrorBody)))]
pub async fn render(
    State(s): State<AppState>,
    client: ClientAddr,
    headers: HeaderMap,
    ApiJson(b): ApiJson<RenderBody>,
) -> ApiResult<Response> {
    let size = body_size(b.size)?;
    let camera: Option<CameraSpec> = b
        .camera
        .map(|v| match v {
            Value::String(t) => t.parse::<CameraPreset>().map(CameraSpec::Preset).map_err(api_error),
            v => from_value::<CameraSpec>(v).map_err(|_| {
                ApiError::field(
                    "camera",
                    "(not a camera)",
                    "side | oblique | top | follow, or {\"eye_world_m\": [x,y,z], \"target_world_m\": [x,y,z], \"up_world\"?, \"vfov_deg\"?}",
                )
            }),
        })
        .transpose()?;
    let color_by: ColorBy = b
        .color_by
        .as_deref()
        .map(str::parse)
        .transpose()
        .map_err(api_error)?
        .unwrap_or_default();
    let layers: Layers = b
        .layers
        .map(|v| from_value::<Layers>(v).map_err(|e| ApiError::Invalid(e.within("layers"))))
        .transpose()?
        .unwrap_or_default();
    let pic = match b.timelapse {
        Some(poses) => {
            if b.t_s.is_some() {
                return Err(ApiError::field(
                    "t_s",
                    "(given with timelapse)",
                    "t_s for a single frame, or timelapse with start_s/end_s",
                ));
            }
            if !POSES_RANGE.contains(&poses) {
                return Err(ApiError::field(
                    "timelapse",
                    poses,
                    format!("{}..={}", POSES_RANGE.start(), POSES_RANGE.end()),
                ));
            }
            Picture::Timelapse(TimelapseRequest {
                size,
                camera: camera.unwrap_or(CameraPreset::Side.into()),
                color_by,
                layers,
                poses,
                start_s: b.start_s,
                end_s: b.end_s,
                vehicle_scale: b.vehicle_scale,
            })
        }
        None => {
            for (name, v) in [("start_s", b.start_s), ("end_s", b.end_s)] {
                if v.is_some() {
                    return Err(ApiError::field(
                        name,
                        "(given without timelapse)",
                        "only with timelapse (N poses)",
                    ));
                }
            }
            Picture::Frame(FrameRequest {
                size,
                camera: camera.unwrap_or_default(),
                color_by,
                layers,
                t_s: b.t_s,
                vehicle_scale: b.vehicle_scale,
            })
        }
    };
    let cfg = match (b.config, b.preset) {
        (Some(c), None) => {
            if b.revision.is_some() {
                return Err(ApiError::field(
                    "revision",
                    "(given with config)",
                    "only with preset",
                ));
            }
            parse_config(c, "config")?
        }
        (None, Some(id)) => preset_config(&s, &id, b.revision).await?,
        (Some(_), Some(_)) => {
            return Err(ApiError::field(
                "preset",
                "(given with config)",
                "either config or preset, not both",
            ));
        }
        (None, None) => {
            return Err(ApiError::field(
                "config",
                "(missing)",
                "a RunConfig, or give preset (an id)",
            ));
        }
    };
    picture(&s, client, &headers, cfg, pic).await
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn if_none_match_lists_and_weak_tags() {
        let mut h = HeaderMap::new();
        h.insert(
            header::IF_NONE_MATCH,
            HeaderValue::from_static("\"x\", W/\"abc\""),
        );
        assert!(not_modified(&h, "\"abc\""));
        assert!(!not_modified(&h, "\"abd\""));
        assert!(!not_modified(&HeaderMap::new(), "\"abc\""));
    }
}
