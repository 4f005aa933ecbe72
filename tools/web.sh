#!/usr/bin/env bash
# Builds the web page (docs/web.md): the engine and renderer compiled to WebAssembly with
# Debian's emscripten, written as static files into build-web/site/ (index.html,
# staples.js, staples.wasm, staples.data, page.js, style.css, chart.min.js).
#
#   bash tools/web.sh            install what is missing (Debian packages), build
#   bash tools/web.sh --test     also run the browser tests (ctest label `web`: headless
#                                Chromium with SwiftShader, Selenium from .venv); needs the
#                                native build in build/ for `staples run`
#   bash tools/web.sh --serve    build, then serve the site on http://localhost:8000/
#
# Safe to run again; BUILD_WEB (default build-web) and BUILD (default build) name the
# build folders.
set -euo pipefail
cd "$(dirname "$0")/.."
build_web=${BUILD_WEB:-build-web}
build=${BUILD:-build}
test=0
serve=0
for arg in "$@"; do
  case "$arg" in
    --test) test=1 ;;
    --serve) serve=1 ;;
    *) echo "web.sh: unknown option $arg (expected --test or --serve)" >&2; exit 1 ;;
  esac
done

packages=(emscripten libjs-chart.js fonts-dejavu-core libeigen3-dev libtomlplusplus-dev nlohmann-json3-dev
          libboost-dev libstb-dev libgl-dev)
[ "$test" = 1 ] && packages+=(chromium chromium-driver)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "web.sh: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Debian's emscripten runs its JavaScript optimiser under node, which finds Debian's
# acorn only with this path.
export NODE_PATH=/usr/share/nodejs${NODE_PATH:+:$NODE_PATH}
emcmake cmake -S . -B "$build_web" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build_web" -j"${JOBS:-2}" --target staples_site
site=$(cd "$build_web/site" && pwd)
echo "web.sh: the page is in $site"
( cd "$site" && for f in index.html page.js style.css chart.min.js staples.js staples.wasm staples.data; do
    printf '  %-14s %8d bytes, %8d gzipped\n' "$f" "$(stat -c %s "$f")" "$(gzip -9c "$f" | wc -c)"
  done )

if [ "$test" = 1 ]; then
  bash tools/setup-python.sh
  cmake -S . -B "$build" -DSTAPLES_WEB_SITE="$site" >/dev/null
  cmake --build "$build" -j"${JOBS:-2}" --target staples
  ctest --test-dir "$build" -L '^web$' --output-on-failure
fi
if [ "$serve" = 1 ]; then
  echo "web.sh: serving $site on http://localhost:8000/ (Ctrl-C stops)"
  cd "$site" && exec python3 -m http.server 8000 --bind 127.0.0.1
fi
