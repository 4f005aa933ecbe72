#!/usr/bin/env bash
# render_resume.sh STAPLES SCENE WORKDIR
# Runs SCENE (with a [render] table) uninterrupted, then again stopped by SIGINT part way
# and resumed. The resumed run must write the same PNG frames, byte for byte, keep the
# first video and go on in movie.part2.mp4. Resuming the finished run again does nothing.
set -euo pipefail
staples=$1 scene=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
ref=$work/reference run=$work/interrupted

start=$(date +%s.%N)
"$staples" run "$scene" --out "$ref" -q
wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
echo "uninterrupted run: ${wall} s, $(ls "$ref/frames" | wc -l) frames"

stopped=0
for fraction in 0.5 0.3 0.15 0.08; do
  rm -rf "$run"
  "$staples" run "$scene" --out "$run" -q &
  pid=$!
  sleep "$(awk -v w="$wall" -v f="$fraction" 'BEGIN { printf "%.3f", w * f }')"
  kill -INT "$pid" 2>/dev/null || true
  set +e; wait "$pid"; rc=$?; set -e
  if [ "$rc" -eq 130 ] && [ -f "$run/checkpoint" ]; then stopped=1; break; fi
  [ "$rc" -eq 0 ] || { echo "FAIL: the run exited with $rc"; exit 1; }
done
[ "$stopped" -eq 1 ] || { echo "FAIL: could not interrupt the run"; exit 1; }
before=$(ls "$run/frames" | wc -l)
echo "interrupted after $before frames"
"$staples" run --resume "$run" -q

status=0
if diff -r "$ref/frames" "$run/frames" > /dev/null; then
  echo "identical: $(ls "$run/frames" | wc -l) PNG frames"
else
  echo "FAIL: the PNG frames differ"; status=1
fi
[ -s "$run/movie.mp4" ] || { echo "FAIL: the first video was not kept"; status=1; }
[ -s "$run/movie.part2.mp4" ] || { echo "FAIL: no movie.part2.mp4"; status=1; }

# Resuming a finished run: exit 0, a message, and no new file.
listing=$(ls -R "$run")
"$staples" run --resume "$run" 2> "$work/again.txt"
grep -q "nothing to resume" "$work/again.txt" || { echo "FAIL: no 'nothing to resume' message"; status=1; }
[ "$listing" = "$(ls -R "$run")" ] || { echo "FAIL: resuming a finished run changed its files"; status=1; }
exit $status
