#!/bin/bash
# One point of a pgt sweep per Slurm array task. Write the plan first, then submit one task per
# point and a merge that waits for them (see README, "Parameter sweeps"):
#
#   pgt sweep scenarios/follow_leader --param tracker.particles_per_cell=10,25,50,100 \
#       --seeds 1-5 --out /shared/sweep --plan /shared/sweep/plan.json
#   n=$(pgt sweep --plan /shared/sweep/plan.json --count)
#   job=$(sbatch --parsable --array=0-$((n - 1)) scripts/slurm/sweep_array.sbatch /shared/sweep/plan.json)
#   sbatch --dependency=afterany:$job --wrap "pgt sweep --merge /shared/sweep"
#
# The sweep folder must be on a file system every node sees. A task whose point already finished
# returns at once, so resubmitting the same array reruns only the points that failed.
# PGT: the pgt binary (default: pgt on PATH).
#SBATCH --job-name=pgt-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=pgt-sweep-%A_%a.out
set -euo pipefail
plan=${1:?usage: sbatch --array=0-N sweep_array.sbatch PLAN_FILE}
: "${SLURM_ARRAY_TASK_ID:?run this as a Slurm array job (sbatch --array=...)}"
pgt=${PGT:-pgt}
# Exit 1 means the point ran and one of its checks failed: a result, not a failed task.
status=0
"$pgt" sweep --plan "$plan" --point "$SLURM_ARRAY_TASK_ID" || status=$?
if ((status == 1)); then exit 0; fi
exit "$status"
