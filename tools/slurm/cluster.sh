#!/usr/bin/env bash
# A throwaway single-node Slurm cluster (munged, slurmctld, slurmd on
# localhost, as root) in a temporary directory, for tests. Source it, then:
#   slurm_start        configures and starts the daemons; exports SLURM_CONF
#                      and SLURM_TMP (the directory; jobs may write under it)
#   slurm_stop         stops every daemon it started and removes the directory
# The ports are free loopback ports picked at start, so a cluster someone
# else runs cannot collide. Needs Debian's slurm-wlm and munge.

SLURM_TMP=""
SLURM_PIDS=()

slurm_free_port() {
  python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

slurm_start() {
  local cpus=${1:-2}
  SLURM_TMP=$(mktemp -d /tmp/aerobat-slurm.XXXXXX)
  chmod 755 "$SLURM_TMP"
  local d=$SLURM_TMP
  mkdir -p "$d/munge" "$d/state" "$d/spool" "$d/log" "$d/run"
  chmod 700 "$d/munge"
  # munge: a fresh key, its own socket
  dd if=/dev/urandom of="$d/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$d/munge/munge.key"
  munged --force --key-file="$d/munge/munge.key" --socket="$d/munge/munge.socket" \
    --pid-file="$d/munge/munged.pid" --log-file="$d/log/munged.log" \
    --seed-file="$d/munge/munge.seed" || { cat "$d/log/munged.log" >&2; return 1; }
  SLURM_PIDS+=("$(cat "$d/munge/munged.pid")")
  local ctld_port slurmd_port
  ctld_port=$(slurm_free_port)
  slurmd_port=$(slurm_free_port)
  cat >"$d/slurm.conf" <<CONF
ClusterName=aerobat-test
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$d/munge/munge.socket
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool/slurmd-%n
SlurmctldPidFile=$d/run/slurmctld.pid
SlurmdPidFile=$d/run/slurmd-%n.pid
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SlurmdParameters=config_overrides
SchedulerParameters=sched_interval=1
MaxArraySize=10001
InactiveLimit=0
KillWait=5
MinJobAge=300
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=1000 State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$d/slurm.conf SLURM_TMP
  slurmctld -f "$SLURM_CONF" -i || { cat "$d/log/slurmctld.log" >&2; return 1; }
  sleep 0.5
  SLURM_PIDS+=("$(cat "$d/run/slurmctld.pid")")
  slurmd -f "$SLURM_CONF" -N localhost || { cat "$d/log/slurmd.log" >&2; return 1; }
  local i
  for i in $(seq 60); do
    [ -f "$d/run/slurmd-localhost.pid" ] && sinfo -h -N -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)' && break
    sleep 0.5
  done
  SLURM_PIDS+=("$(cat "$d/run/slurmd-localhost.pid" 2>/dev/null)")
  sinfo -h -N -o '%T' | grep -qE '^(idle|mixed|allocated)' || {
    sinfo >&2; tail -20 "$d/log/slurmctld.log" "$d/log/slurmd.log" >&2; return 1; }
}

slurm_stop() {
  [ -n "$SLURM_TMP" ] || return 0
  scancel --full -u root >/dev/null 2>&1 || true
  local p k
  # slurmd, slurmctld, then munged (reverse start order), each by its pid
  for ((k=${#SLURM_PIDS[@]}-1; k>=0; k--)); do
    p=${SLURM_PIDS[$k]}
    [ -n "$p" ] && kill "$p" 2>/dev/null || true
  done
  for ((k=${#SLURM_PIDS[@]}-1; k>=0; k--)); do
    p=${SLURM_PIDS[$k]}
    for _ in $(seq 40); do [ -n "$p" ] && kill -0 "$p" 2>/dev/null || break; sleep 0.25; done
    [ -n "$p" ] && kill -9 "$p" 2>/dev/null || true
  done
  SLURM_PIDS=()
  rm -rf "$SLURM_TMP"
  SLURM_TMP=""
}
