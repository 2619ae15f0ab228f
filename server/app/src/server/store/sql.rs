//! The SQL store: one implementation for SQLite and PostgreSQL through
//! sqlx's `Any` driver. Portable SQL only (`$n` placeholders in order of
//! first use, TEXT and BIGINT columns); each write is one transaction that
//! starts with its write so SQLite takes the write lock first.

use async_trait::async_trait;
use sqlx::any::AnyRow;
use sqlx::{AnyPool, Row};

use super::{
    Created, PresetContent, PresetRow, PresetStore, RevisionRow, StoreError, StoreResult,
    hash_token, new_id, new_token, now_rfc3339,
};

/// Migrations of the presets database (server/app/migrations).
pub static MIGRATOR: sqlx::migrate::Migrator = sqlx::migrate!("./migrations");

/// The presets store over a sqlx `Any` pool.
#[derive(Debug, Clone)]
pub struct SqlStore {
    pool: AnyPool,
    backend: &'static str,
}

impl SqlStore {
    /// Wraps an open pool and runs the migrations.
    pub async fn new(pool: AnyPool, backend: &'static str) -> anyhow::Result<SqlStore> {
        MIGRATOR
            .run(&pool)
            .await
            .map_err(|e| anyhow::anyhow!("running the {backend} migrations: {e}"))?;
        Ok(SqlStore { pool, backend })
    }

    /// The pool (for tests and shutdown).
    pub fn pool(&self) -> &AnyPool {
        &self.pool
    }

    async fn why_not(&self, id: &str, token: &str) -> StoreError {
        let row =
            sqlx::query("SELECT owner_token_sha256, current_revision FROM presets WHERE id = $1")
                .bind(id)
                .fetch_optional(&self.pool)
                .await;
        match row {
            Err(e) => StoreError::Db(e),
            Ok(None) => StoreError::NotFound,
            Ok(Some(r)) => {
                let hash: String = r.try_get(0).unwrap_or_default();
                if hash != hash_token(token) {
                    StoreError::WrongToken
                } else {
                    StoreError::Conflict {
                        current: r.try_get(1).unwrap_or(0),
                    }
                }
            }
        }
    }
}

fn preset_from_row(r: &AnyRow) -> Result<PresetRow, sqlx::Error> {
    let ff_id: Option<String> = r.try_get(9)?;
    let ff_rev: Option<i64> = r.try_get(10)?;
    Ok(PresetRow {
        id: r.try_get(0)?,
        revision: r.try_get(1)?,
        current_revision: r.try_get(2)?,
        content: PresetContent {
            title: r.try_get(3)?,
            description: r.try_get(4)?,
            config_json: r.try_get(5)?,
            schema_version: r.try_get(6)?,
        },
        created_at: r.try_get(7)?,
        updated_at: r.try_get(8)?,
        forked_from: ff_id.zip(ff_rev),
    })
}

const SELECT_PRESET: &str = "SELECT p.id, r.revision, p.current_revision, r.title, r.description, \
     r.config, r.schema_version, p.created_at, r.created_at, p.forked_from_id, p.forked_from_revision \
     FROM presets p JOIN preset_revisions r ON r.preset_id = p.id";

