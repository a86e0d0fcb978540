#!/usr/bin/env bash
# A real Slurm test: a single-node cluster on this machine runs a sweep as the
# array job `forager sweep --emit-slurm` writes (4 shards) and the dependent
# merge, and the merged sweep must equal an unsharded sweep of the same grid
# byte for byte (the summary.json performance blocks aside).
#
# Needs root (CI runs as root): installs Debian's slurm-wlm and munge when
# missing, runs slurmctld/slurmd from a private config (SLURM_CONF, nothing
# under /etc/slurm is touched) and stops every daemon it started, by pid,
# also on failure. Usage: tests/slurm/run.sh [path/to/forager]
set -euo pipefail
cd "$(dirname "$0")/../.."
FORAGER=$(realpath "${1:-target/release/forager}")
[ -x "$FORAGER" ] || { echo "slurm test: no forager binary at $FORAGER (build it first)"; exit 1; }
start=$(date +%s)

if ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
  echo "slurm test: installing slurm-wlm and munge"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq >/dev/null
  apt-get install -y -qq slurm-wlm munge >/dev/null
fi

work=$(mktemp -d /tmp/forager-slurm.XXXXXX)
started=()
cleanup() {
  for pidfile in "${started[@]}"; do
    [ -f "$pidfile" ] && kill "$(cat "$pidfile")" 2>/dev/null || true
  done
  sleep 1
  for pidfile in "${started[@]}"; do
    [ -f "$pidfile" ] && kill -9 "$(cat "$pidfile")" 2>/dev/null || true
  done
  rm -rf "$work" "${pidfile:-}"
}
trap cleanup EXIT

# munge: the package made a key; start the daemon unless one runs already.
# Its pid file goes to /run/munge, which the munge user owns.
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  mkdir -p /run/munge
  chown munge:munge /run/munge
  pidfile=/run/munge/forager-test-$$.pid
  su -s /bin/sh munge -c "/usr/sbin/munged --pid-file=$pidfile"
  for _ in $(seq 50); do [ -s "$pidfile" ] && break; sleep 0.1; done
  [ -s "$pidfile" ] || pgrep -n -x munged > "$pidfile"
  started+=("$pidfile")
  munge -n | unmunge >/dev/null
fi

host=$(hostname -s)
cpus=$(nproc)
mem=$(( $(free -m | awk '/^Mem:/{print $2}') - 1024 ))
mkdir -p "$work/ctld" "$work/d" "$work/log"
export SLURM_CONF="$work/slurm.conf"
cat > "$SLURM_CONF" <<CONF
ClusterName=forager-test
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
StateSaveLocation=$work/ctld
SlurmdSpoolDir=$work/d
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -f "$SLURM_CONF"; started+=("$work/slurmctld.pid")
slurmd -f "$SLURM_CONF"; started+=("$work/slurmd.pid")
for _ in $(seq 60); do
  sinfo -h -o %T 2>/dev/null | grep -q idle && break
  sleep 1
done
sinfo -h -o %T | grep -q idle || { echo "slurm test: the node did not come up"; cat "$work/log/"*; exit 1; }
ready=$(date +%s)

grid=(--preset baseline --vary arena.harvest_outer_radius=5,7,10 --vary swarm.storing_speed_factor=1,2
      --repeats 2 --steps 200)
"$FORAGER" sweep "${grid[@]}" --jobs 1 --emit-slurm "$work/job" --shards 4 --out "$work/merged" > "$work/submit.txt"
jobid=$(sbatch --parsable "$work/job/sweep.sbatch")
mergeid=$(sbatch --parsable --dependency=afterok:"$jobid" "$work/job/merge.sbatch")
echo "slurm test: array job $jobid (4 shards), merge job $mergeid"
for _ in $(seq 300); do
  [ -z "$(squeue -h -j "$jobid,$mergeid" 2>/dev/null)" ] && break
  sleep 1
done
[ -z "$(squeue -h -j "$jobid,$mergeid" 2>/dev/null)" ] || { echo "slurm test: jobs still queued after 300 s"; squeue; exit 1; }
[ -f "$work/merged/sweep.json" ] || { echo "slurm test: no merged sweep"; cat "$work/job/logs/"* 2>/dev/null; exit 1; }
for k in 1 2 3 4; do
  secs=$(cat "$work/job/shards/$k"/points/*/summary.json | grep -o '"wall_seconds": [0-9.e-]*' | awk '{s += $2} END {printf "%.3f", s}')
  echo "slurm test: shard $k: $(ls "$work/job/shards/$k/points" | wc -l) points, ${secs} s simulating"
done

"$FORAGER" sweep "${grid[@]}" --jobs 1 --out "$work/whole" 2>/dev/null
# Every file equal, summary.json's performance block (wall time) aside.
strip() { sed '/"performance": {/,/}/d' "$1"; }
fails=0
while IFS= read -r f; do
  if [[ "$f" == *summary.json ]]; then
    cmp -s <(strip "$work/whole/$f") <(strip "$work/merged/$f") || { echo "differs: $f"; fails=1; }
  else
    cmp -s "$work/whole/$f" "$work/merged/$f" || { echo "differs: $f"; fails=1; }
  fi
done < <(cd "$work/whole" && find . -type f | sort)
[ "$(cd "$work/whole" && find . -type f | wc -l)" = "$(cd "$work/merged" && find . -type f | wc -l)" ] || { echo "file counts differ"; fails=1; }
[ $fails = 0 ] || exit 1
end=$(date +%s)
echo "slurm test: merged sweep equals the unsharded sweep ($(cd "$work/whole" && find . -type f | wc -l) files); cluster up in $((ready - start)) s, jobs and checks $((end - ready)) s, total $((end - start)) s"
