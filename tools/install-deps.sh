#!/usr/bin/env bash
# Installs every Debian 12 package Staples needs. Safe to run again.
set -euo pipefail
packages=(
  build-essential cmake pkg-config libeigen3-dev libxsimd-dev clang libclang-rt-14-dev
  libosmesa6-dev libegl-dev libglfw3-dev libimgui-dev libstb-dev
  libavcodec-dev libavformat-dev libswscale-dev libavutil-dev
  libgtest-dev libbenchmark-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libboost-dev
  xvfb xauth xdotool ffmpeg python3-numpy python3-matplotlib fonts-dejavu-core
  slurm-wlm munge libopenmpi-dev openmpi-bin
  pybind11-dev python3-dev python3-venv python3-pytest mesa-vulkan-drivers
)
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
