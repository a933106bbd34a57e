#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The Slurm path for real, on this machine alone: installs what is missing (Debian's slurmd,
# slurmctld, slurm-client and munge), starts munged, slurmctld and slurmd with a one-node
# configuration whose state, logs and sockets live in a temporary folder and whose addresses are all
# on the loopback, submits examples/cluster/slurm-heatmap.sbatch as a 4-task job array and the merge
# as a dependent job exactly as docs/harness.md tells a user, waits for both (bounded), checks that
# the merged files are byte-identical to an unsharded run of the same grid, and stops the daemons it
# started, by their process ids, whatever happened. Exit 0 only if all of that held.
#   bash examples/cluster/test-slurm.sh [bdd-sim]     (default: build/default/examples/bdd-sim, built if missing)
# Needs root (the daemons run as root here, with munge's key in the temporary folder).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
sim=${1:-$root/build/default/examples/bdd-sim}
fail() {
  echo "test-slurm: $*" >&2
  exit 1
}
[ "$(id -u)" -eq 0 ] || fail "needs root: it starts munged, slurmctld and slurmd"

# ---- what is missing, installed (idempotent) ------------------------------------------------------
missing=()
for pair in slurmctld:slurmctld slurmd:slurmd sbatch:slurm-client munged:munge; do
  command -v "${pair%%:*}" >/dev/null 2>&1 || missing+=("${pair#*:}")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "test-slurm: installing ${missing[*]}" >&2
  apt-get update -qq >/dev/null || fail "apt-get update failed"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null ||
    fail "installing ${missing[*]} failed"
fi
if [ ! -x "$sim" ]; then
  echo "test-slurm: building bdd-sim" >&2
  (cd "$root" && cmake --preset default >/dev/null && cmake --build --preset default --target bdd-sim >/dev/null) ||
    fail "building bdd-sim failed"
fi
sim=$(cd "$(dirname "$sim")" && pwd)/$(basename "$sim")

# ---- the daemons, on the loopback, in a temporary folder ----------------------------------------------
tmp=$(mktemp -d /tmp/bdd-slurm.XXXXXX)
chmod 755 "$tmp"
pids=()
stop_daemons() {
  local p
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null || true
  done
}
finish() {
  local status=$?
  stop_daemons
  if [ $status -ne 0 ]; then
    echo "test-slurm: failed; the daemons' logs:" >&2
    tail -n 20 "$tmp"/log/*.log >&2 2>/dev/null || true
  fi
  rm -rf "$tmp"
  exit $status
}
trap finish EXIT
trap 'exit 1' INT TERM HUP
mkdir -p "$tmp/state" "$tmp/spool" "$tmp/log" "$tmp/munge" "$tmp/work"
read_pid() {  # the daemon's pid file, once it is written (bounded)
  local file=$1
  for _ in $(seq 100); do
    if [ -s "$file" ]; then cat "$file"; return 0; fi
    sleep 0.1
  done
  return 1
}
head -c 1024 /dev/urandom >"$tmp/munge/munge.key"
chmod 400 "$tmp/munge/munge.key"
munged --force --socket="$tmp/munge/munge.sock" --key-file="$tmp/munge/munge.key" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/log/munged.log" --seed-file="$tmp/munge/seed" ||
  fail "munged did not start"
pids+=("$(read_pid "$tmp/munge/munged.pid")") || fail "munged wrote no pid file"
# Ports of this run's own (two processes of this script on one machine do not collide).
port=$((20000 + ($$ % 20000) * 2))
node=$(hostname -s)
cat >"$tmp/slurm.conf" <<CONF
ClusterName=bddtest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/munge.sock
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
# no cgroups in a container: processes tracked by their parent ids, no task containment
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
ReturnToService=2
MinJobAge=600
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=local Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
pids+=("$(read_pid "$tmp/slurmctld.pid")") || fail "slurmctld wrote no pid file"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
pids+=("$(read_pid "$tmp/slurmd.pid")") || fail "slurmd wrote no pid file"
state=""
for _ in $(seq 60); do
  state=$(sinfo -h -N -o %t 2>/dev/null || true)
  [ "$state" = "idle" ] && break
  sleep 0.5
done
[ "$state" = "idle" ] || fail "the node is not idle after 30 s (sinfo: '$state')"

# ---- the job array and the merge, as docs/harness.md says -------------------------------------------
grid=(--agent-episodes 2,4,6 --adversary-episodes 1,2 --trials 24 --detect-steps 2000 --seed 11)
cd "$tmp/work"
array=$(BDD_SIM="$sim" sbatch --parsable --array=0-3 --cpus-per-task=1 "$root/examples/cluster/slurm-heatmap.sbatch" \
  "${grid[@]}") || fail "sbatch of the job array failed"
array=${array%%;*}
merge=$(sbatch --parsable --dependency=afterok:"$array" --wrap \
  "$sim merge --out-dir results/heatmap results/shards/*.csv") || fail "sbatch of the merge job failed"
merge=${merge%%;*}
job_states() {  # JobState of every job (array tasks included) of the ids given
  local id
  for id in "$@"; do scontrol -o show job "$id" 2>/dev/null | grep -o "JobState=[A-Z_]*" | cut -d= -f2; done
}
# Wait (bounded) for the array's tasks to end, then for the merge: a merge whose tasks failed would
# wait on its dependency for ever.
wait_for() {  # job id, seconds: until none of its jobs is pending or running
  local id=$1 seconds=$2 states
  for _ in $(seq $((seconds * 2))); do
    states=$(job_states "$id" | sort -u | tr '\n' ' ')
    case "$states" in
      *PENDING* | *RUNNING* | *CONFIGURING* | *COMPLETING* | "") sleep 0.5 ;;
      *) return 0 ;;
    esac
  done
  return 1
}
wait_for "$array" 120 || fail "the array's tasks did not end within 120 s ($(job_states "$array" | tr '\n' ' '))"
[ "$(job_states "$array" | grep -c '^COMPLETED$')" -eq 4 ] ||
  fail "not every array task completed ($(job_states "$array" | tr '\n' ' ')); their logs: $(cat bdd-heatmap-*.log 2>/dev/null)"
wait_for "$merge" 60 || fail "the merge job did not end within 60 s ($(job_states "$merge"))"
[ "$(job_states "$merge")" = "COMPLETED" ] ||
  fail "the merge job did not complete ($(job_states "$merge")); its log: $(cat slurm-"$merge".out 2>/dev/null)"

# ---- the merged files against an unsharded run ----------------------------------------------------------
[ "$(ls results/shards/*.csv | wc -l)" -eq 4 ] || fail "expected 4 shard files in results/shards"
"$sim" heatmap "${grid[@]}" --out-dir unsharded >/dev/null 2>&1 || fail "the unsharded heatmap failed"
for f in heatmap.csv boundary.csv; do
  [ -f "results/heatmap/$f" ] || fail "the merge wrote no results/heatmap/$f"
  cmp -s "unsharded/$f" "results/heatmap/$f" || fail "results/heatmap/$f differs from the unsharded run's"
done
echo "test-slurm: 4 array tasks and the dependent merge completed under Slurm $(sinfo -V | cut -d' ' -f2) on one node;" \
  "heatmap.csv and boundary.csv byte-identical to the unsharded run"
