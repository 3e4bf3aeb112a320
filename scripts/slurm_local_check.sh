#!/usr/bin/env bash
# Start a one-node Slurm (slurmctld + slurmd, a minimal slurm.conf, all in a temporary
# folder, ports 16817/16818 on localhost, no munge: auth/none), run a small sweep through
# scripts/sweep_slurm.sh as a real job array, and check the merged CSV against the local
# sweep's (wall_s aside). Needs root (slurmd runs the tasks as the submitting user and
# slurmctld's SlurmUser is root here). Not a ctest entry: docs/benchmarks.md, "Sweeps",
# records what it did on this machine.
#   scripts/slurm_local_check.sh build/vrsim [STARTUP_SECONDS (default 60)]
# Exit status: 0 the array ran and merged equal, 1 it did not, 3 Slurm did not start within
# the time allowed (said on stderr, with the daemons' logs).
set -euo pipefail
vrsim=$(realpath "$1") limit=${2:-60}
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d /tmp/vrsim-slurm-XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  rm -rf "$tmp"
}
trap cleanup EXIT
cpus=$(nproc)
cat >"$tmp/slurm.conf" <<CONF
ClusterName=vrsim
SlurmctldHost=localhost
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/none
CredType=cred/none
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
NodeName=localhost CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
mkdir -p "$tmp/state" "$tmp/spool"
export SLURM_CONF=$tmp/slurm.conf
slurmctld=$(command -v slurmctld || echo /usr/sbin/slurmctld)
slurmd=$(command -v slurmd || echo /usr/sbin/slurmd)
"$slurmctld" -D -i -f "$SLURM_CONF" >"$tmp/slurmctld.out" 2>&1 &
pids+=($!)
"$slurmd" -D -f "$SLURM_CONF" -N localhost >"$tmp/slurmd.out" 2>&1 &
pids+=($!)
t0=$SECONDS
until sinfo -h -o '%T' 2>/dev/null | grep -q -E '^idle'; do
  if ((SECONDS - t0 > limit)); then
    echo "slurm_local_check: Slurm did not reach an idle node within ${limit} s" >&2
    tail -n 5 "$tmp"/slurmctld.log "$tmp"/slurmd.log "$tmp"/*.out >&2 2>/dev/null || true
    exit 3
  fi
  sleep 1
done
echo "Slurm up after $((SECONDS - t0)) s: $(sinfo -h -o '%N %T %c CPUs')"

mkdir "$tmp/work"
sweep=(sweep --set n=8 --set mem_lines=2,3 --views 30:60,200:120.5)
"$vrsim" "${sweep[@]}" --out "$tmp/work/local.csv" --jobs 2
"$vrsim" "${sweep[@]}" --jobs-file "$tmp/work/jobs.txt" --rows-dir "$tmp/work/rows"
t1=$SECONDS
bash "$here/sweep_slurm.sh" --jobs-file "$tmp/work/jobs.txt" --rows-dir "$tmp/work/rows" \
  --out "$tmp/work/slurm.csv" --wait
echo "array and merge done in $((SECONDS - t1)) s"
ls "$tmp/work/rows"
drop_wall() { sed 's/,[^,]*$//' "$1"; }
if diff <(drop_wall "$tmp/work/local.csv") <(drop_wall "$tmp/work/slurm.csv"); then
  echo "ok: the Slurm array's merged CSV equals the local sweep's ($(($(wc -l <"$tmp/work/slurm.csv") - 1)) rows, wall_s aside)"
else
  echo "FAIL: the Slurm array's CSV differs from the local sweep's" >&2
  exit 1
fi
