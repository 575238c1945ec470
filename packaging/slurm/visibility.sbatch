#!/usr/bin/env bash
#SBATCH --job-name=gts-visibility
#SBATCH --cpus-per-task=2
# One array task: shard K/N of `gtstudio-cli visibility` on the task's cores, its JSON report
# written to PARTS/part-K.json. Usage (submit.sh does it):
#   sbatch --array=1-N visibility.sbatch PARTS N DATASET [visibility options]
set -euo pipefail
parts="$1"; n="$2"; dataset="$3"; shift 3
k="$SLURM_ARRAY_TASK_ID"
exec "${GTSTUDIO_CLI:-gtstudio-cli}" visibility "$dataset" --shard "$k/$n" \
  --report "$parts/part-$k.json" --threads "${SLURM_CPUS_PER_TASK:-0}" --force --quiet "$@"
