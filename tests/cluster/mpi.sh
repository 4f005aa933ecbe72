#!/usr/bin/env bash
# mpi.sh STAPLES WORKDIR: the 6-point sweep, plus 3 points whose rate is not a number,
# under mpirun with 3 ranks: the good points give byte-identical results to the plain
# local sweep, the bad ones are reported failed with their error line and stop nothing.
set -euo pipefail
staples=$1 work=$2
source "$(dirname "$0")/common.sh"
command -v mpirun >/dev/null || { echo "SKIP: needs mpirun (openmpi-bin)"; exit 77; }
"$staples" --help >/dev/null
rm -rf "$work" && mkdir -p "$work"
reference "$work"
make_sweep "$work/m" 'rate = [0.01, 0.02, "fast"]'
set +e
OMPI_MCA_rmaps_base_oversubscribe=1 mpirun --allow-run-as-root --oversubscribe -np 3 \
  "$staples" sweep "$work/m/sweep.toml" --mpi > "$work/mpi.log" 2>&1
rc=$?
set -e
cat "$work/mpi.log"
[ "$rc" = 3 ] || { echo "FAIL: mpirun exit $rc (3 expected: some points failed)"; exit 1; }
grep -q "on 3 ranks" "$work/mpi.log" || { echo "FAIL: not 3 ranks"; exit 1; }
for r in 1 2; do grep -q "\[rank $r\]: started" "$work/mpi.log" || { echo "FAIL: rank $r ran nothing"; exit 1; }; done
csv="$work/m/runs/sweep.csv"
[ "$(grep -c ',ok,' "$csv")" = 6 ] && [ "$(grep -c ',failed,' "$csv")" = 3 ] || { echo "FAIL: sweep.csv"; cat "$csv"; exit 1; }
same_results "$work/reference/runs" "$work/m/runs"
set +e; "$staples" sweep "$work/m/sweep.toml" --collect > "$work/collect.txt"; set -e
[ "$(grep -c 'failed (exit 1): [0-9]*_rate-fast_seed-[0-9]: staples: error: .*stage.0.rate' "$work/collect.txt")" = 3 ] \
  || { echo "FAIL: --collect should list 3 failed points with their error"; cat "$work/collect.txt"; exit 1; }
echo "PASS"
