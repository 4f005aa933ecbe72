#!/usr/bin/env bash
# Installs what Staples needs, builds it and runs the demo scene (compress, then shear),
# writing its measurements, final state, PNG snapshot and video under out/demo.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target staples
./build/staples run assets/scenes/demo.toml --out out/demo
echo "demo outputs:"; ls -l out/demo
