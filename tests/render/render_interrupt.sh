#!/bin/bash
# `staples render` stopped by SIGINT halfway: exit status 130, and the movie written so
# far is finished (index present, at the front: faststart), with fewer frames than the
# trajectory has.  Usage: render_interrupt.sh STAPLES SCRATCH_DIR
set -euo pipefail
staples=$1
dir=$2
rm -rf "$dir"
mkdir -p "$dir"
cat > "$dir/scene.toml" <<'TOML'
[system]
N = 64
phi0 = 0.3
seed = 2
[integrator]
method = "euler"
dt = 0.02
[[stage]]
protocol = "shear"
rate = 0.01
duration = 40.0
[output]
dir = "run"
every = 10.0
trajectory_every = 0.02
checkpoint_every = 0
TOML
(cd "$dir" && "$staples" run scene.toml --quiet)
frames=$(grep -c '^64$' "$dir/run/trajectory.xyz")
echo "trajectory: $frames frames"

"$staples" render "$dir/run/trajectory.xyz" --out "$dir/movie" --video cut.mp4 --size 512x512 \
    > "$dir/summary.json" 2> "$dir/stderr.txt" &
pid=$!
# Interrupt once the movie exists and some frames went in.
for _ in $(seq 1 200); do
    [ -s "$dir/movie/cut.mp4" ] && break
    sleep 0.05
done
sleep 1
kill -INT "$pid"
status=0
wait "$pid" || status=$?
cat "$dir/stderr.txt"
if [ "$status" -ne 130 ]; then
    echo "FAIL: exit status $status, expected 130 (was the render already over?)"
    exit 1
fi
python3 - "$dir/movie/cut.mp4" "$dir/summary.json" "$frames" <<'PY'
import json, struct, sys
data = open(sys.argv[1], "rb").read()
boxes, at = [], 0
while at + 8 <= len(data):
    size, kind = struct.unpack(">I4s", data[at:at + 8])
    if size == 1:
        size = struct.unpack(">Q", data[at + 8:at + 16])[0]
    boxes.append(kind.decode("latin-1"))
    if size < 8:
        break
    at += size
print("boxes:", boxes)
assert "moov" in boxes, "no index: the file was not finished"
assert "mdat" in boxes
assert boxes.index("moov") < boxes.index("mdat"), "index after the media data: not faststart"
summary = json.loads(open(sys.argv[2]).read())
written, total = summary["video"]["frames"], int(sys.argv[3])
print("frames written:", written, "of", total)
assert 0 < written < total, "expected part of the trajectory"
assert summary["frames"] == written, "every frame drawn went into the movie"
PY
echo PASS
