# Shared by the cluster tests: a scratch copy of the sweep with its own `out`, and the
# comparison of every point's results with the reference sweep's.
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

# make_sweep DIR [EXTRA_GRID_LINE]: DIR/sweep.toml (out = DIR/runs) and DIR/point.toml.
make_sweep() {
  mkdir -p "$1"
  cp "$here/point.toml" "$1/point.toml"
  if [ -n "${2:-}" ]; then
    sed "s|^rate = \[0.01, 0.02\]|$2|" "$here/sweep.toml" > "$1/sweep.toml"
  else
    cp "$here/sweep.toml" "$1/sweep.toml"
  fi
}

# same_results REF_RUNS RUNS: every finished point of REF has byte-identical
# measurements.csv and final.xyz in RUNS under the same name (after its index).
same_results() {
  local n=0
  for ref in "$1"/[0-9]*_*/; do
    local name=$(basename "$ref"); local key=${name#*_}
    local other=$(ls -d "$2"/[0-9]*_"$key" 2>/dev/null | head -n 1)
    [ -n "$other" ] || { echo "FAIL: no point $key in $2"; return 1; }
    for f in measurements.csv final.xyz; do
      cmp "$ref/$f" "$other/$f" || { echo "FAIL: $other/$f differs from $ref/$f"; return 1; }
    done
    n=$((n + 1))
  done
  echo "same results for $n points"
}

# reference DIR: the plain local sweep of the grid, in DIR/reference/runs.
reference() {
  rm -rf "$1/reference"; make_sweep "$1/reference"
  "$staples" sweep "$1/reference/sweep.toml" -j 2 -q
}
