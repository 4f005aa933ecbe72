#!/usr/bin/env bash
# lock.sh STAPLES SCENE WORKDIR: one writer per directory (issue 25). While a run holds
# DIR/.lock, `staples run --resume DIR` and a second `staples run --out DIR` are refused
# (exit 1, one line naming the holder's pid and host) and write nothing; after SIGKILL
# of the holder (the kernel drops the lock; the file stays, naming a dead process) a
# resume is accepted; a run that ends cleanly removes the lock file, and no manifest
# lists it. measurements.csv never holds two runs' rows (t strictly increasing).
set -euo pipefail
staples=$1 scene=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
run=$work/L

wait_for() {  # wait_for FILE PATTERN: until FILE holds PATTERN (10 s at most)
  for _ in $(seq 500); do grep -q "$2" "$1" 2>/dev/null && return 0; sleep 0.02; done
  echo "FAIL: $1 never held $2"; return 1
}

"$staples" run "$scene" --out "$run" -q &
first=$!
trap 'kill -KILL $first 2>/dev/null || true' EXIT
wait_for "$run/.lock" "\"pid\":$first"
wait_for "$run/manifest.json" checkpoint
rows=$(wc -l < "$run/measurements.csv")

for attempt in "run --resume $run -q" "run $scene --out $run --overwrite -q"; do
  set +e; $staples $attempt 2> "$work/refused.err"; rc=$?; set -e
  [ "$rc" = 1 ] || { echo "FAIL: '$attempt' during the run exited $rc"; cat "$work/refused.err"; exit 1; }
  [ "$(wc -l < "$work/refused.err")" = 1 ] || { echo "FAIL: not one line"; cat "$work/refused.err"; exit 1; }
  grep -q "another staples is writing there (pid $first on host $(hostname))" "$work/refused.err" \
    || { echo "FAIL: the refusal does not name pid $first"; cat "$work/refused.err"; exit 1; }
  echo "refused while pid $first writes: $attempt"
done
kill -0 "$first" || { echo "FAIL: the first run ended early"; exit 1; }
[ "$(wc -l < "$run/measurements.csv")" -ge "$rows" ] || { echo "FAIL: measurements.csv shrank"; exit 1; }

kill -KILL "$first"
wait "$first" 2>/dev/null || true
[ -f "$run/.lock" ] || { echo "FAIL: expected the killed run's lock file to stay"; exit 1; }

# The lock is free: a resume is accepted and runs (stopped with SIGINT once it writes).
"$staples" run --resume "$run" -q 2> "$work/resume.err" &
second=$!
trap 'kill -KILL $second 2>/dev/null || true' EXIT
wait_for "$run/.lock" "\"pid\":$second"
sleep 0.3
kill -INT "$second"
set +e; wait "$second"; rc=$?; set -e
[ "$rc" = 130 ] || { echo "FAIL: the resume after SIGKILL exited $rc"; cat "$work/resume.err"; exit 1; }
echo "resumed after SIGKILL, interrupted cleanly (exit 130)"
[ ! -e "$run/.lock" ] || { echo "FAIL: the lock file stayed after a clean end"; exit 1; }
! grep -q '"\.lock"' "$run/manifest.json" || { echo "FAIL: the manifest lists the lock file"; exit 1; }
awk -F, 'NR > 1 { if (NR > 2 && $1 + 0 <= prev) { print "FAIL: t not increasing at line " NR; bad = 1 } prev = $1 + 0 }
         END { exit bad }' "$run/measurements.csv"
head -1 "$run/measurements.csv" | grep -q '^t,' || { echo "FAIL: measurements.csv does not start with t"; exit 1; }
echo "ok: measurements.csv has $(($(wc -l < "$run/measurements.csv") - 1)) rows of one run"
