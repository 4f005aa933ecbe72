#!/usr/bin/env bash
# run_pytest.sh FILE...: pytest with the project's venv when it exists, else Debian's python3.
set -euo pipefail
py="$STAPLES_SOURCE/.venv/bin/python"
[ -x "$py" ] || py=/usr/bin/python3
export PYTHONDONTWRITEBYTECODE=1 PYTHONPATH="$STAPLES_PYTHONPATH${PYTHONPATH:+:$PYTHONPATH}"
mkdir -p "$STAPLES_TEST_TMP"
cd "$STAPLES_TEST_TMP"
exec "$py" -m pytest -q -p no:cacheprovider -rs "$@"
