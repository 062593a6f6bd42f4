#!/usr/bin/env bash
# A single-node Slurm on localhost for tests/slurm.rs, all of it inside DIR: its own munged
# (socket, key copy, logs), slurmctld and slurmd with a minimal slurm.conf written here.
#
#   bash tests/slurm/cluster.sh start DIR    prints the SLURM_CONF to use; exits 2 when slurm
#                                            or munge is not installed or cannot start
#   bash tests/slurm/cluster.sh stop DIR     stops the three daemons (by their pid files)
#
# Needs root (slurmd runs jobs as the submitting user) and Debian's slurm-wlm and munge.
set -euo pipefail
action=$1
dir=$(realpath -m "$2")

stop() {
    for d in slurmd slurmctld munged; do
        if [ -f "$dir/$d.pid" ]; then
            pid=$(cat "$dir/$d.pid")
            kill "$pid" 2>/dev/null || true
            for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
            kill -9 "$pid" 2>/dev/null || true
            rm -f "$dir/$d.pid"
        fi
    done
}

cannot() {
    echo "slurm cannot start here: $*" >&2
    stop
    exit 2
}

case $action in
stop)
    stop
    exit 0
    ;;
start) ;;
*)
    echo "usage: $0 start|stop DIR" >&2
    exit 1
    ;;
esac

for tool in munged slurmctld slurmd sbatch squeue; do
    command -v "$tool" >/dev/null || cannot "$tool is not installed (apt-get install slurm-wlm munge)"
done
[ "$(id -u)" = 0 ] || cannot "not root"
[ -r /etc/munge/munge.key ] || cannot "no /etc/munge/munge.key"

mkdir -p "$dir"/{state,spool,munge,log}
chmod 700 "$dir/munge"
install -m 400 /etc/munge/munge.key "$dir/munge/munge.key"
host=$(hostname -s)
# Free ports for the controller and the node daemon.
port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }
ctl_port=$(port)
node_port=$(port)
cpus=$(nproc)
mem=$(awk '/MemTotal/ { print int($2 / 1024 / 2) }' /proc/meminfo)

cat >"$dir/slurm.conf" <<CONF
ClusterName=actccs-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctl_port
SlurmdPort=$node_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool/%n
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
MinJobAge=300
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
echo "$dir/slurm.conf" >"$dir/conf-path"

munged --force --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/munged.pid" --log-file="$dir/log/munged.log" \
    --seed-file="$dir/munge/munged.seed" || cannot "munged did not start ($(tail -n 3 "$dir/log/munged.log" 2>/dev/null))"
export SLURM_CONF=$dir/slurm.conf
slurmctld -f "$SLURM_CONF" || cannot "slurmctld did not start"
slurmd -f "$SLURM_CONF" || cannot "slurmd did not start"

# Wait until the node takes jobs.
for _ in $(seq 150); do
    state=$(sinfo -h -n "$host" -o %t 2>/dev/null || true)
    if [ "$state" = idle ]; then
        echo "$SLURM_CONF"
        exit 0
    fi
    sleep 0.2
done
cannot "the node is not idle after 30 s (state '${state:-?}'; see $dir/log)"
