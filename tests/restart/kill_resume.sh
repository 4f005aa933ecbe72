#!/usr/bin/env bash
# kill_resume.sh STAPLES SCENE WORKDIR [KILLS] [SIGNAL]
# Runs SCENE uninterrupted, then again killed with SIGNAL (default KILL; INT and TERM
# stop it cleanly) at random moments KILLS times (default 5), resuming with
# `staples run --resume` after each kill, and requires measurements.csv,
# trajectory.xyz, final.xyz and the observables' outputs to be byte-identical to the
# uninterrupted run's.
set -euo pipefail
staples=$1 scene=$2 work=$3 kills=${4:-5} sig=${5:-KILL}
RANDOM=${STAPLES_TEST_SEED:-4242}
rm -rf "$work" && mkdir -p "$work"
ref=$work/reference run=$work/killed

start=$(date +%s.%N)
"$staples" run "$scene" --out "$ref" -q
wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
echo "uninterrupted run: ${wall} s"

# Launches the next attempt in the background: from scratch until a checkpoint exists.
launch() {
  if [ -f "$run/checkpoint" ]; then
    "$staples" run --resume "$run" -q &
  else
    "$staples" run "$scene" --out "$run" -q &
  fi
  pid=$!
}

done_kills=0 attempts=0
while [ "$done_kills" -lt "$kills" ]; do
  attempts=$((attempts + 1))
  [ "$attempts" -le $((kills * 4)) ] || { echo "FAIL: could not land $kills kills"; exit 1; }
  launch
  # A random moment within the first 60 % of the run's length (at least 20 ms).
  delay=$(awk -v w="$wall" -v r="$RANDOM" 'BEGIN { printf "%.3f", 0.02 + 0.6 * w * r / 32768 }')
  sleep "$delay"
  kill -"$sig" "$pid" 2>/dev/null || true
  set +e; wait "$pid"; rc=$?; set -e
  if [ "$rc" -eq 0 ]; then
    # It finished before the signal: start the killed run again from scratch.
    rm -rf "$run"
  elif [ "$rc" -eq 137 ] || [ "$rc" -eq 130 ]; then
    done_kills=$((done_kills + 1))
    step=$(sed -n 's/^stage \(.*\)$/\1/p' "$run/checkpoint" 2>/dev/null || echo none)
    echo "SIG$sig $done_kills after ${delay} s (exit $rc; checkpoint at stage, step: $step)"
  else
    echo "FAIL: the run exited with $rc"; exit 1
  fi
done
if [ -f "$run/checkpoint" ]; then
  "$staples" run --resume "$run" -q
else
  "$staples" run "$scene" --out "$run" -q
fi

status=0
for f in measurements.csv trajectory.xyz final.xyz observables.json; do
  if [ -f "$ref/$f" ] || [ -f "$run/$f" ]; then
    if cmp "$ref/$f" "$run/$f"; then echo "identical: $f ($(wc -c < "$ref/$f") bytes)"
    else echo "FAIL: $f differs"; status=1; fi
  fi
done
# Every other output of the observables (CSV files) too.
for f in "$ref"/*.csv; do
  b=$(basename "$f")
  cmp -s "$f" "$run/$b" || { echo "FAIL: $b differs"; status=1; }
done
grep -q '"status": "ok"' "$run/summary.json" || { echo "FAIL: the resumed run did not end ok"; status=1; }
exit $status
