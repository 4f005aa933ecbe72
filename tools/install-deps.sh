#!/usr/bin/env bash
# Installs the Debian 12 packages Staples needs. Safe to run again: it installs only what
# is missing, and does nothing when everything is there. Uses sudo when not root.
#
#   bash tools/install-deps.sh           # build and run: the staples command, renderer,
#                                        # viewer and Python module (what tools/demo.sh needs)
#   bash tools/install-deps.sh --tests   # the above, and what the test suite, the
#                                        # benchmarks, the fuzzers, the sanitizer build and
#                                        # the format check need (what tools/test.sh needs)
set -euo pipefail
usage="usage: bash tools/install-deps.sh [--tests]"
tests=0
for arg in "$@"; do
  case "$arg" in
    --tests) tests=1 ;;
    -h|--help) echo "$usage"; exit 0 ;;
    *) echo "install-deps: unknown option '$arg'; $usage" >&2; exit 1 ;;
  esac
done
# Build and run: compiler and CMake; the engine's libraries (Eigen, xsimd, toml++, CLI11,
# nlohmann-json, Boost.Geometry); the renderer (OSMesa/EGL, the FFmpeg libraries, stb,
# the overlay's font); the viewer (GLFW, Dear ImGui); the Python module (pybind11, the
# Python headers, NumPy at run time).
packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libxsimd-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libboost-dev
  libosmesa6-dev libegl-dev libavcodec-dev libavformat-dev libswscale-dev libavutil-dev
  libstb-dev fonts-dejavu-core
  libglfw3-dev libimgui-dev
  pybind11-dev python3-dev python3-numpy
)
# Tests and checks: GoogleTest and Google Benchmark; Xvfb, xauth and xdotool for the
# viewer tests; the ffmpeg command for the video checks; matplotlib, pytest and venv for
# the Python tests and tools/setup-python.sh (OVITO renders through Mesa's software
# Vulkan driver); a single-node Slurm with munge and OpenMPI for the cluster tests;
# clang with its runtime libraries for tools/fuzz.sh and tools/sanitize.sh; clang-format
# for tools/format.sh.
test_packages=(
  libgtest-dev libbenchmark-dev
  xvfb xauth xdotool ffmpeg
  python3-matplotlib python3-pytest python3-venv mesa-vulkan-drivers
  slurm-wlm munge libopenmpi-dev openmpi-bin
  clang libclang-rt-14-dev clang-format-14
)
if [ "$tests" -eq 1 ]; then
  packages+=("${test_packages[@]}")
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
