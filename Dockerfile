# Aerobat server image: `aerobat serve` on 0.0.0.0:8080 with the web app, the
# SQLite store under /data (or PostgreSQL with DATABASE_URL) and the renderer
# on Mesa's software Vulkan driver (lavapipe). docs/deployment.md.
#
#   docker build -t aerobat .
#   docker run -p 8080:8080 -v aerobat-data:/data aerobat
#
# Three stages: the web bundle (Node), the binary (Rust, linked to Debian's
# prebuilt reference BLAS/LAPACK for clarabel), and a slim Debian runtime.

# --- web bundle: npm ci + type-checked Vite build of web/ into web/dist ---
FROM node:20-bookworm-slim AS web
WORKDIR /src/web
COPY web/package.json web/package-lock.json ./
RUN --mount=type=cache,id=aerobat-npm,target=/root/.npm \
    npm ci --no-audit --no-fund
COPY web/ ./
RUN npm run build

# --- the `aerobat` binary ---
FROM rust:1.95-bookworm AS build
RUN apt-get update -q \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends liblapack-dev libblas-dev pkg-config \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY Cargo.toml Cargo.lock clippy.toml ./
COPY assets assets
COPY server server
COPY tools tools
# The registry and the target directory are build caches (kept between builds
# by the builder, never in a layer); the binary leaves the cache by `cp`.
RUN --mount=type=cache,id=aerobat-cargo-registry,target=/usr/local/cargo/registry \
    --mount=type=cache,id=aerobat-cargo-git,target=/usr/local/cargo/git \
    --mount=type=cache,id=aerobat-target,target=/src/target \
    cargo build --release --locked -p aerobat \
 && install -D -m 0755 target/release/aerobat /out/aerobat

# --- runtime ---
FROM debian:bookworm-slim
# Mesa's software Vulkan (lavapipe) and GL (llvmpipe via EGL) drivers for the
# headless renderer (docs/render.md); the reference BLAS/LAPACK the binary
# links (docs/lmi.md); curl for the health check.
RUN apt-get update -q \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
      libvulkan1 mesa-vulkan-drivers libegl1 libegl-mesa0 libgl1-mesa-dri liblapack3 libblas3 ca-certificates curl \
 && rm -rf /var/lib/apt/lists/*
RUN groupadd --system --gid 10001 aerobat \
 && useradd --system --uid 10001 --gid aerobat --home-dir /data --no-create-home --shell /usr/sbin/nologin aerobat \
 && mkdir -p /data /run/aerobat \
 && chown aerobat:aerobat /data /run/aerobat \
 && chmod 0700 /run/aerobat
COPY --from=build /out/aerobat /usr/local/bin/aerobat
# Every shared library the binary needs is here.
RUN ! ldd /usr/local/bin/aerobat | grep 'not found'
COPY --from=web /src/web/dist /opt/aerobat/web/dist
COPY assets /opt/aerobat/assets
# Every `aerobat serve` option also reads an environment variable
# (`aerobat serve --help`); these are the image's defaults.
ENV AEROBAT_ADDR=0.0.0.0:8080 \
    AEROBAT_DATA_DIR=/data \
    AEROBAT_WEB_DIR=/opt/aerobat/web/dist \
    WGPU_BACKEND=vulkan \
    XDG_RUNTIME_DIR=/run/aerobat
WORKDIR /opt/aerobat
USER aerobat
EXPOSE 8080
VOLUME /data
HEALTHCHECK --interval=30s --timeout=5s --start-period=10s --retries=3 \
    CMD curl -fsS "http://127.0.0.1:${AEROBAT_ADDR##*:}/healthz" >/dev/null || exit 1
# Exec form: the server is PID 1 and handles SIGTERM itself (graceful
# shutdown, at most 10 s for open connections).
ENTRYPOINT ["/usr/local/bin/aerobat", "serve"]
