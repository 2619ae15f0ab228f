//! Shared presets: create, read, search, update (new immutable revision),
//! delete, history, fork with provenance, import and export. Writes need the
//! owner token returned at creation (`Authorization: Bearer <token>`).

use aerobat_sim::CONFIG_SCHEMA_VERSION;
use axum::Json;
use axum::extract::State;
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::{IntoParams, ToSchema};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use crate::server::error::{ApiError, ApiResult, ErrorBody};
use crate::server::extract::{ApiJson, ApiPath, ApiQuery, parse_config};
use crate::server::state::AppState;
use crate::server::store::{PresetContent, PresetRow, valid_id};

/// Longest title, characters.
pub const MAX_TITLE: usize = 200;
/// Longest description, characters.
pub const MAX_DESCRIPTION: usize = 10_000;
/// Version of the export file format.
pub const EXPORT_VERSION: u64 = 1;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(create_preset, list_presets))
        .routes(routes!(get_preset, update_preset, delete_preset))
        .routes(routes!(list_revisions))
        .routes(routes!(get_revision))
        .routes(routes!(fork_preset))
        .routes(routes!(import_preset))
        .routes(routes!(export_preset))
}

/// Body of `POST /api/presets` and `PUT /api/presets/{id}`.
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PresetBody {
    /// 1 to 200 characters.
    pub title: String,
    /// At most 10000 characters.
    #[serde(default)]
    pub description: String,
    /// A `RunConfig`.
    #[schema(value_type = aerobat_sim::RunConfig)]
    pub config: Value,
}

/// Where a fork came from.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ForkRef {
    pub id: String,
    pub revision: i64,
}

/// A preset at one revision.
#[derive(Debug, Serialize, ToSchema)]
pub struct Preset {
    pub id: String,
    pub title: String,
    pub description: String,
    /// The `RunConfig`, migrated to the current schema.
    #[schema(value_type = aerobat_sim::RunConfig)]
    pub config: Value,
    /// The revision shown.
    pub revision: i64,
    /// The latest revision.
    pub current_revision: i64,
    pub created_at: String,
    /// When this revision was written.
    pub updated_at: String,
    pub forked_from: Option<ForkRef>,
}

/// A preset just created: the owner token is shown once.
#[derive(Debug, Serialize, ToSchema)]
pub struct PresetCreated {
    pub owner_token: String,
    #[serde(flatten)]
    pub preset: Preset,
}

/// A preset without its configuration (search results).
#[derive(Debug, Serialize, ToSchema)]
pub struct PresetSummary {
    pub id: String,
    pub title: String,
    pub description: String,
    pub revision: i64,
    pub created_at: String,
    pub updated_at: String,
    pub forked_from: Option<ForkRef>,
}

/// A page of search results.
#[derive(Debug, Serialize, ToSchema)]
pub struct PresetList {
    pub items: Vec<PresetSummary>,
    pub total: i64,
    pub limit: i64,
    pub offset: i64,
}

/// Query of `GET /api/presets`.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
#[serde(deny_unknown_fields)]
pub struct ListQuery {
    /// Text searched in titles and descriptions (case-insensitive, at most 200 characters).
    #[param(max_length = 200)]
    pub q: Option<String>,
    /// 1 to 100 (default 20).
    #[param(minimum = 1, maximum = 100)]
    pub limit: Option<i64>,
    /// 0 to 1000000 (default 0).
    #[param(minimum = 0, maximum = 1_000_000)]
    pub offset: Option<i64>,
}

/// One entry of a preset's history.
#[derive(Debug, Serialize, ToSchema)]
pub struct RevisionEntry {
    pub revision: i64,
    pub title: String,
    pub created_at: String,
}

/// Body of `POST /api/presets/{id}/fork`.
#[derive(Debug, Default, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ForkBody {
    /// Title of the fork (default: the original's title with " (fork)").
    pub title: Option<String>,
    /// Revision forked (default: the current one).
    pub revision: Option<i64>,
}

/// An exported preset file.
#[derive(Debug, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ExportFile {
    /// File format version: 1.
    pub aerobat_preset: u64,
    pub title: String,
    #[serde(default)]
    pub description: String,
    /// A `RunConfig` (older schema versions load).
    #[schema(value_type = aerobat_sim::RunConfig)]
    pub config: Value,
    #[serde(default)]
    pub forked_from: Option<ForkRef>,
}

fn check_text(title: &str, description: &str) -> ApiResult<()> {
    let n = title.chars().count();
    if title.trim().is_empty() || n > MAX_TITLE {
        return Err(ApiError::field(
            "title",
            format!("{n} characters"),
            format!("1 to {MAX_TITLE} characters, not only spaces"),
        ));
    }
    let n = description.chars().count();
    if n > MAX_DESCRIPTION {
        return Err(ApiError::field(
            "description",
            format!("{n} characters"),
            format!("at most {MAX_DESCRIPTION} characters"),
        ));
    }
    Ok(())
}

