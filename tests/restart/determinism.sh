#!/usr/bin/env bash
# determinism.sh STAPLES SCENE WORKDIR
# The same scene and seed must give byte-identical outputs run after run and for any
# thread count: runs SCENE with 1 and 2 threads (twice with 2) and compares FNV-1a-64
# hashes of final.xyz, measurements.csv and trajectory.xyz.
set -euo pipefail
staples=$1 scene=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fnv() {  # FNV-1a-64 of a file, as 16 hex digits
  python3 -c 'import sys
h = 0xcbf29ce484222325
for b in open(sys.argv[1], "rb").read():
    h = ((h ^ b) * 0x100000001b3) & 0xffffffffffffffff
print("%016x" % h)' "$1"
}
for t in 1 2 2b; do
  n=${t%b}
  OMP_NUM_THREADS=$n "$staples" run "$scene" --out "$work/t$t" --threads "$n" -q
done
status=0
for f in final.xyz measurements.csv trajectory.xyz observables.json samples.csv; do
  h1=$(fnv "$work/t1/$f") h2=$(fnv "$work/t2/$f") h3=$(fnv "$work/t2b/$f")
  echo "$f: 1 thread $h1, 2 threads $h2, again $h3"
  [ "$h1" = "$h2" ] && [ "$h2" = "$h3" ] || { echo "FAIL: $f depends on the thread count or the run"; status=1; }
done
exit $status
