#!/usr/bin/env bash
# A one-node Slurm cluster on loopback, for tests/farm/slurm.sh: munged, slurmctld
# and slurmd from Debian's munge and slurm-wlm packages, every file (key, config,
# state, spool, logs, sockets) under one folder, every daemon on 127.0.0.1.
#
# Usage (as root): tests/farm/slurm-cluster.sh start|stop|status
#   start  writes $PRISM_SLURM_DIR (default /tmp/prism-slurm), starts the daemons and
#          waits until `sinfo` shows the node idle; prints the line to source:
#            . /tmp/prism-slurm/env      (exports SLURM_CONF)
#   stop   stops what start started (by the pids it recorded) and removes the folder.
# Ports: PRISM_SLURMCTLD_PORT (6817) and PRISM_SLURMD_PORT (6818), bound to
# 127.0.0.1 only (CommunicationParameters=NoCtldInAddrAny,NoInAddrAny).
set -euo pipefail
dir=${PRISM_SLURM_DIR:-/tmp/prism-slurm}
ctld_port=${PRISM_SLURMCTLD_PORT:-6817}
slurmd_port=${PRISM_SLURMD_PORT:-6818}

stop() {
    local name pid
    # slurmd first (it ends its jobs' steps), munged last (the others talk through it).
    for name in slurmd slurmctld munged; do
        [[ -f "$dir/$name.pid" ]] || continue
        pid=$(cat "$dir/$name.pid")
        if [[ -n "$pid" ]] && kill "$pid" 2>/dev/null; then
            for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
            kill -9 "$pid" 2>/dev/null || true
        fi
    done
    rm -rf "$dir"
}

start() {
    [[ $(id -u) == 0 ]] || { echo "slurm-cluster.sh: start needs root (it runs munged, slurmctld, slurmd)" >&2; exit 1; }
    local cmd
    for cmd in munged mungekey slurmctld slurmd sinfo; do
        command -v "$cmd" >/dev/null || { echo "slurm-cluster.sh: '$cmd' not found (apt-get install slurm-wlm munge)" >&2; exit 1; }
    done
    [[ ! -e "$dir" ]] || { echo "slurm-cluster.sh: $dir exists: a cluster is running (stop it first)" >&2; exit 1; }
    mkdir -p "$dir"/{munge,state,spool,log}
    chmod 700 "$dir/munge"
    mungekey --create --keyfile="$dir/munge/munge.key" --bits=1024 >/dev/null 2>&1 \
        || dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
    chmod 400 "$dir/munge/munge.key"
    local socket="$dir/munge/munge.socket"
    munged --force --key-file="$dir/munge/munge.key" --socket="$socket" --pid-file="$dir/munged.pid" \
        --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed"
    local cpus mem
    cpus=$(nproc)
    mem=1024
    cat >"$dir/slurm.conf" <<CONF
ClusterName=prism-test
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CryptoType=crypto/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
ReturnToService=2
KillWait=10
MinJobAge=600
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=main Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
    export SLURM_CONF="$dir/slurm.conf"
    echo "export SLURM_CONF=$SLURM_CONF" >"$dir/env"
    slurmctld -i -f "$SLURM_CONF"
    slurmd -N localhost -f "$SLURM_CONF"
    local state=""
    for _ in $(seq 150); do
        state=$(sinfo -h -N -n localhost -o %t 2>/dev/null || true)
        [[ "$state" == idle ]] && break
        sleep 0.2
    done
    if [[ "$state" != idle ]]; then
        echo "slurm-cluster.sh: the node is not idle after 30 s (state '${state:-none}'); logs:" >&2
        tail -n 20 "$dir"/log/*.log >&2 || true
        stop
        exit 1
    fi
    echo "slurm cluster up (node localhost, $cpus CPUs, 127.0.0.1:$ctld_port); . $dir/env"
}

case "${1:-}" in
    start) start ;;
    stop) stop ;;
    status) SLURM_CONF="$dir/slurm.conf" sinfo ;;
    *) echo "usage: $0 start|stop|status" >&2; exit 2 ;;
esac
