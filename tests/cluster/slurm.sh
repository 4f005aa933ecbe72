#!/usr/bin/env bash
# slurm.sh STAPLES SLURM_LOCAL WORKDIR: the 6-point sweep through a real single-node
# Slurm (tools/slurm-local.sh), as a job array of throttle 2. Every point's results must
# be byte-identical to the plain local sweep's; a point cancelled mid-run with scancel is
# resumed by re-submitting only it and still ends byte-identical; one sent the time-limit
# warning (USR1) checkpoints, requeues itself and resumes; --point of a finished
# point does nothing; --collect lists what is not finished.
set -euo pipefail
staples=$1 slurm_local=$2 work=$3
source "$(dirname "$0")/common.sh"
if [ "$(id -u)" -ne 0 ] || ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  echo "SKIP: needs root, slurm-wlm and munge (tools/install-deps.sh --tests installs them)"; exit 77
fi
rm -rf "$work" && mkdir -p "$work"
trap 'bash "$slurm_local" stop "$work/slurm"' EXIT
bash "$slurm_local" start "$work/slurm"
source "$work/slurm/env.sh"

reference "$work"
make_sweep "$work/s"
job=$("$staples" sweep "$work/s/sweep.toml" --slurm --submit -j 2 -q)
grep -q '^#SBATCH --array=0-5%2$' "$work/s/runs/sweep.sbatch" || { echo "FAIL: array line"; grep array "$work/s/runs/sweep.sbatch"; exit 1; }
grep -q '^#SBATCH --cpus-per-task=1$' "$work/s/runs/sweep.sbatch" || { echo "FAIL: cpus-per-task"; exit 1; }
echo "submitted $job"

# Cancel task 3 once it has run for a while (its log shows a measurement row past the first).
victim=3
for _ in $(seq 600); do
  state=$(squeue -h -j "${job}_${victim}" -o %T 2>/dev/null || true)
  rows=$(cat "$work/s/runs"/0003_*/measurements.csv 2>/dev/null | wc -l || true)
  [ "$state" = RUNNING ] && [ "${rows:-0}" -ge 4 ] && break
  sleep 0.1
done
[ "$state" = RUNNING ] || { echo "FAIL: task 3 never ran (state '$state')"; exit 1; }
scancel "${job}_${victim}"
echo "cancelled ${job}_${victim} after $rows measurement lines"
# Task 4 gets what Slurm sends near the time limit (USR1 to the batch shell): it must
# checkpoint, requeue itself and, run again by Slurm, resume to the end.
for _ in $(seq 600); do
  state=$(squeue -h -j "${job}_4" -o %T 2>/dev/null || true)
  rows=$(cat "$work/s/runs"/0004_*/measurements.csv 2>/dev/null | wc -l || true)
  [ "$state" = RUNNING ] && [ "${rows:-0}" -ge 4 ] && break
  sleep 0.1
done
[ "$state" = RUNNING ] || { echo "FAIL: task 4 never ran (state '$state')"; exit 1; }
scancel --batch --signal=USR1 "${job}_4"
echo "sent USR1 to ${job}_4 after $rows measurement lines"
# Slurm holds a requeued job back for about two minutes; let it start at once.
for _ in $(seq 300); do
  [ "$(squeue -h -j "${job}_4" -o %T 2>/dev/null || true)" = PENDING ] && break
  sleep 0.1
done
scontrol update JobId="${job}_4" StartTime=now || true
for _ in $(seq 1200); do [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break; sleep 0.2; done
[ -z "$(squeue -h -j "$job")" ] || { echo "FAIL: array $job did not end"; exit 1; }
p3=$(ls -d "$work/s/runs"/0003_*)
p4=$(ls -d "$work/s/runs"/0004_*)
grep -q '"status": "ok"' "$p4/summary.json" 2>/dev/null || { echo "FAIL: the requeued task 4 did not finish"; cat "$work/s/runs/slurm/${job}_4.log"; exit 1; }
[ "$(grep -c 'point 4 .*: starting' "$work/s/runs/slurm/${job}_4.log")" = 1 ] && grep -q 'point 4 .*: resuming' "$work/s/runs/slurm/${job}_4.log" \
  || { echo "FAIL: task 4 was not requeued and resumed"; cat "$work/s/runs/slurm/${job}_4.log"; exit 1; }
[ -f "$p3/checkpoint" ] || { echo "FAIL: the cancelled point left no checkpoint"; cat "$p3/log.txt"; exit 1; }
grep -q '"status": "interrupted"' "$p3/exit.json" || { echo "FAIL: exit.json of the cancelled point"; cat "$p3/exit.json"; exit 1; }
set +e; "$staples" sweep "$work/s/sweep.toml" --collect > "$work/collect.txt"; rc=$?; set -e
[ "$rc" = 3 ] || { echo "FAIL: --collect exit $rc with a point unfinished"; exit 1; }
grep -q "5 of 6 points finished" "$work/collect.txt" && grep -q "interrupted (resumable): 0003_" "$work/collect.txt" \
  || { echo "FAIL: --collect output"; cat "$work/collect.txt"; exit 1; }

# Re-submitting runs only the cancelled point, which resumes from its checkpoint.
job2=$("$staples" sweep "$work/s/sweep.toml" --slurm --submit -j 2 -q)
grep -q '^#SBATCH --array=3%2$' "$work/s/runs/sweep.sbatch" || { echo "FAIL: resubmitted array"; grep array "$work/s/runs/sweep.sbatch"; exit 1; }
for _ in $(seq 1200); do [ -z "$(squeue -h -j "$job2" 2>/dev/null)" ] && break; sleep 0.2; done
grep -q "resuming" "$p3/log.txt" 2>/dev/null || grep -q "resuming" "$work/s/runs/slurm/${job2}_3.log" \
  || { echo "FAIL: point 3 was not resumed"; cat "$work/s/runs/slurm/${job2}_3.log"; exit 1; }
"$staples" sweep "$work/s/sweep.toml" --collect > "$work/collect.txt"
grep -q "6 of 6 points finished" "$work/collect.txt" || { echo "FAIL: not all finished"; cat "$work/collect.txt"; exit 1; }
same_results "$work/reference/runs" "$work/s/runs"

# --point of a finished point changes nothing.
before=$(md5sum "$p3/summary.json")
out=$("$staples" sweep "$work/s/sweep.toml" --point 3 2>&1)
echo "$out" | grep -q "is finished; nothing to do" || { echo "FAIL: --point 3: $out"; exit 1; }
[ "$(md5sum "$p3/summary.json")" = "$before" ] || { echo "FAIL: --point 3 touched the finished point"; exit 1; }
# Nothing left: --slurm submits nothing.
out=$("$staples" sweep "$work/s/sweep.toml" --slurm --submit 2>&1)
echo "$out" | grep -q "all 6 points are finished" || { echo "FAIL: $out"; exit 1; }
# statepoint.json names the point, its grid values and the scene's hash.
python3 - "$p3/statepoint.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["point"] == 3 and s["grid"] == {"rate": "0.02", "seed": "1"}, s
assert len(s["scene_hash"]) == 16 and "system.seed=1" in s["overrides"], s
PY
echo "PASS"
