//! SQLite, the embedded default: one file under the data directory, WAL
//! journal, `synchronous = FULL` (a committed write survives a crash of the
//! process and of the machine), migrations at start.

use std::path::Path;

use sqlx::Executor;
use sqlx::any::AnyPoolOptions;

use super::SqlStore;

/// Opens (creating it if needed) `data_dir/aerobat.db`.
pub async fn open(data_dir: &Path) -> anyhow::Result<SqlStore> {
    std::fs::create_dir_all(data_dir)
        .map_err(|e| anyhow::anyhow!("creating --data-dir {}: {e}", data_dir.display()))?;
    let dir = data_dir
        .canonicalize()
        .map_err(|e| anyhow::anyhow!("--data-dir {}: {e}", data_dir.display()))?;
    let file = dir.join("aerobat.db");
    let path = file
        .to_str()
        .ok_or_else(|| anyhow::anyhow!("--data-dir {} is not valid UTF-8", dir.display()))?;
    if path.contains(['?', '#']) {
        anyhow::bail!("--data-dir {path:?}: '?' and '#' are not allowed in the path");
    }
    open_url(&format!("sqlite://{path}?mode=rwc")).await
}

/// Opens a `sqlite:` URL.
pub async fn open_url(url: &str) -> anyhow::Result<SqlStore> {
    sqlx::any::install_default_drivers();
    let pool = AnyPoolOptions::new()
        .max_connections(8)
        .after_connect(|conn, _meta| {
            Box::pin(async move {
                conn.execute("PRAGMA journal_mode = WAL").await?;
                conn.execute("PRAGMA synchronous = FULL").await?;
                conn.execute("PRAGMA busy_timeout = 10000").await?;
                Ok(())
            })
        })
        .connect(url)
        .await
        .map_err(|e| anyhow::anyhow!("opening SQLite {url}: {e}"))?;
    SqlStore::new(pool, "sqlite").await
}