#[async_trait]
impl PresetStore for SqlStore {
    fn backend(&self) -> &'static str {
        self.backend
    }

    async fn ping(&self) -> StoreResult<()> {
        sqlx::query("SELECT 1").execute(&self.pool).await?;
        Ok(())
    }

    async fn create(
        &self,
        content: &PresetContent,
        forked_from: Option<(String, i64)>,
    ) -> StoreResult<Created> {
        let token =
            new_token().map_err(|e| StoreError::Db(sqlx::Error::Protocol(e.to_string())))?;
        let now = now_rfc3339();
        let (ff_id, ff_rev) = match &forked_from {
            Some((i, r)) => (Some(i.clone()), Some(*r)),
            None => (None, None),
        };
        let mut last_err = None;
        // A fresh id collides with probability ~n/2^71: retry a few times anyway.
        for _ in 0..4 {
            let id = new_id().map_err(|e| StoreError::Db(sqlx::Error::Protocol(e.to_string())))?;
            let mut tx = self.pool.begin().await?;
            let ins = sqlx::query(
                "INSERT INTO presets (id, owner_token_sha256, current_revision, title, description, \
                 created_at, updated_at, forked_from_id, forked_from_revision) \
                 VALUES ($1, $2, 1, $3, $4, $5, $6, $7, $8)",
            )
            .bind(&id)
            .bind(hash_token(&token))
            .bind(&content.title)
            .bind(&content.description)
            .bind(&now)
            .bind(&now)
            .bind(ff_id.clone())
            .bind(ff_rev)
            .execute(&mut *tx)
            .await;
            if let Err(e) = ins {
                let unique = e
                    .as_database_error()
                    .is_some_and(|d| d.is_unique_violation());
                tx.rollback().await.ok();
                if unique {
                    last_err = Some(e);
                    continue;
                }
                return Err(e.into());
            }
            sqlx::query(
                "INSERT INTO preset_revisions (preset_id, revision, title, description, config, \
                 schema_version, created_at) VALUES ($1, 1, $2, $3, $4, $5, $6)",
            )
            .bind(&id)
            .bind(&content.title)
            .bind(&content.description)
            .bind(&content.config_json)
            .bind(content.schema_version)
            .bind(&now)
            .execute(&mut *tx)
            .await?;
            tx.commit().await?;
            return Ok(Created {
                preset: PresetRow {
                    id,
                    revision: 1,
                    current_revision: 1,
                    content: content.clone(),
                    created_at: now.clone(),
                    updated_at: now,
                    forked_from,
                },
                owner_token: token,
            });
        }
        Err(last_err
            .map(StoreError::Db)
            .unwrap_or(StoreError::Db(sqlx::Error::RowNotFound)))
    }

    async fn get(&self, id: &str, revision: Option<i64>) -> StoreResult<PresetRow> {
        let row = match revision {
            Some(n) => {
                sqlx::query(&format!(
                    "{SELECT_PRESET} WHERE p.id = $1 AND r.revision = $2"
                ))
                .bind(id)
                .bind(n)
                .fetch_optional(&self.pool)
                .await?
            }
            None => {
                sqlx::query(&format!(
                    "{SELECT_PRESET} WHERE p.id = $1 AND r.revision = p.current_revision"
                ))
                .bind(id)
                .fetch_optional(&self.pool)
                .await?
            }
        };
        match row {
            Some(r) => Ok(preset_from_row(&r)?),
            None => Err(StoreError::NotFound),
        }
    }

    async fn list(&self, q: &str, limit: i64, offset: i64) -> StoreResult<(Vec<PresetRow>, i64)> {
        let escaped: String = q
            .to_lowercase()
            .chars()
            .flat_map(|c| match c {
                '%' | '_' | '\\' => vec!['\\', c],
                c => vec![c],
            })
            .collect();
        let pattern = format!("%{escaped}%");
        let filter = "(lower(title) LIKE $1 ESCAPE '\\' OR lower(description) LIKE $1 ESCAPE '\\')";
        let total: i64 = sqlx::query(&format!("SELECT COUNT(*) FROM presets WHERE {filter}"))
            .bind(&pattern)
            .fetch_one(&self.pool)
            .await?
            .try_get(0)?;
        let rows = sqlx::query(&format!(
            "SELECT id, current_revision, title, description, created_at, updated_at, \
             forked_from_id, forked_from_revision FROM presets WHERE {filter} \
             ORDER BY updated_at DESC, id LIMIT $2 OFFSET $3"
        ))
        .bind(&pattern)
        .bind(limit)
        .bind(offset)
        .fetch_all(&self.pool)
        .await?;
        let mut out = Vec::with_capacity(rows.len());
        for r in rows {
            let ff_id: Option<String> = r.try_get(6)?;
            let ff_rev: Option<i64> = r.try_get(7)?;
            let rev: i64 = r.try_get(1)?;
            out.push(PresetRow {
                id: r.try_get(0)?,
                revision: rev,
                current_revision: rev,
                content: PresetContent {
                    title: r.try_get(2)?,
                    description: r.try_get(3)?,
                    config_json: String::new(),
                    schema_version: 0,
                },
                created_at: r.try_get(4)?,
                updated_at: r.try_get(5)?,
                forked_from: ff_id.zip(ff_rev),
            });
        }
        Ok((out, total))
    }

    async fn update(
        &self,
        id: &str,
        token: &str,
        expected: Option<i64>,
        content: &PresetContent,
    ) -> StoreResult<PresetRow> {
        let now = now_rfc3339();
        let mut tx = self.pool.begin().await?;
        let set = "UPDATE presets SET current_revision = current_revision + 1, title = $1, \
                   description = $2, updated_at = $3 WHERE id = $4 AND owner_token_sha256 = $5";
        let q = match expected {
            Some(_) => format!("{set} AND current_revision = $6"),
            None => set.to_string(),
        };
        let mut query = sqlx::query(&q)
            .bind(&content.title)
            .bind(&content.description)
            .bind(&now)
            .bind(id)
            .bind(hash_token(token));
        if let Some(n) = expected {
            query = query.bind(n);
        }
        let done = query.execute(&mut *tx).await?;
        if done.rows_affected() != 1 {
            tx.rollback().await.ok();
            return Err(self.why_not(id, token).await);
        }
        let r = sqlx::query(
            "SELECT current_revision, created_at, forked_from_id, forked_from_revision \
             FROM presets WHERE id = $1",
        )
        .bind(id)
        .fetch_one(&mut *tx)
        .await?;
        let revision: i64 = r.try_get(0)?;
        let created_at: String = r.try_get(1)?;
        let ff_id: Option<String> = r.try_get(2)?;
        let ff_rev: Option<i64> = r.try_get(3)?;
        sqlx::query(
            "INSERT INTO preset_revisions (preset_id, revision, title, description, config, \
             schema_version, created_at) VALUES ($1, $2, $3, $4, $5, $6, $7)",
        )
        .bind(id)
        .bind(revision)
        .bind(&content.title)
        .bind(&content.description)
        .bind(&content.config_json)
        .bind(content.schema_version)
        .bind(&now)
        .execute(&mut *tx)
        .await?;
        tx.commit().await?;
        Ok(PresetRow {
            id: id.to_string(),
            revision,
            current_revision: revision,
            content: content.clone(),
            created_at,
            updated_at: now,
            forked_from: ff_id.zip(ff_rev),
        })
    }

    async fn delete(&self, id: &str, token: &str) -> StoreResult<()> {
        let mut tx = self.pool.begin().await?;
        let done = sqlx::query("DELETE FROM presets WHERE id = $1 AND owner_token_sha256 = $2")
            .bind(id)
            .bind(hash_token(token))
            .execute(&mut *tx)
            .await?;
        if done.rows_affected() != 1 {
            tx.rollback().await.ok();
            return Err(match self.why_not(id, token).await {
                StoreError::Conflict { .. } => StoreError::NotFound,
                e => e,
            });
        }
        sqlx::query("DELETE FROM preset_revisions WHERE preset_id = $1")
            .bind(id)
            .execute(&mut *tx)
            .await?;
        tx.commit().await?;
        Ok(())
    }

    async fn revisions(&self, id: &str) -> StoreResult<Vec<RevisionRow>> {
        let rows = sqlx::query(
            "SELECT revision, title, created_at FROM preset_revisions WHERE preset_id = $1 \
             ORDER BY revision",
        )
        .bind(id)
        .fetch_all(&self.pool)
        .await?;
        if rows.is_empty() {
            return Err(StoreError::NotFound);
        }
        rows.iter()
            .map(|r| {
                Ok(RevisionRow {
                    revision: r.try_get(0)?,
                    title: r.try_get(1)?,
                    created_at: r.try_get(2)?,
                })
            })
            .collect()
    }
}
