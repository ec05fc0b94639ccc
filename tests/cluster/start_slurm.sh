#!/usr/bin/env bash
# A one-node SLURM cluster on this machine, for the cluster tests: Debian's slurm-wlm
# 22.05 (slurmctld, slurmd, munge), one partition "local" with this machine's CPUs and
# memory, job records in a completion log (jobcomp/filetxt: `sacct -c` reads it; no
# slurmdbd, so the executor's status queries use squeue).
#
#   tests/cluster/start_slurm.sh DIR     # installs the packages if missing, starts the
#                                        # daemons, waits until the node is idle; prints
#                                        # the environment (SLURM_CONF=...) to use
#   tests/cluster/stop_slurm.sh DIR      # ends every daemon it started, by PID
#
# Everything lives in DIR (state, logs, PID files) but the configuration, which is
# written where every SLURM client looks, /etc/slurm/slurm.conf: inside a job, Snakemake's
# jobstep executor drops SLURM_* variables (SLURM_CONF too) before its nested srun, so a
# configuration elsewhere would be lost there, as it never is on a real cluster. An
# existing /etc/slurm/slurm.conf that this script did not write is never replaced.
# stop_slurm.sh ends every daemon by PID and removes the configuration it wrote.
set -euo pipefail
DIR=$(realpath -m "${1:?usage: start_slurm.sh DIR}")
if [ "$(id -u)" != 0 ]; then
    echo "start_slurm: needs root (it writes /etc/slurm/slurm.conf and runs the daemons as root)" >&2
    exit 3
fi
mkdir -p "$DIR"/{state,spool,munge}
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    command -v apt-get >/dev/null || { echo "start_slurm: slurm-wlm is not installed and there is no apt-get" >&2; exit 3; }
    # the machine's package lists first; if they are stale (a package not found), fetch them
    install() { DEBIAN_FRONTEND=noninteractive apt-get install -y -q slurmctld slurmd slurm-client munge >>"$DIR/apt.log" 2>&1; }
    install || { apt-get update -q >>"$DIR/apt.log" 2>&1 && install; } \
        || { echo "start_slurm: apt-get install slurm-wlm failed (see $DIR/apt.log)" >&2; exit 3; }
fi
HOST=$(hostname -s)
CPUS=$(nproc)
MEM_MB=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 * 9 / 10 ))   # 90 %: slurmd needs its own
CONF_PATH=/etc/slurm/slurm.conf
MARK="# written by shearjam tests/cluster/start_slurm.sh"
if [ -e "$CONF_PATH" ] && ! head -1 "$CONF_PATH" | grep -q "^$MARK"; then
    echo "start_slurm: $CONF_PATH exists (a SLURM installation of this machine): not replacing it" >&2
    exit 3
fi
mkdir -p /etc/slurm
cat >"$DIR/slurm.conf" <<CONF
$MARK $DIR
ClusterName=shearjam-local
SlurmctldHost=$HOST
AuthType=auth/munge
AuthInfo=socket=$DIR/munge/munge.socket
CryptoType=crypto/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmctldLogFile=$DIR/slurmctld.log
SlurmdLogFile=$DIR/slurmd.log
SlurmctldPort=$((6817 + RANDOM % 1000 * 2))
SlurmdPort=$((7817 + RANDOM % 1000 * 2))
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/filetxt
JobCompLoc=$DIR/jobcomp.txt
MinJobAge=86400
NodeName=$HOST CPUs=$CPUS RealMemory=$MEM_MB State=UNKNOWN
PartitionName=local Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF
cp "$DIR/slurm.conf" "$CONF_PATH"
export SLURM_CONF="$CONF_PATH"
# munge: its own socket and PID file in DIR, the package's key
munged --socket="$DIR/munge/munge.socket" --pid-file="$DIR/munge.pid" --log-file="$DIR/munge.log" \
       --seed-file="$DIR/munge/seed" --force 2>>"$DIR/munge.log"
echo "start_slurm: munged $(cat "$DIR/munge.pid")" >&2
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 60); do          # the node comes up idle within seconds
    state=$(sinfo -h -N -o %t 2>/dev/null || true)
    [ "$state" = "idle" ] && break
    sleep 1
done
if [ "$state" != "idle" ]; then
    echo "start_slurm: the node is '$state' after 60 s (see $DIR/slurmctld.log, $DIR/slurmd.log)" >&2
    exit 4
fi
echo "start_slurm: node $HOST idle, partition local, $CPUS CPUs, $MEM_MB MB" >&2
