#!/usr/bin/env bash
# provenance.sh STAPLES SCENE WORKDIR
# summary.json records version, scene_hash (FNV-1a-64 of scene.toml as written), seed and
# the command line; a resume refuses a scene.toml edited since the checkpoint, refuses a
# missing checkpoint, and resuming a finished run changes none of its outputs.
set -euo pipefail
staples=$1 scene=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
out=$work/run
"$staples" run "$scene" --out "$out" -q --set system.seed=99
python3 - "$out" <<'PY'
import json, sys
d = sys.argv[1]
j = json.load(open(d + "/summary.json"))
h = 0xcbf29ce484222325
for b in open(d + "/scene.toml", "rb").read():
    h = ((h ^ b) * 0x100000001b3) & 0xffffffffffffffff
assert j["scene_hash"] == "%016x" % h, (j["scene_hash"], "%016x" % h)
assert j["seed"] == 99, j["seed"]
assert "system.seed=99" in j["command"], j["command"]
assert j["version"], j
assert j["resumed"] is False
print("summary.json: version", j["version"], "scene_hash", j["scene_hash"], "seed", j["seed"])
PY
# Resuming a finished run: nothing to do, the same outputs.
cp "$out/final.xyz" "$work/final.before"
cp "$out/measurements.csv" "$work/measurements.before"
"$staples" run --resume "$out" -q
cmp "$out/final.xyz" "$work/final.before"
cmp "$out/measurements.csv" "$work/measurements.before"
# An edited scene is refused (exit 1, a message naming the checkpoint).
echo "# edited" >> "$out/scene.toml"
if "$staples" run --resume "$out" -q 2> "$work/err.txt"; then echo "FAIL: resumed an edited scene"; exit 1; fi
grep -q "scene.toml has changed" "$work/err.txt" || { cat "$work/err.txt"; exit 1; }
# No checkpoint: refused.
mkdir -p "$work/empty"
cp "$work/final.before" "$work/empty/final.xyz"
if "$staples" run --resume "$work/empty" -q 2> "$work/err2.txt"; then echo "FAIL: resumed without a checkpoint"; exit 1; fi
cat "$work/err2.txt"
# A corrupt checkpoint is an input error, never a crash.
"$staples" run "$scene" --out "$work/corrupt" -q
head -c 300 "$work/corrupt/checkpoint" > "$work/corrupt/checkpoint.cut"
mv "$work/corrupt/checkpoint.cut" "$work/corrupt/checkpoint"
set +e
"$staples" run --resume "$work/corrupt" -q 2> "$work/err3.txt"; rc=$?
set -e
[ "$rc" -eq 1 ] || { echo "FAIL: corrupt checkpoint gave exit $rc"; cat "$work/err3.txt"; exit 1; }
cat "$work/err3.txt"
echo "provenance: ok"
