-- Presets and their immutable revisions. Portable SQL: the same file runs
-- on SQLite and PostgreSQL (through sqlx's Any driver).
CREATE TABLE presets (
    id TEXT PRIMARY KEY,
    owner_token_sha256 TEXT NOT NULL,
    current_revision BIGINT NOT NULL,
    title TEXT NOT NULL,
    description TEXT NOT NULL,
    created_at TEXT NOT NULL,
    updated_at TEXT NOT NULL,
    forked_from_id TEXT,
    forked_from_revision BIGINT
);

CREATE TABLE preset_revisions (
    preset_id TEXT NOT NULL,
    revision BIGINT NOT NULL,
    title TEXT NOT NULL,
    description TEXT NOT NULL,
    config TEXT NOT NULL,
    schema_version BIGINT NOT NULL,
    created_at TEXT NOT NULL,
    PRIMARY KEY (preset_id, revision)
);

CREATE INDEX presets_updated_at ON presets (updated_at);
