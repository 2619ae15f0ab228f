#!/usr/bin/env bash
# Sweeps on a real Slurm (Debian's slurm-wlm + munge): a single-node cluster
# configured here in a temporary directory (tools/slurm/cluster.sh), then
#  1. a 4-task job array over assets/grids/table-3-1-slice.toml with
#     --simulate (`aerobat sweep slurm --submit`) and its merge job: the
#     merged CSV and Parquet equal (cmp) a single-machine sweep of the slice;
#  2. one array task cancelled mid-way (scancel), the merge refused naming
#     it, the task resubmitted alone: it resumes, and the merge still equals;
#  3. the server's Slurm backend: `aerobat serve --sweep-backend slurm`, a
#     sweep POSTed to /api/sweeps, polled until done, its results.csv and
#     results.parquet equal to the single-machine files; a second sweep
#     cancelled with DELETE while running: its Slurm jobs are scancelled and
#     its partial results kept; a sweep of one shard (2/3) split over the 4
#     tasks equals a single-machine sweep of that shard;
#  4. with --scaling: the slice as 1, 2 and 4 array tasks, wall times.
# Every daemon it starts is stopped on exit. Needs root (the daemons) and
# the release binary (target/release/aerobat).
#   tools/slurm/cluster-test.sh [--scaling]
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT=$(pwd)
BIN=$ROOT/target/release/aerobat
GRID=$ROOT/assets/grids/table-3-1-slice.toml
MAN=$ROOT/assets/presets/flip3-b1.json
SCALING=${1:-}
# shellcheck source=tools/slurm/cluster.sh
source "$ROOT/tools/slurm/cluster.sh"

SERVER_PID=""
cleanup() {
  [ -z "$SERVER_PID" ] || { kill "$SERVER_PID" 2>/dev/null || true; wait "$SERVER_PID" 2>/dev/null || true; }
  slurm_stop
}
trap cleanup EXIT

