#!/usr/bin/env bash
# A whole pgt tune on a real Slurm: starts the private single-node cluster of ../slurm_cluster.sh,
# submits scripts/slurm/tune.sbatch as a job, which submits each generation's trials as an array of
# scripts/slurm/tune_trial.sbatch tasks and merges; then checks trials.csv, best.yaml and that every
# trial ran as an array task. Skipped (exit 77) without slurm-wlm and munge, or when not root.
set -uo pipefail
pgt=$(realpath "$1") source_dir=$(realpath "$2") work=$(realpath -m "$3")
scenario=$source_dir/scenarios/follow_leader

source "$(dirname "${BASH_SOURCE[0]}")/../slurm_cluster.sh"

# Two generations of 5 trials (and the defaults, trial 0): two arrays, two merges.
out=$work/tune space=$work/space.yaml
cat > "$space" << 'SPACE'
parameters:
  tracker.velocity_diffusion_mps_per_sqrt_s: { min: 0.2, max: 4.0, scale: log }
objective:
  - { metric: follow_leader/grid.velocity_rmse_mps, weight: 1 }
SPACE
job=$(sbatch --parsable --chdir="$work/jobs" --output="$work/jobs/driver.out" \
  --export="ALL,PGT=$pgt,PGT_TUNE_TRIAL=$source_dir/scripts/slurm/tune_trial.sbatch" \
  "$source_dir/scripts/slurm/tune.sbatch" "$out" "$scenario" --space "$space" --frames 10 --budget 10 \
  --population 5 --cache "$work/cache") || fail "sbatch tune.sbatch"
job=${job%%;*}
echo "submitted the tuning as job $job"
job_done() { [[ -z $(squeue -h -j "$job" 2> /dev/null) ]] && [[ -z $(squeue -h 2> /dev/null) ]]; }
wait_for 480 "tuning job $job" job_done

grep -q "tune.sbatch: 6 trials as an array" "$work/jobs/driver.out" || fail "the first array was not 6 trials: $(tail -n 5 "$work/jobs/driver.out")"
grep -q "tune.sbatch: 5 trials as an array" "$work/jobs/driver.out" || fail "the second array was not 5 trials"
mapfile -t rows < "$out/trials.csv"
((${#rows[@]} == 12)) || fail "trials.csv has ${#rows[@]} lines, expected a header and 11 trials"
[[ ${rows[0]} == trial,generation,index,tracker.velocity_diffusion_mps_per_sqrt_s,* ]] || fail "header: ${rows[0]}"
for i in $(seq 0 10); do
  [[ ${rows[i + 1]} == "$i,"* ]] || fail "row $((i + 1)): ${rows[i + 1]}"
  grep -lq "^trial $i " "$work"/jobs/pgt-tune-trial-*.out || fail "trial $i did not run as an array task"
done
grep -q '^tracker.velocity_diffusion_mps_per_sqrt_s: ' "$out/best.yaml" || fail "best.yaml: $(cat "$out/best.yaml")"
grep -q 'data:image/png;base64' "$out/report.html" || fail "report.html has no plot"
[[ $("$pgt" tune --plan "$out/plan.json" --count) == 0 ]] || fail "the last plan is not empty"
echo "PASS: a tuning ran on Slurm: 2 generations as arrays of tune_trial.sbatch, merged into trials.csv and best.yaml"
exit 0
