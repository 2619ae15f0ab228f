//! The presets store behind a trait, so handlers and tests do not care
//! which database holds the presets. One implementation, [`SqlStore`], runs
//! the same SQL on SQLite (the embedded default) and PostgreSQL through
//! sqlx's `Any` driver; [`sqlite`] and [`postgres`] only open the pool.
//!
//! Every write is one transaction; revisions are rows that are never
//! updated, so a preset's history is immutable.

mod ids;
pub mod postgres;
mod sql;
pub mod sqlite;

use async_trait::async_trait;

pub use ids::{hash_token, new_id, new_token, valid_id};
pub use sql::SqlStore;

/// Result alias of the store.
pub type StoreResult<T> = Result<T, StoreError>;

/// Why a store operation failed.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    #[error("not found")]
    NotFound,
    #[error("wrong owner token")]
    WrongToken,
    #[error("revision conflict (current revision {current})")]
    Conflict { current: i64 },
    #[error("database: {0}")]
    Db(#[from] sqlx::Error),
}

/// What a revision holds: title, description and the run configuration
/// (JSON text of a validated `RunConfig`).
#[derive(Debug, Clone, PartialEq)]
pub struct PresetContent {
    pub title: String,
    pub description: String,
    pub config_json: String,
    pub schema_version: i64,
}

/// A preset at one revision.
#[derive(Debug, Clone, PartialEq)]
pub struct PresetRow {
    pub id: String,
    pub revision: i64,
    /// The current (latest) revision of the preset.
    pub current_revision: i64,
    pub content: PresetContent,
    pub created_at: String,
    /// When this revision was written.
    pub updated_at: String,
    pub forked_from: Option<(String, i64)>,
}

/// One entry of a preset's history.
#[derive(Debug, Clone, PartialEq)]
pub struct RevisionRow {
    pub revision: i64,
    pub title: String,
    pub created_at: String,
}

/// A preset just created, with its owner token (shown once).
#[derive(Debug, Clone, PartialEq)]
pub struct Created {
    pub preset: PresetRow,
    pub owner_token: String,
}

/// The presets store.
#[async_trait]
pub trait PresetStore: Send + Sync + 'static {
    /// `"sqlite"` or `"postgres"`.
    fn backend(&self) -> &'static str;
    /// Checks the database answers.
    async fn ping(&self) -> StoreResult<()>;
    /// Creates a preset at revision 1.
    async fn create(
        &self,
        content: &PresetContent,
        forked_from: Option<(String, i64)>,
    ) -> StoreResult<Created>;
    /// The preset at `revision` (the current one when `None`).
    async fn get(&self, id: &str, revision: Option<i64>) -> StoreResult<PresetRow>;
    /// Presets whose title or description contains `q` (case-insensitive),
    /// newest first, and the total count.
    async fn list(&self, q: &str, limit: i64, offset: i64) -> StoreResult<(Vec<PresetRow>, i64)>;
    /// Writes a new revision; `expected` is the `If-Match` revision.
    async fn update(
        &self,
        id: &str,
        token: &str,
        expected: Option<i64>,
        content: &PresetContent,
    ) -> StoreResult<PresetRow>;
    /// Deletes a preset and its history.
    async fn delete(&self, id: &str, token: &str) -> StoreResult<()>;
    /// The history of a preset, oldest first.
    async fn revisions(&self, id: &str) -> StoreResult<Vec<RevisionRow>>;
}

/// Opens the store: PostgreSQL when `database_url` is a postgres URL,
/// otherwise SQLite (the URL when it is a sqlite URL, else
/// `data_dir/aerobat.db`). Runs the migrations.
pub async fn open(
    database_url: Option<&str>,
    data_dir: &std::path::Path,
) -> anyhow::Result<SqlStore> {
    match database_url {
        Some(u) if u.starts_with("postgres://") || u.starts_with("postgresql://") => {
            postgres::open(u).await
        }
        Some(u) if u.starts_with("sqlite:") => sqlite::open_url(u).await,
        Some(u) if !u.is_empty() => anyhow::bail!(
            "DATABASE_URL {u:?} is not allowed (allowed: postgres://..., postgresql://..., sqlite:...)"
        ),
        _ => sqlite::open(data_dir).await,
    }
}

/// Current time as fixed-width RFC 3339 UTC with milliseconds (sorts as text).
pub fn now_rfc3339() -> String {
    let fmt = time::macros::format_description!(
        "[year]-[month]-[day]T[hour]:[minute]:[second].[subsecond digits:3]Z"
    );
    time::OffsetDateTime::now_utc()
        .format(&fmt)
        .unwrap_or_else(|_| "1970-01-01T00:00:00.000Z".into())
}
