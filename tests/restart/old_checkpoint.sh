#!/usr/bin/env bash
# old_checkpoint.sh STAPLES FIXTURE WORKDIR
# A checkpoint written by the binary before issue 26's observables (FIXTURE: a run of
# source.toml by staples 0.1.0-ecb3a93, its checkpoint.prev in the shear stage, and that
# run's finished observables.json as observables.main.json) must resume with this binary:
# the run ends ok, samples.csv and measurements.csv are those of the old run, every key
# of the old observables.json has its old value (but xi, which now leaves the bins with too
# few pairs out: docs/physics.md, "Pair counts and bounds"), and the new keys (the unwrapped omega,
# the collision part from the stress, R-hat's split) count from the resume on.
set -euo pipefail
staples=$1 fixture=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
cp "$fixture"/{scene.toml,checkpoint.prev,measurements.csv,samples.csv,stress_windows.csv} "$work"/
cp "$fixture"/samples.csv "$work"/samples.main.csv
cp "$fixture"/measurements.csv "$work"/measurements.main.csv
"$staples" run --resume "$work" --from-previous -q
grep -q '"status": "ok"' "$work/summary.json" || { echo "FAIL: the resumed run did not end ok"; exit 1; }
cmp "$work/samples.csv" "$work/samples.main.csv"
cmp "$work/measurements.csv" "$work/measurements.main.csv"
python3 - "$fixture/observables.main.json" "$work/observables.json" <<'PY'
import json, sys
old, new = (json.load(open(p)) for p in sys.argv[1:])
# xi is the minimum of C_y over the bins that are not sparse (the sparse bins of the old
# estimate are flagged now); everything else is as the old binary wrote it.
changed_by_design = {"xi", "xi_err"}
bad = [k for k in old if k not in changed_by_design and old[k] != new.get(k)]
assert not bad, "keys whose values changed: %s" % bad
for k in ("omega_bar_unwrapped_over_rate", "elastic_from_stress_over_rate", "fabric_shape_angle_deg", "fabric_rest_angle_deg"):
    assert isinstance(new.get(k), float), k
# The samples after the checkpoint: fewer intervals than samples, at least one.
assert 0 < new["unwrapped_intervals"] < new["samples"], new["unwrapped_intervals"]
assert 0 < new["fabric_split_samples"] < new["samples"]
print("old checkpoint resumed: %d samples, %d after the resume" % (new["samples"], new["fabric_split_samples"]))
PY
