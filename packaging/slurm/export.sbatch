#!/usr/bin/env bash
#SBATCH --job-name=gts-export
#SBATCH --cpus-per-task=2
# One array task: shard K/N of `gtstudio-cli export`, written to the folder PARTS/part-K.
# Usage (submit.sh does it):
#   sbatch --array=1-N export.sbatch PARTS N DATASET [export options, e.g. --project P.gtsproj]
set -euo pipefail
parts="$1"; n="$2"; dataset="$3"; shift 3
k="$SLURM_ARRAY_TASK_ID"
exec "${GTSTUDIO_CLI:-gtstudio-cli}" export "$dataset" --shard "$k/$n" --out "$parts/part-$k" \
  --force --quiet "$@"
