#!/usr/bin/env bash
# Installs what Staples needs to build and run (tools/install-deps.sh, without the test
# packages), builds the staples command and runs the demo scene (256 staples compressed
# from phi = 0.2 to 0.6, then sheared), writing under out/demo: measurements.csv,
# trajectory.xyz, final.xyz, summary.json, demo.mp4 (the video) and snapshot.png.
# Safe to run again: a finished demo run is reported and not run again.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target staples
./build/staples run assets/scenes/demo.toml --out out/demo
./build/staples render out/demo/final.xyz --out out/demo --png "snapshot_%d.png" --size 720x720 > /dev/null
mv -f out/demo/snapshot_0.png out/demo/snapshot.png
echo "demo outputs in out/demo:"
ls -l out/demo
