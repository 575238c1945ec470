#!/usr/bin/env bash
# Submits a sharded GT Studio batch job to Slurm: a job array of N shards and a merge job that
# runs when all of them succeeded. The parts go to OUT.parts/ (with each task's log).
#   submit.sh [--wait] synth      N OUT [synth options]
#   submit.sh [--wait] visibility N OUT DATASET [visibility options]     (OUT: .csv or .json)
#   submit.sh [--wait] detect     N OUT DATASET MODELS [detect options]  (OUT: RESULTS.csv)
#   submit.sh [--wait] export     N OUT DATASET [export options]
# Prints the two job ids. --wait returns when the merge has run, with its exit code. Extra
# sbatch options (partition, account, time) go in SBATCH_* variables, e.g. SBATCH_PARTITION;
# GTS_CPUS_PER_TASK sets each shard's cores (default 2). GTSTUDIO_CLI names the CLI when it is
# not gtstudio-cli on the nodes' PATH. One failed shard K runs again alone with
#   sbatch --array=K KIND.sbatch OUT.parts N ARGS…   and then   sbatch merge.sbatch KIND OUT.parts N OUT
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
wait=()
if [ "${1:-}" = "--wait" ]; then wait=(--wait); shift; fi
[ $# -ge 3 ] || { sed -n '2,14p' "$0" >&2; exit 2; }
kind="$1"; n="$2"; out="$3"; shift 3
case "$kind" in synth|visibility|detect|export) ;; *) echo "submit: unknown job $kind" >&2; exit 2 ;; esac
[[ "$n" =~ ^[1-9][0-9]*$ ]] || { echo "submit: N must be a positive number, not '$n'" >&2; exit 2; }
out="$(realpath -m "$out")"
parts="$out.parts"
mkdir -p "$parts"
# GTS_CPUS_PER_TASK overrides the scripts' 2 cores per shard.
cpus=()
[ -n "${GTS_CPUS_PER_TASK:-}" ] && cpus=(--cpus-per-task="$GTS_CPUS_PER_TASK")
array=$(sbatch --parsable --array="1-$n" "${cpus[@]}" --output="$parts/%x-%a.log" \
  "$here/$kind.sbatch" "$parts" "$n" "$@")
array="${array%%;*}"
echo "array job $array: $n shards of $kind into $parts"
set +e
merge=$(sbatch --parsable "${wait[@]}" --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --output="$parts/%x.log" "$here/merge.sbatch" "$kind" "$parts" "$n" "$out")
rc=$?
set -e
merge="${merge%%;*}"
echo "merge job $merge: into $out"
# sbatch --wait returns 0 for a merge that never ran (Slurm cancels it when a shard failed, as
# afterok says): its state tells.
if [ ${#wait[@]} -gt 0 ] && [ "$rc" -eq 0 ]; then
  state=$(scontrol show job -o "$merge" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2 || true)
  if [ -n "$state" ] && [ "$state" != COMPLETED ]; then
    echo "submit: the merge job $merge ended $state: a shard failed (its log is in $parts)" >&2
    exit 1
  fi
  # Slurm forgets finished jobs after MinJobAge: then the merged output tells.
  if [ -z "$state" ] && [ ! -e "$out" ]; then
    echo "submit: the merge job $merge wrote no $out (the logs are in $parts)" >&2
    exit 1
  fi
fi
exit $rc
