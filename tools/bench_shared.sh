#!/usr/bin/env bash
# tools/bench_shared.sh [STAPLES] [STEPS]: issue 28's shared-machine table, for a quiet
# machine (docs/performance-threads.md). `staples run` on bench/scenes/throughput-shear.toml
# (N = 1024 at phi = 0.55, Heun shear, dt = 0.02) for STEPS steps (default 100000, about
# 10-20 s a run on one quiet core), printing steps/s (steps / wall_seconds of summary.json):
#   - alone, and beside 1 and 4 busy processes (`sh -c 'while :; do :; done'`):
#     1 thread; the default threads (adaptive); the default with adaptation off
#     (STAPLES_ADAPTIVE_THREADS=0, the fixed team of before)
#   - two runs side by side, each with 1 thread, the default, the default without adaptation
#     (their steps/s summed)
# and each row's ratio to 1 thread. STAPLES defaults to build/staples.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
staples=${1:-$here/build/staples}
steps=${2:-100000}
scene=$here/bench/scenes/throughput-shear.toml
[ -x "$staples" ] || { echo "bench_shared.sh: no staples at $staples (build it first)" >&2; exit 1; }
duration=$(python3 -c "print($steps * 0.02)")
work=$(mktemp -d)
busy_pids=()
stop_busy() {
  for p in "${busy_pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${busy_pids[@]}"; do wait "$p" 2>/dev/null || true; done
  busy_pids=()
}
trap 'stop_busy; rm -rf "$work"' EXIT
start_busy() {
  for ((i = 0; i < $1; ++i)); do sh -c 'while :; do :; done' & busy_pids+=($!); done
  sleep 1
}

rate() {  # steps/s of the run in DIR
  python3 -c 'import json, sys
j = json.load(open(sys.argv[1] + "/summary.json"))
print("%.0f" % (j["steps"] / j["wall_seconds"]))' "$1"
}

# one NAME ENV... -- ARGS...: one run; prints its steps/s
one() {
  local name=$1; shift
  local envs=()
  while [ "$1" != "--" ]; do envs+=("$1"); shift; done
  shift
  env "${envs[@]}" "$staples" run "$scene" --set "stage.0.duration=$duration" --out "$work/$name" --quiet "$@"
  rate "$work/$name"
}

# pair NAME ENV... -- ARGS...: two runs side by side; prints their steps/s summed
pair() {
  local name=$1; shift
  local envs=()
  while [ "$1" != "--" ]; do envs+=("$1"); shift; done
  shift
  env "${envs[@]}" "$staples" run "$scene" --set "stage.0.duration=$duration" --out "$work/${name}_a" --quiet "$@" &
  local a=$!
  env "${envs[@]}" "$staples" run "$scene" --set "stage.0.duration=$duration" --out "$work/${name}_b" --quiet "$@" &
  local b=$!
  wait "$a" "$b"
  python3 -c "print($(rate "$work/${name}_a") + $(rate "$work/${name}_b"))"
}

ratio() { python3 -c "print('%.2f' % ($1 / $2))"; }

echo "staples $("$staples" --version | head -1); $steps steps a run; CPUs: $(nproc) (available to this shell)"
printf '%-28s %12s %14s %14s %10s %10s\n' "" "1 thread" "default" "no adaptation" "default/1" "no adapt/1"
for n in 0 1 4; do
  start_busy "$n"
  t1=$(one "b${n}_t1" STAPLES_ADAPTIVE_THREADS=1 -- --threads 1)
  td=$(one "b${n}_def" STAPLES_ADAPTIVE_THREADS=1 --)
  tf=$(one "b${n}_fix" STAPLES_ADAPTIVE_THREADS=0 --)
  stop_busy
  printf '%-28s %12s %14s %14s %10s %10s\n' "$n busy beside it (steps/s)" "$t1" "$td" "$tf" "$(ratio "$td" "$t1")" "$(ratio "$tf" "$t1")"
done
p1=$(pair p_t1 STAPLES_ADAPTIVE_THREADS=1 -- --threads 1)
pd=$(pair p_def STAPLES_ADAPTIVE_THREADS=1 --)
pf=$(pair p_fix STAPLES_ADAPTIVE_THREADS=0 --)
printf '%-28s %12s %14s %14s %10s %10s\n' "two side by side (sum)" "$p1" "$pd" "$pf" "$(ratio "$pd" "$p1")" "$(ratio "$pf" "$p1")"
