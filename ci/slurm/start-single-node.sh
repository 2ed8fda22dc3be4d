#!/bin/bash
# Starts a single-node Slurm cluster (Debian slurm-wlm 22.05 + munge) on this machine, as root:
# ProctrackType=proctrack/linuxproc, TaskPlugin=task/none, SelectType=select/cons_tres, no
# cgroup.conf. Idempotent: an already running cluster that answers is left alone.
# Time-bounded: gives up after GAITGEN_SLURM_START_TIMEOUT seconds (default 120), exit 4.
# Exit codes: 0 ready, 2 not root, 3 missing programs, 4 did not come up (logs on stderr),
# 5 an /etc/slurm/slurm.conf not written by this script exists.
set -euo pipefail
timeout_s=${GAITGEN_SLURM_START_TIMEOUT:-120}
conf=/etc/slurm/slurm.conf
marker="# written by gaitgen ci/slurm/start-single-node.sh"

[ "$(id -u)" = 0 ] || { echo "start-single-node.sh: must run as root (starts munged, slurmctld, slurmd)" >&2; exit 2; }
for p in munged slurmctld slurmd sinfo sbatch scontrol; do
  command -v "$p" > /dev/null || { echo "start-single-node.sh: '$p' not found (apt-get install slurm-wlm munge)" >&2; exit 3; }
done

host=$(hostname -s)
if sinfo -h -o '%T' 2> /dev/null | grep -Eq 'idle|mixed|allocated'; then
  echo "slurm: already up on $host"
  exit 0
fi

if [ -e "$conf" ] && ! grep -qF "$marker" "$conf"; then
  echo "start-single-node.sh: $conf exists and was not written by this script; not touching it" >&2
  exit 5
fi

cpus=$(nproc)
mem=$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)
mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm /etc/munge /var/lib/munge /var/log/munge /run/munge
cat > "$conf" <<CONF
$marker
ClusterName=gaitgen
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
ReturnToService=2
SlurmdTimeout=60
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF

# munge: a key once, then the daemon as the munge user.
if [ ! -s /etc/munge/munge.key ]; then
  dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
fi
if id munge > /dev/null 2>&1; then
  chown -R munge:munge /etc/munge /var/lib/munge /var/log/munge /run/munge
fi
chmod 0700 /etc/munge
chmod 0400 /etc/munge/munge.key
if ! pgrep -x munged > /dev/null; then
  if id munge > /dev/null 2>&1; then runuser -u munge -- munged; else munged --force; fi
fi

pgrep -x slurmctld > /dev/null || slurmctld
pgrep -x slurmd > /dev/null || slurmd

deadline=$((SECONDS + timeout_s))
while [ $SECONDS -lt $deadline ]; do
  state=$(sinfo -h -o '%T' 2> /dev/null | head -n1 || true)
  case "$state" in
    idle* | mixed* | allocated*) echo "slurm: up on $host ($cpus CPUs), node $state"; exit 0 ;;
    down* | drain* | drained*) scontrol update nodename="$host" state=resume > /dev/null 2>&1 || true ;;
  esac
  sleep 2
done
echo "start-single-node.sh: slurm did not come up within ${timeout_s}s (node state '${state:-none}')" >&2
tail -n 20 /var/log/slurm/slurmctld.log /var/log/slurm/slurmd.log >&2 2> /dev/null || true
exit 4
