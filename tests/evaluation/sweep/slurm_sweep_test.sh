#!/usr/bin/env bash
# A real Slurm job array: starts a private single-node cluster (munged, slurmctld, slurmd on
# localhost, state and spool under WORK), writes a small sweep plan, submits one array task per
# point with scripts/slurm/sweep_array.sbatch, waits, merges and checks sweep.csv. Exits 77
# (CTest: skipped) when slurm-wlm or munge is not installed, or when not root (slurmd must be).
# Every daemon started here is stopped by its pid, and WORK is removed, on every exit path.
set -uo pipefail
pgt=$(realpath "$1") source_dir=$(realpath "$2") work=$(realpath -m "$3")
scenario=$source_dir/scenarios/follow_leader
batch=$source_dir/scripts/slurm/sweep_array.sbatch

source "$(dirname "${BASH_SOURCE[0]}")/../slurm_cluster.sh"

# The sweep: 2 values x 2 seeds, 10 frames, as a 4-task array.
out=$work/sweep plan=$work/plan.json
"$pgt" sweep "$scenario" --param tracker.particles_per_cell=10,25 --seeds 1-2 --frames 10 --out "$out" \
  --plan "$plan" || fail "pgt sweep --plan"
n=$("$pgt" sweep --plan "$plan" --count) || fail "pgt sweep --count"
[[ $n == 4 ]] || fail "expected 4 points, the plan has $n"
job=$(sbatch --parsable --array=0-$((n - 1)) --output="$work/jobs/%A_%a.out" --chdir="$work" \
  --export=ALL,PGT="$pgt" "$batch" "$plan") || fail "sbatch"
job=${job%%;*}
echo "submitted array job $job with $n tasks"
array_done() { [[ -z $(squeue -h -j "$job" 2> /dev/null) ]]; }
wait_for 300 "array job $job" array_done

for i in $(seq 0 $((n - 1))); do
  log=$work/jobs/${job}_$i.out
  [[ -f $log ]] || fail "task $i left no output (did it run under Slurm?)"
  grep -q "point $i (follow_leader" "$log" || fail "task $i did not run point $i: $(tail -n 3 "$log")"
  [[ -f $out/points/$i/point.json ]] || fail "point $i did not finish"
done

"$pgt" sweep --merge "$out"
status=$?
((status == 0 || status == 1)) || fail "pgt sweep --merge exited $status"
mapfile -t rows < "$out/sweep.csv"
((${#rows[@]} == 5)) || fail "sweep.csv has ${#rows[@]} lines, expected a header and 4 rows"
[[ ${rows[0]} == point,scenario,tracker.particles_per_cell,seed,* ]] || fail "header: ${rows[0]}"
expected=("0,follow_leader,10,1," "1,follow_leader,10,2," "2,follow_leader,25,1," "3,follow_leader,25,2,")
for i in 0 1 2 3; do
  [[ ${rows[i + 1]} == "${expected[i]}"* ]] || fail "row $i: ${rows[i + 1]}, expected ${expected[i]}..."
done
grep -q 'data:image/png;base64' "$out/report.html" || fail "report.html has no plots"

# Resubmitting the array reruns nothing: every task finds its point finished.
job2=$(sbatch --parsable --array=0-$((n - 1)) --output="$work/jobs/%A_%a.out" --chdir="$work" \
  --export=ALL,PGT="$pgt" "$batch" "$plan") || fail "second sbatch"
job2=${job2%%;*}
job=$job2
wait_for 120 "array job $job2" array_done
for i in $(seq 0 $((n - 1))); do
  grep -q "already finished" "$work/jobs/${job2}_$i.out" || fail "task $i of the resubmission ran again"
done
echo "PASS: $n points ran as Slurm array tasks, merged into sweep.csv; a resubmission skipped all"
exit 0