say() { printf '== slurm: %s\n' "$*"; }
now() { date +%s.%N; }
secs() { python3 -c "print(f'{$2 - $1:.1f}')"; }
fail() { echo "slurm test FAILED: $*" >&2; [ -z "$SLURM_TMP" ] || tail -n 20 "$SLURM_TMP"/log/*.log >&2 || true; exit 1; }

# Waits until none of the jobs $@ is in the queue (at most $WAIT_S s).
wait_jobs() {
  local ids
  ids=$(IFS=,; echo "$*")
  for _ in $(seq $((WAIT_S * 10))); do
    [ -z "$(squeue -h -j "$ids" 2>/dev/null)" ] && return 0
    sleep 0.1
  done
  squeue >&2; fail "jobs $ids still queued after ${WAIT_S}s"
}
WAIT_S=120

same() { # same A B: byte for byte
  cmp "$1" "$2" || fail "$1 differs from $2"
}

slurm_start 2 || fail "the cluster did not start"
T=$SLURM_TMP/work
mkdir -p "$T"
say "cluster up ($(sinfo -h -o '%P %D %c' | head -1) cpus), $(sinfo -V)"

t0=$(now)
"$BIN" sweep --grid "$GRID" --maneuver "$MAN" --simulate --threads 2 --out "$T/single" >/dev/null 2>"$T/single.log"
t_single=$(secs "$t0" "$(now)")
say "single-machine sweep of the slice (2 threads): ${t_single}s"

# 1. the array and its merge, submitted by `aerobat sweep slurm --submit`
t0=$(now)
"$BIN" sweep slurm --grid "$GRID" --maneuver "$MAN" --simulate --shards 4 --cpus-per-task 1 \
  --out "$T/run" --submit >"$T/submit.txt"
cat "$T/submit.txt"
ids=$(sed -n 's/^submitted array job \([0-9]*\) .* merge job \([0-9]*\) .*/\1 \2/p' "$T/submit.txt")
[ -n "$ids" ] || fail "no job ids in the submit output"
read -r array merge <<<"$ids"
wait_jobs "$array" "$merge"
t_array=$(secs "$t0" "$(now)")
for f in sweep.csv sweep.parquet; do same "$T/run/merged/$f" "$T/single/$f"; done
ls "$T/run"/sweep-shard-000{1,2,3,4}-of-0004.csv >/dev/null || fail "a shard file is missing"
say "4-task array + merge: ${t_array}s; merged CSV and Parquet equal the single-machine sweep (cmp)"

# 2. a task cancelled mid-way, resubmitted alone: it resumes
"$BIN" sweep slurm --grid "$GRID" --maneuver "$MAN" --simulate --shards 4 --cpus-per-task 1 \
  --out "$T/kill" --emit "$T/kill/job.sbatch" >/dev/null
array=$(sbatch --parsable "$T/kill/job.sbatch")
merge=$(sbatch --parsable --dependency=afterok:"$array" "$T/kill/job-merge.sbatch")
csv=$T/kill/sweep-shard-0002-of-0004.csv
for _ in $(seq 600); do
  [ -f "$csv" ] && [ "$(wc -l <"$csv")" -ge 200 ] && break
  sleep 0.02
done
scancel "${array}_1"
rows_at_cancel=$(( $(wc -l <"$csv") - 2 ))
wait_jobs "$array" "$merge"
[ ! -e "$T/kill/merged/sweep.csv" ] || fail "the merge ran after a cancelled task"
if "$BIN" sweep merge "$T/kill" --out "$T/kill/merged" 2>"$T/kill/merge-refused.txt"; then
  fail "a merge with a cancelled shard succeeded"
fi
grep -q "sweep-shard-0002-of-0004.csv" "$T/kill/merge-refused.txt" || fail "the refused merge does not name the shard: $(cat "$T/kill/merge-refused.txt")"
rows_before=$(( $(wc -l <"$csv") - 2 ))
[ "$rows_before" -lt 1620 ] || fail "task 1 finished (${rows_before} rows) before it was cancelled"
again=$(sbatch --parsable --array=1 "$T/kill/job.sbatch")
merge=$(sbatch --parsable --dependency=afterok:"$again" "$T/kill/job-merge.sbatch")
wait_jobs "$again" "$merge"
grep -q "($rows_before resumed)" "$T/kill/slurm-${again}_1.out" || fail "the resubmitted task did not resume its ${rows_before} rows: $(tail -3 "$T/kill/slurm-${again}_1.out")"
for f in sweep.csv sweep.parquet; do same "$T/kill/merged/$f" "$T/single/$f"; done
say "task 2/4 cancelled at ~${rows_at_cancel} rows (${rows_before} kept), resubmitted (--array=1): resumed; merge refused before, equal after (cmp)"

# 3. the server's Slurm backend
port=$(slurm_free_port)
"$BIN" serve --addr "127.0.0.1:$port" --data-dir "$T/data" --sweep-backend slurm \
  --slurm-shards 4 --slurm-poll-s 0.5 >"$T/server.log" 2>&1 &
SERVER_PID=$!
for _ in $(seq 100); do curl -sf "http://127.0.0.1:$port/healthz" >/dev/null && break; sleep 0.1; done
body=$(python3 -c 'import json,sys; print(json.dumps({"grid": open(sys.argv[1]).read(), "simulate": True, "maneuver": "flip3-b1", "plant": "rotor"}))' "$GRID")
t0=$(now)
id=$(curl -sf -X POST -H 'content-type: application/json' -d "$body" "http://127.0.0.1:$port/api/sweeps" \
  | python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])') || fail "POST /api/sweeps"
status=""
for _ in $(seq 1200); do
  status=$(curl -sf "http://127.0.0.1:$port/api/sweeps/$id" | python3 -c 'import json,sys; v=json.load(sys.stdin); print(v["status"], v["progress"]["done"], v["progress"]["total"])')
  case $status in done*|failed*|cancelled*) break ;; esac
  sleep 0.1
done
t_server=$(secs "$t0" "$(now)")
[ "${status%% *}" = done ] || { cat "$T/server.log" >&2; fail "the server's sweep ended '$status'"; }
curl -sf "http://127.0.0.1:$port/api/sweeps/$id/results.csv" -o "$T/server.csv"
curl -sf "http://127.0.0.1:$port/api/sweeps/$id/results.parquet" -o "$T/server.parquet"
same "$T/server.csv" "$T/single/sweep.csv"
same "$T/server.parquet" "$T/single/sweep.parquet"
curl -sf "http://127.0.0.1:$port/api/sweeps/$id" | python3 -c '
import json,sys; v=json.load(sys.stdin); s=v["summary"]
assert s["complete"] and s["rows"] == v["points"], s
assert s["best"]["row"]["status"] == "optimal", s["best"]
' || fail "the server's summary"
ls "$T/data/sweeps/$id/shards"/sweep-shard-000{1,2,3,4}-of-0004.csv >/dev/null || fail "the server's job ran no array"
say "server (--sweep-backend slurm): job $id done ($status) in ${t_server}s; results.csv and results.parquet equal the single-machine sweep (cmp)"
# a second sweep cancelled (DELETE) while its tasks run: scancel, partial results kept
id=$(curl -sf -X POST -H 'content-type: application/json' -d "$body" "http://127.0.0.1:$port/api/sweeps" \
  | python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])') || fail "POST /api/sweeps (2)"
