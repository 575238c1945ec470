#!/usr/bin/env bash
#SBATCH --job-name=gts-synth
#SBATCH --cpus-per-task=2
# One array task: shard K/N of `gtstudio-cli synth` (K = the task's id; N is given, so that one
# failed shard can be run again alone with --array=K), written to PARTS/part-K. Usage (submit.sh does it):
#   sbatch --array=1-N synth.sbatch PARTS N [synth options, e.g. --preset default --format bop]
# --force: a task that Slurm runs again (requeued) replaces its own part, once it is complete.
set -euo pipefail
parts="$1"; n="$2"; shift 2
k="$SLURM_ARRAY_TASK_ID"
exec "${GTSTUDIO_CLI:-gtstudio-cli}" synth --out "$parts/part-$k" --shard "$k/$n" --force --quiet "$@"
