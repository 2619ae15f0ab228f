# Aerobat with PostgreSQL, for a shared lab or classroom server
# (docs/deployment.md):
#   docker compose up -d --build        # http://localhost:8080
#   docker compose down                 # stops both; the named volumes stay
# Presets and users' edits live in PostgreSQL (volume aerobat-postgres); the
# app's data directory (sweep jobs and their results) in aerobat-data.
# Set POSTGRES_PASSWORD in the environment or an .env file next to this one.
name: aerobat

services:
  app:
    build: .
    image: aerobat
    ports:
      - "8080:8080"
    environment:
      DATABASE_URL: postgres://aerobat:${POSTGRES_PASSWORD:-aerobat}@db:5432/aerobat
      RUST_LOG: ${RUST_LOG:-info}
    volumes:
      - aerobat-data:/data
    depends_on:
      db:
        condition: service_healthy
    healthcheck:
      test: ["CMD-SHELL", "curl -fsS http://127.0.0.1:8080/healthz >/dev/null || exit 1"]
      interval: 30s
      timeout: 5s
      start_period: 10s
      retries: 3
    # SIGTERM, then up to 10 s for open connections and the renderer to stop.
    stop_grace_period: 30s
    restart: unless-stopped

  db:
    image: postgres:15-bookworm
    environment:
      POSTGRES_USER: aerobat
      POSTGRES_PASSWORD: ${POSTGRES_PASSWORD:-aerobat}
      POSTGRES_DB: aerobat
    volumes:
      - aerobat-postgres:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U aerobat -d aerobat"]
      interval: 5s
      timeout: 3s
      retries: 20
    restart: unless-stopped

volumes:
  aerobat-data:
  aerobat-postgres:
