#!/usr/bin/env bash
# Slurm for real, on this machine: starts a single-node cluster from Debian's slurm-wlm and munge
# (installing them on first use), submits the README's job array (assets/slurm/monte-carlo.sbatch)
# with small sizes, merges the shards, and checks that the merged study equals the one computed on
# one machine, and that a merge with a shard left out names it.
#
# Usage: tests/slurm/smoke.sh [SYNSEEK_BINARY]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
bin="$(cd "$(dirname "${1:-$here/../../target/release/synseek}")" && pwd)/$(basename "${1:-synseek}")"
[[ -x "$bin" ]] || { echo "no synseek binary at $bin"; exit 1; }
script="$here/../../assets/slurm/monte-carlo.sbatch"

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  echo "== installing slurm-wlm and munge (Debian)"
  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge) >/dev/null
fi

host=$(hostname -s)
cpus=$(nproc)
mkdir -p /etc/slurm /var/lib/slurm/slurmd /var/lib/slurm/slurmctld /var/log/slurm /run/munge
chown munge:munge /run/munge 2>/dev/null || true
if [[ ! -s /etc/munge/munge.key ]]; then
  (mungekey --create 2>/dev/null || dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 2>/dev/null)
  chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
fi
if [[ ! -s /etc/slurm/slurm.conf ]]; then
  cat > /etc/slurm/slurm.conf <<CONF
ClusterName=local
SlurmctldHost=$host
ProctrackType=proctrack/linuxproc
ReturnToService=2
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmdSpoolDir=/var/lib/slurm/slurmd
StateSaveLocation=/var/lib/slurm/slurmctld
SlurmUser=root
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=main Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
fi
pgrep -x munged >/dev/null || munged --force || sudo -u munge munged
pgrep -x slurmctld >/dev/null || slurmctld
pgrep -x slurmd >/dev/null || slurmd
for _ in $(seq 1 60); do sinfo -h 2>/dev/null | grep -qE "idle|mix|alloc" && break; sleep 1; done
sinfo -h | grep -qE "idle|mix|alloc" || { sinfo; tail -20 /var/log/slurm/slurmctld.log /var/log/slurm/slurmd.log; echo "Slurm did not come up"; exit 1; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
runs=24
shards=4
echo "== sbatch --array=1-$shards (RUNS=$runs) $script"
# The README's script, with small sizes: the command line overrides its #SBATCH lines.
PATH="$(dirname "$bin"):$PATH" timeout 900 sbatch --wait --array=1-$shards --cpus-per-task=1 \
  --export=ALL,RUNS=$runs --output="$work/slurm-%A_%a.out" "$script"
ls shards
for k in $(seq 1 $shards); do
  [[ -s "shards/sphere.monte-carlo.shard-$k-of-$shards.json" ]] || { cat "$work"/slurm-*.out; echo "shard $k/$shards missing"; exit 1; }
done
"$bin" sweep merge shards/sphere.monte-carlo.shard-*.json --out results
"$bin" sweep monte-carlo sphere --runs $runs --seed 7 --no-record --out whole >/dev/null
cmp whole/sphere.monte-carlo.json results/sphere.monte-carlo.json
cmp whole/sphere.monte-carlo.csv results/sphere.monte-carlo.csv
echo "== the merged study equals the single-machine one"

# A job array numbered from 0 splits the study the same way.
SLURM_ARRAY_TASK_ID=0 SLURM_ARRAY_TASK_COUNT=$shards SLURM_ARRAY_TASK_MIN=0 \
  "$bin" sweep monte-carlo sphere --runs $runs --seed 7 --no-record --out zero >/dev/null
cmp zero/sphere.monte-carlo.shard-1-of-$shards.json shards/sphere.monte-carlo.shard-1-of-$shards.json

set +e
msg=$("$bin" sweep merge shards/sphere.monte-carlo.shard-{1,2,3}-of-$shards.json --out partial 2>&1)
code=$?
set -e
[[ $code -eq 2 && "$msg" == *"missing shard(s) 4/$shards"* ]] || { echo "merge of 3 of $shards shards: exit $code, $msg"; exit 1; }
echo "slurm smoke test: 1 passed, 0 failed"