for _ in $(seq 600); do
  done_rows=$(curl -sf "http://127.0.0.1:$port/api/sweeps/$id" | python3 -c 'import json,sys; print(json.load(sys.stdin)["progress"]["done"])')
  [ "$done_rows" -ge 100 ] && break
  sleep 0.05
done
curl -sf -X DELETE "http://127.0.0.1:$port/api/sweeps/$id" >/dev/null || fail "DELETE /api/sweeps/$id"
for _ in $(seq 200); do
  status=$(curl -sf "http://127.0.0.1:$port/api/sweeps/$id" | python3 -c 'import json,sys; v=json.load(sys.stdin); print(v["status"], v["progress"]["done"])')
  case $status in cancelled*|done*|failed*) break ;; esac
  sleep 0.1
done
[ "${status%% *}" = cancelled ] || fail "the cancelled sweep ended '$status'"
ids=$(python3 -c 'import json,sys; v=json.load(open(sys.argv[1])); print(v["array"] + "," + v["merge"])' "$T/data/sweeps/$id/slurm.json")
WAIT_S=30 wait_jobs "$ids"
curl -sf "http://127.0.0.1:$port/api/sweeps/$id/results.csv" -o "$T/cancelled.csv" || fail "results.csv of a cancelled job"
rows=$(( $(wc -l <"$T/cancelled.csv") - 2 ))
[ "$rows" -gt 0 ] && [ "$rows" -lt 6480 ] || fail "the cancelled job's CSV has $rows rows"
say "server: job $id cancelled (DELETE) at ${status#* } rows: its Slurm jobs $ids scancelled, results.csv keeps $rows rows"
# a sweep of one shard (2/3) of the slice: its 4 tasks split that shard
"$BIN" sweep --grid "$GRID" --shard 2/3 --threads 2 --out "$T/single-shard" >/dev/null 2>"$T/single-shard.log"
body=$(python3 -c 'import json,sys; print(json.dumps({"grid": open(sys.argv[1]).read(), "shard": "2/3"}))' "$GRID")
id=$(curl -sf -X POST -H 'content-type: application/json' -d "$body" "http://127.0.0.1:$port/api/sweeps" \
  | python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])') || fail "POST /api/sweeps (shard 2/3)"
for _ in $(seq 1200); do
  status=$(curl -sf "http://127.0.0.1:$port/api/sweeps/$id" | python3 -c 'import json,sys; v=json.load(sys.stdin); print(v["status"], v["progress"]["done"], v["progress"]["total"])')
  case $status in done*|failed*|cancelled*) break ;; esac
  sleep 0.1
done
[ "${status%% *}" = done ] || { cat "$T/server.log" >&2; fail "the server's shard sweep ended '$status'"; }
curl -sf "http://127.0.0.1:$port/api/sweeps/$id/results.csv" -o "$T/server-shard.csv"
curl -sf "http://127.0.0.1:$port/api/sweeps/$id/results.parquet" -o "$T/server-shard.parquet"
same "$T/server-shard.csv" "$T/single-shard/sweep-shard-0002-of-0003.csv"
same "$T/server-shard.parquet" "$T/single-shard/sweep-shard-0002-of-0003.parquet"
ls "$T/data/sweeps/$id/shards"/sweep-shard-00{02,05,08,11}-of-0012.csv >/dev/null || fail "the shard job ran no array"
say "server: shard 2/3 as 4 tasks (2/12, 5/12, 8/12, 11/12) and a merge: results equal a single-machine sweep of 2/3 (cmp)"
kill "$SERVER_PID"; wait "$SERVER_PID" 2>/dev/null || true; SERVER_PID=""

# 4. scaling: the same slice as 1, 2 and 4 array tasks (1 CPU each)
if [ "$SCALING" = --scaling ]; then
  for n in 1 2 4; do
    t0=$(now)
    "$BIN" sweep slurm --grid "$GRID" --maneuver "$MAN" --simulate --shards "$n" --cpus-per-task 1 \
      --out "$T/scale-$n" --submit >"$T/scale-$n.txt"
    read -r array merge <<<"$(sed -n 's/^submitted array job \([0-9]*\) .* merge job \([0-9]*\) .*/\1 \2/p' "$T/scale-$n.txt")"
    wait_jobs "$array" "$merge"
    same "$T/scale-$n/merged/sweep.csv" "$T/single/sweep.csv"
    say "scaling: $n task(s) + merge: $(secs "$t0" "$(now)")s"
  done
fi
say "all Slurm checks passed"
