#!/usr/bin/env bash
# bench_accuracy's ensemble mode on a tiny compression (N = 32, to phi = 0.3, two seeds):
# --dts adds fixed Heun steps, --tolerances TOL:CAP a heun_adaptive run capped at CAP.
# Asserts one summary row per setting (the cap in its dt_max column), that the capped run
# never stepped above its cap while the uncapped one did, and that a bad list is refused.
#   bash bench/test_ensemble.sh BENCH_ACCURACY SCRATCH_DIR
set -euo pipefail
bench=$1
dir=$2
rm -rf "$dir"
mkdir -p "$dir"
fail() {
  echo "test_ensemble: $*" >&2
  exit 1
}
"$bench" --ensemble 2 --first-seed 1 --out "$dir" --scene compress --dts 0.02,0.04 --tolerances 0.03,0.03:0.04 \
  --set system.N=32 --set stage.0.rate=1e-2 --set stage.0.until_phi=0.3 --set observables.start_time=10 \
  --set observables.every=1 > "$dir/log" 2>&1 || fail "bench_accuracy failed: $(tail -5 "$dir/log")"
summary=$dir/ensemble_compress_summary.csv
[ -f "$summary" ] || fail "no $summary"
head -1 "$summary" | grep -q '^scene,method,dt,tolerance,dt_max,starts,ok,' || fail "header: $(head -1 "$summary")"
for row in 'compress,heun,0.01,0,0,2,2,' 'compress,heun,0.02,0,0,2,2,' 'compress,heun,0.04,0,0,2,2,' \
  'compress,heun_adaptive,0.02,0.03,0,2,2,' 'compress,heun_adaptive,0.02,0.03,0.04,2,2,'; do
  grep -q "^$row" "$summary" || fail "no row $row in $summary"
done
[ "$(wc -l < "$summary")" -eq 6 ] || fail "expected 5 settings in $summary"
grep -q '^compress,1,heun_adaptive,0.02,0.03,0.04,' "$dir/ensemble_compress.csv" || fail "no capped row in the runs' csv"
# The largest step of each stage (summary.json's stages[].dt_max): at most the cap (a
# compression's landing step may pass it by rounding), above it without the cap.
largest() {
  grep -o '"dt_max": *[0-9.e+-]*' "$dir/runs/$1/summary.json" | sed 's/.*: *//' | sort -g | tail -1
}
capped=$(largest ensemble_compress_heun_adaptive_0.03_dtmax0.04_seed1)
free=$(largest ensemble_compress_heun_adaptive_0.03_seed1)
awk -v c="$capped" 'BEGIN { exit !(c > 0 && c <= 0.04 * (1 + 1e-6)) }' || fail "capped run's largest step $capped > 0.04"
awk -v f="$free" 'BEGIN { exit !(f > 0.04 * 1.5) }' || fail "uncapped run's largest step $free: the test does not test the cap"
# A second call reads the finished runs back instead of running them again.
"$bench" --ensemble 2 --first-seed 1 --out "$dir" --scene compress --dts 0.02,0.04 --tolerances 0.03,0.03:0.04 \
  --set system.N=32 --set stage.0.rate=1e-2 --set stage.0.until_phi=0.3 --set observables.start_time=10 \
  --set observables.every=1 > "$dir/log2" 2>&1 || fail "second call failed"
[ "$(wc -l < "$summary")" -eq 6 ] || fail "second call: expected 5 settings"
# Bad lists are refused with exit 2.
for bad in '--tolerances 0.01:x' '--tolerances 0.01:0' '--dts 0.02,-1' '--dts 0.02:0.04'; do
  # shellcheck disable=SC2086
  if "$bench" --ensemble 2 --out "$dir/bad" $bad > /dev/null 2>&1; then fail "accepted $bad"; fi
done
echo "test_ensemble: ok"
