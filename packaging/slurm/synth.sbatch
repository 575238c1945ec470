#!/usr/bin/env bash
#SBATCH --job-name=gts-synth
#SBATCH --cpus-per-task=2
# One array task: shard K/N of `gtstudio-cli synth` (K = the task's id, N = the array's size),
# written to PARTS/part-K. Usage (submit.sh does it):
#   sbatch --array=1-N synth.sbatch PARTS [synth options, e.g. --preset default --format bop]
# --force: a task that Slurm runs again (requeued) replaces its own part, once it is complete.
set -euo pipefail
parts="$1"; shift
k="$SLURM_ARRAY_TASK_ID"; n="$SLURM_ARRAY_TASK_COUNT"
exec "${GTSTUDIO_CLI:-gtstudio-cli}" synth --out "$parts/part-$k" --shard "$k/$n" --force --quiet "$@"
