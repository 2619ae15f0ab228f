#!/usr/bin/env bash
# Builds the top-level Dockerfile, unchanged, with buildah (no Docker engine
# here) and smoke-tests the image:
#   1. stand-ins for the images its FROM lines name (standins.sh; no registry
#      is reachable, nothing is pulled: --pull=never);
#   2. buildah bud --isolation chroot --layers --format docker (the docker
#      format keeps HEALTHCHECK);
#   3. the server started from the image's own ENTRYPOINT and CMD, as the
#      image's user, with AEROBAT_ADDR on a free loopback port (as
#      `docker run -e`); then: /healthz, the image's HEALTHCHECK command run
#      inside the container, the web bundle at /, the triple flip over
#      POST /api/simulate, a thumbnail PNG drawn on lavapipe (Mesa's software
#      Vulkan driver), and SIGTERM: a clean exit (status 0) within 20 s;
#   4. with AEROBAT_TEST_POSTGRES_URL set (./dev test starts a PostgreSQL),
#      the image again with DATABASE_URL: /healthz says postgres, a preset
#      is stored and read back, SIGTERM as above.
# The working container is removed afterwards. A second run reuses the
# stand-ins and buildah's layer and cache-mount caches.
# Usage (as root): tools/container/smoke.sh     Env: AEROBAT_IMAGE (localhost/aerobat:ci)
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT=$(pwd)

IMAGE=${AEROBAT_IMAGE:-localhost/aerobat:ci}
OUT=$ROOT/target/container
mkdir -p "$OUT"

log() { printf '== container: %s\n' "$*"; }
fail() {
  echo "container smoke test FAILED: $*" >&2
  exit 1
}

[ "$(id -u)" = 0 ] || fail "run as root (buildah --isolation chroot)"

# Short names resolve as Docker resolves them (docker.io/library/...), from
# local storage only.
REGISTRIES=$OUT/registries.conf
cat >"$REGISTRIES" <<'EOF'
unqualified-search-registries = ["docker.io"]
short-name-mode = "permissive"
EOF
export CONTAINERS_REGISTRIES_CONF=$REGISTRIES

t_start=$(date +%s)
tools/container/standins.sh Dockerfile
t_standins=$(date +%s)

log "buildah bud -t $IMAGE . (log: $OUT/build.log)"
if ! buildah bud --isolation chroot --layers --force-rm --format docker --pull=never \
  -f Dockerfile -t "$IMAGE" . >"$OUT/build.log" 2>&1; then
  tail -n 60 "$OUT/build.log" >&2
  fail "buildah bud"
fi
t_built=$(date +%s)
size=$(buildah images --format '{{.Size}}' "$IMAGE" | head -n 1)
log "built $IMAGE in $((t_built - t_standins)) s, $size"

