#!/usr/bin/env bash
# Starts and stops a private single-node Slurm cluster for the sweep tests: its own munge key and
# socket, slurmctld and slurmd on free loopback ports, all state, logs and the generated
# slurm.conf in one folder. Nothing outside that folder is read or changed.
#   single-node-slurm.sh start DIR   # prints SLURM_CONF=DIR/slurm.conf once the node is idle
#   single-node-slurm.sh stop DIR    # stops what start started (also after a failed start)
# Needs root (slurmd starts jobs as their user) and Debian's slurm-wlm and munge.
set -euo pipefail
action=${1:?usage: single-node-slurm.sh start|stop DIR} dir=${2:?usage: single-node-slurm.sh start|stop DIR}

fail() { echo "single-node-slurm: $*" >&2; exit 1; }

stop() {
  [ -d "$dir" ] || return 0
  if [ -f "$dir/slurm.conf" ] && [ -S "$dir/munge.socket" ]; then
    SLURM_CONF="$dir/slurm.conf" timeout 10 scontrol shutdown >/dev/null 2>&1 || true
  fi
  for p in slurmd slurmctld munged; do
    [ -f "$dir/$p.pid" ] || continue
    pid=$(cat "$dir/$p.pid")
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
    rm -f "$dir/$p.pid"
  done
}

# The first of `count` consecutive free TCP ports on loopback, from `from` on.
free_ports() {
  local from=$1 count=$2 p ok i
  for ((p = from; p < from + 2000; p++)); do
    ok=1
    for ((i = 0; i < count; i++)); do
      if (exec 3<>"/dev/tcp/127.0.0.1/$((p + i))") 2>/dev/null; then ok=0; break; fi
    done
    ((ok)) && { echo "$p"; return; }
  done
  fail "no free ports from $from"
}

start() {
  [ "$(id -u)" -eq 0 ] || fail "cannot start Slurm: slurmd must run as root (this is uid $(id -u))"
  for c in munged mungekey slurmctld slurmd sbatch scontrol sinfo; do
    command -v "$c" >/dev/null || fail "cannot start Slurm: '$c' is not installed (Debian packages slurm-wlm and munge)"
  done
  mkdir -p "$dir"
  chmod 0700 "$dir"
  mkdir -p "$dir/state" "$dir/spool"

  # munge: a key of our own, and a socket in our folder.
  rm -f "$dir/munge.key"
  mungekey --create --keyfile="$dir/munge.key"
  chmod 0600 "$dir/munge.key"
  munged --force --key-file="$dir/munge.key" --socket="$dir/munge.socket" \
    --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munged.seed" \
    || fail "munged did not start: $(tail -3 "$dir/munged.log" 2>/dev/null)"

  local host ports node
  host=$(hostname -s)
  ports=$(free_ports 17817 2)
  # The node as slurmd sees it (CPUs, sockets, memory), so that it is not drained as smaller
  # than configured.
  node=$(slurmd -C | head -1)
  cat > "$dir/slurm.conf" <<CONF
ClusterName=hbactest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge.socket
SlurmctldPort=$ports
SlurmdPort=$((ports + 1))
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF="$dir/slurm.conf"
  slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start: $(tail -5 "$dir/slurmctld.log" 2>/dev/null)"
  slurmd -f "$SLURM_CONF" || fail "slurmd did not start: $(tail -5 "$dir/slurmd.log" 2>/dev/null)"
  local state=""
  for _ in $(seq 150); do
    state=$(sinfo -h -N -o %t 2>/dev/null | head -1 || true)
    [ "$state" = idle ] && { echo "SLURM_CONF=$SLURM_CONF"; return; }
    sleep 0.2
  done
  fail "the node did not become idle within 30 s (state '$state'); slurmd.log: $(tail -5 "$dir/slurmd.log" 2>/dev/null)"
}

case $action in
  start) trap 'status=$?; ((status)) && stop; exit $status' EXIT; start ;;
  stop) stop ;;
  *) fail "unknown action '$action' (start or stop)" ;;
esac