/// Validates a body into what a revision stores.
fn content(title: String, description: String, config: Value) -> ApiResult<PresetContent> {
    check_text(&title, &description)?;
    let cfg = parse_config(config, "config")?.config;
    Ok(PresetContent {
        title,
        description,
        config_json: serde_json::to_string(&cfg).map_err(ApiError::internal)?,
        schema_version: i64::from(CONFIG_SCHEMA_VERSION),
    })
}

/// The stored configuration, migrated to the current schema.
fn config_value(row: &PresetRow) -> Value {
    let raw: Value = serde_json::from_str(&row.content.config_json).unwrap_or(Value::Null);
    match aerobat_analysis::config::parse(raw.clone()).and_then(|c| {
        serde_json::to_value(c)
            .map_err(|e| aerobat_sim::FieldError::new("config", "", e.to_string()))
    }) {
        Ok(v) => v,
        Err(e) => {
            tracing::warn!(id = %row.id, revision = row.revision, error = %e, "stored config does not migrate");
            raw
        }
    }
}

fn fork_ref(row: &PresetRow) -> Option<ForkRef> {
    row.forked_from
        .clone()
        .map(|(id, revision)| ForkRef { id, revision })
}

fn preset(row: &PresetRow) -> Preset {
    Preset {
        id: row.id.clone(),
        title: row.content.title.clone(),
        description: row.content.description.clone(),
        config: config_value(row),
        revision: row.revision,
        current_revision: row.current_revision,
        created_at: row.created_at.clone(),
        updated_at: row.updated_at.clone(),
        forked_from: fork_ref(row),
    }
}

fn check_id(id: &str) -> ApiResult<()> {
    if valid_id(id) {
        Ok(())
    } else {
        Err(ApiError::NotFound("preset".into()))
    }
}

fn bearer(headers: &HeaderMap) -> ApiResult<String> {
    let v = headers
        .get(header::AUTHORIZATION)
        .ok_or(ApiError::Unauthorized)?;
    let s = v.to_str().map_err(|_| ApiError::Unauthorized)?;
    let token = s
        .strip_prefix("Bearer ")
        .or_else(|| s.strip_prefix("bearer "))
        .ok_or(ApiError::Unauthorized)?
        .trim();
    if token.is_empty() {
        return Err(ApiError::Unauthorized);
    }
    Ok(token.to_string())
}

fn if_match(headers: &HeaderMap) -> ApiResult<Option<i64>> {
    let Some(v) = headers.get(header::IF_MATCH) else {
        return Ok(None);
    };
    let s = v
        .to_str()
        .map_err(|_| ApiError::bad_request("malformed_header", "If-Match is not text"))?
        .trim();
    let s = s.strip_prefix("W/").unwrap_or(s).trim_matches('"');
    s.parse::<i64>().map(Some).map_err(|_| {
        ApiError::bad_request(
            "malformed_header",
            format!("If-Match {s:?} is not a revision number"),
        )
    })
}

fn with_etag(mut resp: Response, revision: i64) -> Response {
    if let Ok(v) = HeaderValue::from_str(&format!("\"{revision}\"")) {
        resp.headers_mut().insert(header::ETAG, v);
    }
    resp
}

fn created(c: crate::server::store::Created) -> Response {
    let id = c.preset.id.clone();
    let rev = c.preset.revision;
    let mut resp = (
        StatusCode::CREATED,
        Json(PresetCreated {
            owner_token: c.owner_token,
            preset: preset(&c.preset),
        }),
    )
        .into_response();
    if let Ok(v) = HeaderValue::from_str(&format!("/api/presets/{id}")) {
        resp.headers_mut().insert(header::LOCATION, v);
    }
    with_etag(resp, rev)
}

/// Creates a preset; answers it with its owner token (shown once).
#[utoipa::path(post, path = "/api/presets", tag = "presets", request_body = PresetBody,
    responses((status = 201, body = PresetCreated), (status = 400, body = ErrorBody),
              (status = 413, body = ErrorBody), (status = 422, body = ErrorBody)))]
pub async fn create_preset(
    State(s): State<AppState>,
    ApiJson(b): ApiJson<PresetBody>,
) -> ApiResult<Response> {
    let c = content(b.title, b.description, b.config)?;
    Ok(created(s.store.create(&c, None).await?))
}

