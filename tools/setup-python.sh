#!/usr/bin/env bash
# Makes the project's Python environment .venv (git-ignored) with the pinned packages of
# tools/python-requirements.txt: ovito, gsd, freud-analysis, ase, pytest and what they
# need. Safe to run again (a venv whose packages match is kept). The C++ build and the
# default tests do not need it; the ctest label `python` runs with it.
#
# The venv is made from Debian's /usr/bin/python3 (the interpreter the staples module is
# built for) without the system site-packages: the pinned numpy 2 must not meet
# Debian's matplotlib, which is built for numpy 1. OVITO renders through Vulkan, so
# headless it needs Mesa's software Vulkan driver (mesa-vulkan-drivers, in install-deps --tests).
set -euo pipefail
cd "$(dirname "$0")/.."
python=/usr/bin/python3
[ -x "$python" ] || python=python3
venv=.venv
requirements=tools/python-requirements.txt
stamp="$venv/.requirements"
if [ -x "$venv/bin/python" ] && [ -f "$stamp" ] && cmp -s "$stamp" "$requirements"; then
  echo "setup-python: $venv is up to date"
  exit 0
fi
if ! "$python" -c 'import ensurepip, venv' 2>/dev/null; then
  echo "setup-python: $python lacks venv/ensurepip (apt-get install python3-venv)" >&2
  exit 1
fi
[ -x "$venv/bin/python" ] || "$python" -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check --no-input -r "$requirements"
cp "$requirements" "$stamp"
"$venv/bin/python" - <<'PY'
import ase, freud, gsd.hoomd, numpy, ovito
print("setup-python: ase", ase.__version__, "freud", freud.__version__, "ovito", ovito.version_string,
      "numpy", numpy.__version__)
PY