# The image's own start command and user (docker format).
buildah inspect --type image "$IMAGE" >"$OUT/image.json"
image_json() { python3 -c 'import json, sys; print(json.dumps(json.load(open(sys.argv[1]))["Docker"]["config"].get(sys.argv[2])))' "$OUT/image.json" "$1"; }
mapfile -d '' -t argv < <(python3 -c '
import json, sys
argv = (json.loads(sys.argv[1]) or []) + (json.loads(sys.argv[2]) or [])
sys.stdout.write("".join(a + "\0" for a in argv))' "$(image_json Entrypoint)" "$(image_json Cmd)")
[ ${#argv[@]} -gt 0 ] || fail "the image has no ENTRYPOINT or CMD"
user=$(image_json User | python3 -c 'import json, sys; print(json.load(sys.stdin))')
case "$user" in
  "" | root | root:* | 0 | 0:*) fail "the image runs as root (USER '$user')" ;;
esac
healthcheck=$(image_json Healthcheck)
grep -q '/healthz' <<<"$healthcheck" || fail "no HEALTHCHECK on /healthz: $healthcheck"
log "entrypoint: ${argv[*]} (user $user)"

port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
base=http://127.0.0.1:$port
ctr=""
run_pid=""
cleanup() {
  if [ -n "$run_pid" ] && kill -0 "$run_pid" 2>/dev/null; then
    kill -TERM "$(server_pid)" 2>/dev/null || kill "$run_pid" 2>/dev/null || true
    wait "$run_pid" 2>/dev/null || true
  fi
  [ -z "$ctr" ] || buildah rm "$ctr" >/dev/null 2>&1 || true
}
trap cleanup EXIT
# The process listening on $port (the server inside the container).
server_pid() { ss -Hltnp "sport = :$port" | grep -o 'pid=[0-9]*' | head -n 1 | cut -d= -f2; }

ctr=$(buildah from --pull=never --name "aerobat-smoke-$$" "$IMAGE")
buildah config --env "AEROBAT_ADDR=127.0.0.1:$port" --env AEROBAT_LOG_FORMAT=json "$ctr"

# Starts the image's command in the working container (its env, user and
# working directory) and waits for /healthz; sets run_pid and pid.
start_server() {
  buildah run --isolation chroot "$ctr" -- "${argv[@]}" >"$OUT/server.log" 2>&1 &
  run_pid=$!
  log "waiting for $base/healthz"
  for _ in $(seq 150); do
    curl -sf "$base/healthz" >"$OUT/healthz.json" 2>/dev/null && break
    kill -0 "$run_pid" 2>/dev/null || { cat "$OUT/server.log" >&2; fail "the server exited"; }
    sleep 0.2
  done
  curl -sf "$base/healthz" >"$OUT/healthz.json" || { cat "$OUT/server.log" >&2; fail "no /healthz"; }
  pid=$(server_pid)
  [ -n "$pid" ] || fail "no process listens on port $port"
  local uid
  uid=$(awk '/^Uid:/ {print $2}' "/proc/$pid/status")
  [ "$uid" != 0 ] || fail "the server runs as root"
}

# SIGTERM to the server: exit status 0 within 20 s, "stopped" logged.
stop_server() {
  log "SIGTERM to the server (pid $pid)"
  kill -TERM "$pid"
  local rc=""
  for _ in $(seq 100); do
    if ! kill -0 "$run_pid" 2>/dev/null; then
      rc=0
      wait "$run_pid" || rc=$?
      break
    fi
    sleep 0.2
  done
  [ -n "$rc" ] || fail "still running 20 s after SIGTERM"
  [ "$rc" = 0 ] || { tail -n 20 "$OUT/server.log" >&2; fail "exit status $rc after SIGTERM"; }
  grep -q '"stopped"' "$OUT/server.log" || fail "no 'stopped' in the log after SIGTERM"
  run_pid=""
}

start_server
log "the image's HEALTHCHECK, inside the container"
hc_cmd=$(python3 -c '
import json, shlex, sys
t = json.loads(sys.argv[1])["Test"]
print(t[1] if t[0] == "CMD-SHELL" else " ".join(shlex.quote(a) for a in t[1:]))' "$healthcheck")
buildah run --isolation chroot "$ctr" -- /bin/sh -c "$hc_cmd" || fail "HEALTHCHECK: $hc_cmd"

curl -sf "$base/" -o "$OUT/index.html" || fail "GET /"
curl -sf -H 'Content-Type: application/json' \
  --data-binary @<(python3 -c 'import json; print(json.dumps({"config": json.load(open("assets/presets/triple-flip.json"))}))') \
  "$base/api/simulate" -o "$OUT/triple-flip.json" || fail "POST /api/simulate"
curl -sf "$base/api/presets/triple-flip/thumbnail.png" -o "$OUT/thumbnail.png" || fail "GET thumbnail.png"

python3 - "$OUT" <<'EOF' || fail "checks of the answers"
import json, struct, sys, zlib
out = sys.argv[1]

health = json.load(open(f"{out}/healthz.json"))
assert health["status"] == "ok" and health["database"] == "sqlite", health

index = open(f"{out}/index.html").read().lower()
assert "<!doctype html" in index and "<script" in index, "GET / is not the web bundle"

run = json.load(open(f"{out}/triple-flip.json"))
m = run["metrics"]
assert run["kind"] == "simulation" and run["exit"] == "completed", (run["kind"], run["exit"])
assert run["crash"] is None and m["crashed"] is False, "the triple flip crashed"
assert len(m["maneuvers"]) == 1, m["maneuvers"]
assert 0 < m["rho_rad"] < 3.2, m["rho_rad"]   # a real run: ρ in (0, π]
assert m["duration_s"] > 1, m["duration_s"]
t = run["telemetry"]["t_s"]
assert len(t) > 100 and t[-1] > 1, len(t)

# The PNG: decoded (zlib + the five filters), 320x180 by default, a drawing
# rather than a blank frame.
data = open(f"{out}/thumbnail.png", "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
pos, idat, ihdr = 8, b"", None
while pos < len(data):
    n, kind = struct.unpack(">I4s", data[pos:pos + 8])
    body = data[pos + 8:pos + 8 + n]
    if kind == b"IHDR":
        ihdr = struct.unpack(">IIBBBBB", body)
    elif kind == b"IDAT":
        idat += body
    pos += 12 + n
w, h, depth, color = ihdr[:4]
assert (w, h) == (320, 180) and depth == 8 and color in (2, 6), ihdr
bpp = 3 if color == 2 else 4
raw, stride = zlib.decompress(idat), w * bpp
rows, prev = [], bytearray(stride)
for y in range(h):
    f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
    for i in range(stride):
        a = line[i - bpp] if i >= bpp else 0
        b, c = prev[i], prev[i - bpp] if i >= bpp else 0
        if f == 1: line[i] = (line[i] + a) & 255
        elif f == 2: line[i] = (line[i] + b) & 255
        elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
        elif f == 4:
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    rows.append(bytes(line))
    prev = line
pixels = [r[i:i + 3] for r in rows for i in range(0, stride, bpp)]
background = max(set(pixels), key=pixels.count)
drawn = sum(p != background for p in pixels) / len(pixels)
colours = len(set(pixels))
assert colours >= 64 and drawn > 0.02, (colours, drawn)
print(f"== container: triple flip rho {m['rho_rad']:.4f} rad, {len(t)} samples; "
      f"thumbnail {w}x{h}, {colours} colours, {drawn:.1%} drawn")
EOF

# The renderer ran on the software Vulkan driver (lavapipe's adapter is
# named llvmpipe).
grep 'renderer ready' "$OUT/server.log" | grep -q '"backend":"vulkan"' || { cat "$OUT/server.log" >&2; fail "the renderer is not on Vulkan"; }
grep 'renderer ready' "$OUT/server.log" | grep -q 'llvmpipe' || fail "the Vulkan adapter is not lavapipe"

stop_server

# With a PostgreSQL to reach (./dev test starts one), the same image on
# DATABASE_URL: /healthz names the store, a preset round-trips.
if [ -n "${AEROBAT_TEST_POSTGRES_URL:-}" ]; then
  log "DATABASE_URL: PostgreSQL"
  buildah config --env "DATABASE_URL=$AEROBAT_TEST_POSTGRES_URL" "$ctr"
  start_server
  python3 -c 'import json, sys; h = json.load(open(sys.argv[1])); assert h["database"] == "postgres", h' \
    "$OUT/healthz.json" || fail "/healthz with DATABASE_URL: $(cat "$OUT/healthz.json")"
  curl -sf -H 'Content-Type: application/json' \
    --data-binary @<(python3 -c 'import json; print(json.dumps({"title": "container smoke", "description": "", "config": json.load(open("assets/presets/triple-flip.json"))}))') \
    "$base/api/presets" -o "$OUT/preset.json" || fail "POST /api/presets on PostgreSQL"
  id=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["id"])' "$OUT/preset.json")
  curl -sf "$base/api/presets/$id" >/dev/null || fail "GET /api/presets/$id on PostgreSQL"
  stop_server
fi
t_end=$(date +%s)
log "passed: stand-ins $((t_standins - t_start)) s, image build $((t_built - t_standins)) s, smoke test $((t_end - t_built)) s; $IMAGE $size"