/// Searches presets (newest first).
#[utoipa::path(get, path = "/api/presets", tag = "presets", params(ListQuery),
    responses((status = 200, body = PresetList), (status = 400, body = ErrorBody),
              (status = 422, body = ErrorBody)))]
pub async fn list_presets(
    State(s): State<AppState>,
    ApiQuery(q): ApiQuery<ListQuery>,
) -> ApiResult<Json<PresetList>> {
    let text = q.q.unwrap_or_default();
    let n = text.chars().count();
    if n > 200 {
        return Err(ApiError::field(
            "q",
            format!("{n} characters"),
            "at most 200 characters",
        ));
    }
    let limit = q.limit.unwrap_or(20);
    if !(1..=100).contains(&limit) {
        return Err(ApiError::field("limit", limit, "1 to 100"));
    }
    let offset = q.offset.unwrap_or(0);
    if !(0..=1_000_000).contains(&offset) {
        return Err(ApiError::field("offset", offset, "0 to 1000000"));
    }
    let (rows, total) = s.store.list(&text, limit, offset).await?;
    Ok(Json(PresetList {
        items: rows
            .iter()
            .map(|r| PresetSummary {
                id: r.id.clone(),
                title: r.content.title.clone(),
                description: r.content.description.clone(),
                revision: r.revision,
                created_at: r.created_at.clone(),
                updated_at: r.updated_at.clone(),
                forked_from: fork_ref(r),
            })
            .collect(),
        total,
        limit,
        offset,
    }))
}

/// A preset at its current revision (`ETag` is the revision).
#[utoipa::path(get, path = "/api/presets/{id}", tag = "presets",
    params(("id" = String, Path, description = "Share id")),
    responses((status = 200, body = Preset), (status = 404, body = ErrorBody)))]
pub async fn get_preset(
    State(s): State<AppState>,
    ApiPath(id): ApiPath<String>,
) -> ApiResult<Response> {
    check_id(&id)?;
    let row = s.store.get(&id, None).await?;
    Ok(with_etag(Json(preset(&row)).into_response(), row.revision))
}

/// Writes a new revision (owner token; optional `If-Match: <revision>`).
#[utoipa::path(put, path = "/api/presets/{id}", tag = "presets", request_body = PresetBody,
    params(("id" = String, Path, description = "Share id"),
           ("If-Match" = Option<String>, Header, description = "Expected current revision")),
    security(("owner_token" = [])),
    responses((status = 200, body = Preset), (status = 400, body = ErrorBody),
              (status = 401, body = ErrorBody), (status = 403, body = ErrorBody),
              (status = 404, body = ErrorBody), (status = 409, body = ErrorBody),
              (status = 413, body = ErrorBody), (status = 422, body = ErrorBody)))]
pub async fn update_preset(
    State(s): State<AppState>,
    ApiPath(id): ApiPath<String>,
    headers: HeaderMap,
    ApiJson(b): ApiJson<PresetBody>,
) -> ApiResult<Response> {
    check_id(&id)?;
    let token = bearer(&headers)?;
    let expected = if_match(&headers)?;
    let c = content(b.title, b.description, b.config)?;
    let row = s.store.update(&id, &token, expected, &c).await?;
    Ok(with_etag(Json(preset(&row)).into_response(), row.revision))
}

/// Deletes a preset and its history (owner token).
#[utoipa::path(delete, path = "/api/presets/{id}", tag = "presets",
    params(("id" = String, Path, description = "Share id")),
    security(("owner_token" = [])),
    responses((status = 204, description = "Deleted"), (status = 401, body = ErrorBody),
              (status = 403, body = ErrorBody), (status = 404, body = ErrorBody)))]
pub async fn delete_preset(
    State(s): State<AppState>,
    ApiPath(id): ApiPath<String>,
    headers: HeaderMap,
) -> ApiResult<StatusCode> {
    check_id(&id)?;
    let token = bearer(&headers)?;
    s.store.delete(&id, &token).await?;
    Ok(StatusCode::NO_CONTENT)
}

/// The history of a preset, oldest first.
#[utoipa::path(get, path = "/api/presets/{id}/revisions", tag = "presets",
    params(("id" = String, Path, description = "Share id")),
    responses((status = 200, body = [RevisionEntry]), (status = 404, body = ErrorBody)))]
pub async fn list_revisions(
    State(s): State<AppState>,
    ApiPath(id): ApiPath<String>,
) -> ApiResult<Json<Vec<RevisionEntry>>> {
    check_id(&id)?;
    let revs = s.store.revisions(&id).await?;
    Ok(Json(
        revs.into_iter()
            .map(|r| RevisionEntry {
                revision: r.revision,
                title: r.title,
                created_at: r.created_at,
            })
            .collect(),
    ))
}

