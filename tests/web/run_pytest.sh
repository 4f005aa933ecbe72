#!/usr/bin/env bash
# run_pytest.sh FILE [pytest args]: the browser tests with the project's venv (.venv,
# tools/setup-python.sh, which has selenium); STAPLES_WEB_PYTHON names another interpreter.
set -euo pipefail
py="${STAPLES_WEB_PYTHON:-$STAPLES_SOURCE/.venv/bin/python}"
if [ ! -x "$py" ] || ! "$py" -c 'import selenium, pytest' 2>/dev/null; then
  echo "web tests: $py has no selenium/pytest (run tools/setup-python.sh)"; exit 5
fi
export PYTHONDONTWRITEBYTECODE=1
mkdir -p "$STAPLES_TEST_TMP"
cd "$STAPLES_TEST_TMP"
exec "$py" -m pytest -q -p no:cacheprovider -rs -s "$@"
