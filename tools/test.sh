#!/usr/bin/env bash
# Installs what Staples and its tests need (tools/install-deps.sh --tests), builds it
# (Release, warnings as errors) and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh --tests
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSTAPLES_TESTS=ON -DSTAPLES_BENCH=ON -DSTAPLES_WERROR=ON
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600
