#!/bin/bash
# A whole pgt tune on Slurm: this job plans each generation, submits its trials as an array of
# scripts/slurm/tune_trial.sbatch tasks, waits for them (sbatch --wait), merges (trials.csv,
# best.yaml, report.html so far, and the next generation's plan) and goes on until the budget is
# spent. It holds one CPU while it waits; the trials need the others.
#
#   sbatch --export=ALL,PGT=$PWD/build/pgt scripts/slurm/tune.sbatch /shared/tune \
#       scenarios/follow_leader scenarios/crossing_135 --space space.yaml --seeds 1-3 --budget 40
#
# Arguments: the tuning folder (on a file system every node sees), then the scenarios and any
# `pgt tune` options but --out and --plan. Submitting it again resumes: finished trials are kept.
# PGT: the pgt binary (default: pgt on PATH). PGT_TUNE_TRIAL: tune_trial.sbatch (default: beside
# this script when run directly, else scripts/slurm/ under the submit directory).
#SBATCH --job-name=pgt-tune
#SBATCH --cpus-per-task=1
#SBATCH --output=pgt-tune-%j.out
set -euo pipefail
out=${1:?usage: sbatch tune.sbatch OUT_DIR SCENARIO_DIR... --space FILE [pgt tune options]}
shift
pgt=${PGT:-pgt}
if [[ -n ${PGT_TUNE_TRIAL:-} ]]; then
  trial=$PGT_TUNE_TRIAL
elif [[ -n ${SLURM_JOB_ID:-} ]]; then
  trial=${SLURM_SUBMIT_DIR:-.}/scripts/slurm/tune_trial.sbatch  # Slurm runs a copy of this script
else
  trial=$(dirname "$0")/tune_trial.sbatch
fi
[[ -f $trial ]] || { echo "tune.sbatch: $trial not found (set PGT_TUNE_TRIAL)" >&2; exit 2; }
plan=$out/plan.json
"$pgt" tune "$@" --out "$out" --plan "$plan"
previous='' tries=0
while n=$("$pgt" tune --plan "$plan" --count) && ((n > 0)); do
  current=$(cat "$plan")
  if [[ $current == "$previous" ]]; then
    # The same trials again: they did not finish last time. Try twice, then give up.
    tries=$((tries + 1))
    ((tries < 2)) || { echo "tune.sbatch: the same $n trials failed twice; see their run.log under $out/trials" >&2; exit 2; }
  else
    tries=0
  fi
  previous=$current
  echo "tune.sbatch: $n trials as an array"
  # A task that fails leaves its trial unfinished; the merge plans it again.
  sbatch --wait --array=0-$((n - 1)) --export=ALL,PGT="$pgt" "$trial" "$plan" || true
  status=0
  "$pgt" tune --merge "$out" --plan "$plan" || status=$?
  ((status <= 1)) || exit "$status"
done
# The outputs of the complete tuning (also when it was complete before this job).
status=0
"$pgt" tune --merge "$out" --plan "$plan" || status=$?
exit "$status"
