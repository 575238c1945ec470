#!/usr/bin/env bash
#SBATCH --job-name=gts-detect
#SBATCH --cpus-per-task=2
# One array task: shard K/N of `gtstudio-cli detect`, its results and breakdown written to
# PARTS/part-K.csv and .json. Usage (submit.sh does it):
#   sbatch --array=1-N detect.sbatch PARTS N DATASET MODELS [detect options, e.g. --verify mcts]
set -euo pipefail
parts="$1"; n="$2"; dataset="$3"; models="$4"; shift 4
k="$SLURM_ARRAY_TASK_ID"
exec "${GTSTUDIO_CLI:-gtstudio-cli}" detect "$dataset" --models "$models" --shard "$k/$n" \
  --out "$parts/part-$k.csv" --force --quiet "$@"
