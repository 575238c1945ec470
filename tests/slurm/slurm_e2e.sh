#!/usr/bin/env bash
# packaging/slurm/ on a real Slurm: a single-node cluster (Debian's slurm-wlm and munge) started
# here, as root, in a temporary folder - slurmctld and slurmd on this machine, no accounting, no
# cgroups. submit.sh sends a synth job array of 3 shards and its dependent merge job, then the
# visibility and export of that dataset; each merged output must equal one run's. A failing
# shard must keep the merge from running. Usage: slurm_e2e.sh CLI WORK
set -euo pipefail
CLI="$(realpath "$1")"
WORK="$2"
SLURM="$(cd "$(dirname "$0")/../../packaging/slurm" && pwd)"
fail() { echo "FAIL: $*" >&2; exit 1; }
# Not as root: skipped (CTest's SKIP_RETURN_CODE), since it starts munged, slurmctld and slurmd.
[ "$(id -u)" -eq 0 ] || { echo "slurm e2e: skipped, needs root" >&2; exit 77; }
for p in munged slurmctld slurmd sbatch; do
  command -v "$p" >/dev/null || fail "$p is not installed (packaging/install-deps.sh installs slurm-wlm, munge)"
done
rm -rf "$WORK"
mkdir -p "$WORK"/{state,spool,munge}
node=$(hostname -s)
cpus=$(nproc)

# munge, on its own socket and key, so that nothing of the machine's is touched.
dd if=/dev/urandom of="$WORK/munge/munge.key" bs=1024 count=1 status=none
chmod 600 "$WORK/munge/munge.key"
munged --force --key-file="$WORK/munge/munge.key" --socket="$WORK/munge/munge.socket" \
  --pid-file="$WORK/munge/munged.pid" --log-file="$WORK/munge/munged.log" \
  --seed-file="$WORK/munge/munged.seed"
cleanup() {
  scontrol shutdown >/dev/null 2>&1 || true
  sleep 1
  for p in slurmd.pid slurmctld.pid munge/munged.pid; do
    [ -f "$WORK/$p" ] && kill "$(cat "$WORK/$p")" 2>/dev/null || true
  done
}
trap cleanup EXIT
# Free ports, so that a Slurm of the machine's own is not disturbed.
port=$((20000 + RANDOM % 20000))
cat > "$WORK/slurm.conf" <<CONF
ClusterName=gtstest
SlurmctldHost=$node
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$WORK/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$WORK/state
SlurmdSpoolDir=$WORK/spool
SlurmctldPidFile=$WORK/slurmctld.pid
SlurmdPidFile=$WORK/slurmd.pid
SlurmctldLogFile=$WORK/slurmctld.log
SlurmdLogFile=$WORK/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
NodeName=$node CPUs=$cpus State=UNKNOWN
PartitionName=batch Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$WORK/slurm.conf"
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for i in $(seq 1 60); do
  state=$(sinfo -h -o %T 2>/dev/null || true)
  [ "$state" = "idle" ] && break
  sleep 1
done
[ "$state" = "idle" ] || { cat "$WORK"/slurm*.log; fail "the node did not come up (state '$state')"; }
sinfo

export GTSTUDIO_CLI="$CLI"
export GTS_CPUS_PER_TASK=1  # a shard per core: two of the three shards run at once here
same_tree() {
  diff -r "$1" "$2" > "$WORK/diff" || { head -40 "$WORK/diff"; fail "$2 differs from $1"; }
}
opts=(--preset small --objects 4 --scenes 3 --views 2)
"$CLI" synth "${opts[@]}" --out "$WORK/whole" --quiet
bash "$SLURM/submit.sh" --wait synth 3 "$WORK/synth" "${opts[@]}" ||
  { cat "$WORK"/synth.parts/*.log; fail "the synth job failed"; }
same_tree "$WORK/whole" "$WORK/synth"

"$CLI" visibility "$WORK/whole" --report "$WORK/vis.csv" --quiet > /dev/null
bash "$SLURM/submit.sh" --wait visibility 3 "$WORK/vis-merged.csv" "$WORK/synth" ||
  { cat "$WORK"/vis-merged.csv.parts/*.log; fail "the visibility job failed"; }
# The merged Slurm-made dataset, computed in shards on Slurm, against one run on the whole.
cmp "$WORK/vis-merged.csv" "$WORK/vis.csv" || fail "the merged visibility report differs"

"$CLI" export "$WORK/whole" --out "$WORK/exp" --quiet > /dev/null
bash "$SLURM/submit.sh" --wait export 2 "$WORK/exp-merged" "$WORK/whole" ||
  { cat "$WORK"/exp-merged.parts/*.log; fail "the export job failed"; }
same_tree "$WORK/exp" "$WORK/exp-merged"

# One shard run again alone, as submit.sh's help says, is shard 2/3 again: its part is the same
# but for its wall time, and the merge of the parts is the same report.
part="$WORK/vis-merged.csv.parts/part-2.json"
untimed() { grep -v '^  "seconds": ' "$1"; }
untimed "$part" > "$WORK/part-2.before"
sbatch --wait --array=2 --cpus-per-task=1 --output="$WORK/rerun.log" \
  "$SLURM/visibility.sbatch" "$WORK/vis-merged.csv.parts" 3 "$WORK/synth" > /dev/null ||
  { cat "$WORK/rerun.log"; fail "a shard run again alone failed"; }
untimed "$part" | cmp - "$WORK/part-2.before" || fail "the shard run again alone differs"
"$CLI" merge visibility "$WORK"/vis-merged.csv.parts/part-{1,2,3}.json --out "$WORK/vis-again.csv" > /dev/null
cmp "$WORK/vis-again.csv" "$WORK/vis.csv" || fail "the merge after a rerun differs"

# A shard that fails (a dataset that is not there) keeps the merge from running: afterok.
set +e
bash "$SLURM/submit.sh" --wait visibility 2 "$WORK/never.csv" "$WORK/missing" > "$WORK/out" 2>&1
rc=$?
set -e
[ "$rc" -ne 0 ] || { cat "$WORK/out"; fail "a failed array let its merge succeed"; }
[ ! -e "$WORK/never.csv" ] || fail "the merge ran after a failed shard"
grep -q "missing" "$WORK"/never.csv.parts/gts-visibility-1.log || fail "the shard's log has no error"
echo "slurm e2e: ok"
