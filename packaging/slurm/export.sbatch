#!/usr/bin/env bash
#SBATCH --job-name=gts-export
#SBATCH --cpus-per-task=2
# One array task: shard K/N of `gtstudio-cli export`, written to the folder PARTS/part-K.
# Usage (submit.sh does it):
#   sbatch --array=1-N export.sbatch PARTS DATASET [export options, e.g. --project P.gtsproj]
set -euo pipefail
parts="$1"; dataset="$2"; shift 2
k="$SLURM_ARRAY_TASK_ID"; n="$SLURM_ARRAY_TASK_COUNT"
exec "${GTSTUDIO_CLI:-gtstudio-cli}" export "$dataset" --shard "$k/$n" --out "$parts/part-$k" \
  --force --quiet "$@"
