#!/usr/bin/env bash
#SBATCH --job-name=gts-merge
#SBATCH --cpus-per-task=1
# The merge job: runs once every array task succeeded (submit.sh makes it depend on the array
# with afterok) and joins the N parts into OUT, which it replaces only when complete.
# Usage: sbatch --dependency=afterok:ARRAY_JOB merge.sbatch KIND PARTS N OUT
set -euo pipefail
kind="$1"; parts="$2"; n="$3"; out="$4"
case "$kind" in
  visibility) ext=.json ;;
  detect) ext=.csv ;;
  *) ext= ;;
esac
shards=()
for k in $(seq 1 "$n"); do shards+=("$parts/part-$k$ext"); done
exec "${GTSTUDIO_CLI:-gtstudio-cli}" merge "$kind" "${shards[@]}" --out "$out" --force
