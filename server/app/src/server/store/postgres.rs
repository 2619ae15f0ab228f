//! PostgreSQL, used when `DATABASE_URL` is a `postgres://` URL. The same SQL
//! as SQLite runs here ([`super::SqlStore`]).

use sqlx::any::AnyPoolOptions;

use super::SqlStore;

/// Connects and runs the migrations.
pub async fn open(url: &str) -> anyhow::Result<SqlStore> {
    sqlx::any::install_default_drivers();
    let pool = AnyPoolOptions::new()
        .max_connections(16)
        .acquire_timeout(std::time::Duration::from_secs(10))
        .connect(url)
        .await
        .map_err(|e| anyhow::anyhow!("connecting to PostgreSQL: {e}"))?;
    SqlStore::new(pool, "postgres").await
}
