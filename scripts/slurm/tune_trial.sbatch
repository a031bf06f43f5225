#!/bin/bash
# One trial of a pgt tune generation per Slurm array task (its runs one after another, or -j
# $SLURM_CPUS_PER_TASK at a time). scripts/slurm/tune.sbatch submits these generation by generation;
# by hand (see docs/tuning.md):
#
#   pgt tune scenarios/follow_leader --space space.yaml --out /shared/tune --plan /shared/tune/plan.json
#   n=$(pgt tune --plan /shared/tune/plan.json --count)
#   sbatch --wait --array=0-$((n - 1)) scripts/slurm/tune_trial.sbatch /shared/tune/plan.json
#   pgt tune --merge /shared/tune          # outputs so far, and the next generation's plan.json
#
# The tuning folder must be on a file system every node sees. A task whose trial already finished
# returns at once, so resubmitting the same array reruns only the trials that did not finish.
# PGT: the pgt binary (default: pgt on PATH).
#SBATCH --job-name=pgt-tune-trial
#SBATCH --cpus-per-task=1
#SBATCH --output=pgt-tune-trial-%A_%a.out
set -euo pipefail
plan=${1:?usage: sbatch --array=0-N tune_trial.sbatch PLAN_FILE}
: "${SLURM_ARRAY_TASK_ID:?run this as a Slurm array job (sbatch --array=...)}"
pgt=${PGT:-pgt}
exec "$pgt" tune --plan "$plan" --point "$SLURM_ARRAY_TASK_ID" -j "${SLURM_CPUS_PER_TASK:-1}"