/// A preset at one revision.
#[utoipa::path(get, path = "/api/presets/{id}/revisions/{n}", tag = "presets",
    params(("id" = String, Path, description = "Share id"), ("n" = i64, Path, description = "Revision")),
    responses((status = 200, body = Preset), (status = 400, body = ErrorBody),
              (status = 404, body = ErrorBody)))]
pub async fn get_revision(
    State(s): State<AppState>,
    ApiPath((id, n)): ApiPath<(String, i64)>,
) -> ApiResult<Response> {
    check_id(&id)?;
    if n < 1 {
        return Err(ApiError::NotFound("revision".into()));
    }
    let row = s.store.get(&id, Some(n)).await.map_err(|e| match e {
        crate::server::store::StoreError::NotFound => {
            ApiError::NotFound("preset or revision".into())
        }
        e => e.into(),
    })?;
    Ok(with_etag(Json(preset(&row)).into_response(), row.revision))
}

/// Forks a preset: a new preset (with its own token) whose `forked_from`
/// names the original and the revision forked.
#[utoipa::path(post, path = "/api/presets/{id}/fork", tag = "presets", request_body = ForkBody,
    params(("id" = String, Path, description = "Share id")),
    responses((status = 201, body = PresetCreated), (status = 400, body = ErrorBody),
              (status = 404, body = ErrorBody), (status = 422, body = ErrorBody)))]
pub async fn fork_preset(
    State(s): State<AppState>,
    ApiPath(id): ApiPath<String>,
    body: axum::body::Bytes,
) -> ApiResult<Response> {
    check_id(&id)?;
    let b: ForkBody = if body.iter().all(u8::is_ascii_whitespace) {
        ForkBody::default()
    } else {
        crate::server::extract::parse_json(&body)?
    };
    if let Some(n) = b.revision
        && n < 1
    {
        return Err(ApiError::field("revision", n, "1 or more"));
    }
    let src = s.store.get(&id, b.revision).await.map_err(|e| match e {
        crate::server::store::StoreError::NotFound => {
            ApiError::NotFound("preset or revision".into())
        }
        e => e.into(),
    })?;
    let title = b.title.unwrap_or_else(|| {
        let t = format!("{} (fork)", src.content.title);
        t.chars().take(MAX_TITLE).collect()
    });
    check_text(&title, &src.content.description)?;
    let c = PresetContent {
        title,
        ..src.content.clone()
    };
    Ok(created(
        s.store
            .create(&c, Some((src.id.clone(), src.revision)))
            .await?,
    ))
}

/// Imports an exported preset file as a new preset.
#[utoipa::path(post, path = "/api/presets/import", tag = "presets", request_body = ExportFile,
    responses((status = 201, body = PresetCreated), (status = 400, body = ErrorBody),
              (status = 413, body = ErrorBody), (status = 422, body = ErrorBody)))]
pub async fn import_preset(
    State(s): State<AppState>,
    ApiJson(f): ApiJson<ExportFile>,
) -> ApiResult<Response> {
    if f.aerobat_preset != EXPORT_VERSION {
        return Err(ApiError::field(
            "aerobat_preset",
            f.aerobat_preset,
            format!("{EXPORT_VERSION}"),
        ));
    }
    if let Some(ff) = &f.forked_from
        && (!valid_id(&ff.id) || ff.revision < 1)
    {
        return Err(ApiError::field(
            "forked_from",
            format!("{}@{}", ff.id, ff.revision),
            "a share id (12 letters and digits) and a revision of 1 or more",
        ));
    }
    let c = content(f.title, f.description, f.config)?;
    let ff = f.forked_from.map(|r| (r.id, r.revision));
    Ok(created(s.store.create(&c, ff).await?))
}

/// Exports a preset (current revision) as a file to import elsewhere.
#[utoipa::path(get, path = "/api/presets/{id}/export", tag = "presets",
    params(("id" = String, Path, description = "Share id")),
    responses((status = 200, body = ExportFile), (status = 404, body = ErrorBody)))]
pub async fn export_preset(
    State(s): State<AppState>,
    ApiPath(id): ApiPath<String>,
) -> ApiResult<Response> {
    check_id(&id)?;
    let row = s.store.get(&id, None).await?;
    let file = ExportFile {
        aerobat_preset: EXPORT_VERSION,
        title: row.content.title.clone(),
        description: row.content.description.clone(),
        config: config_value(&row),
        forked_from: fork_ref(&row),
    };
    let mut resp = Json(file).into_response();
    if let Ok(v) = HeaderValue::from_str(&format!("attachment; filename=\"{id}.aerobat.json\"")) {
        resp.headers_mut().insert(header::CONTENT_DISPOSITION, v);
    }
    Ok(resp)
}
