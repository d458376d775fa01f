#!/usr/bin/env bash
# A one-node Slurm cluster on localhost, without systemd, for the Slurm backend's tests and for
# trying the backend on a laptop:
#   bash scripts/slurm_cluster.sh install       Debian's munge, slurmctld, slurmd, slurm-client
#   bash scripts/slurm_cluster.sh start [DIR]   start munged, slurmctld, slurmd; wait for idle
#   bash scripts/slurm_cluster.sh stop  [DIR]   stop them again, leaving nothing running
#   bash scripts/slurm_cluster.sh stop-controller [DIR]   slurmctld alone (start brings it back)
#   bash scripts/slurm_cluster.sh status [DIR]  what runs
#   eval "$(bash scripts/slurm_cluster.sh env [DIR])"   SLURM_CONF for sbatch, squeue, ...
# DIR (default /tmp/wetgranular-slurm) holds the cluster's state, logs and job-completion file
# (DIR/log/jobcomp.txt, one key=value line per job end: the record the driver can read when
# squeue has forgotten a job). Accounting is off (no database); `sacct -c` reads the jobcomp
# file. The node takes every core of this machine (CR_CPU: CPUs are the consumable, memory
# not, so jobs run side by side). On failure the daemons' logs are printed.
set -euo pipefail

cmd=${1:-}
W=${2:-/tmp/wetgranular-slurm}
NODE=localhost
# A second cluster beside the first (a test of the queue's limits) takes other ports and adds
# its own lines to slurm.conf: SLURM_CLUSTER_PORT (slurmctld's; slurmd takes the next one) and
# SLURM_CLUSTER_EXTRA (lines such as "MaxJobCount=4", one per line; each replaces the line of its key).
CTLD_PORT=${SLURM_CLUSTER_PORT:-6817}
D_PORT=$((CTLD_PORT + 1))
EXTRA=${SLURM_CLUSTER_EXTRA:-}
# The cluster's own configuration, not /etc/slurm/slurm.conf: a machine's real Slurm setup is
# never touched. Clients find it through SLURM_CONF (the tests set it; see `env` below).
CONF=$W/slurm.conf
export SLURM_CONF=$CONF

log() { echo "slurm_cluster: $*" >&2; }
die() {
  log "$*"
  for f in "$W"/log/slurmctld.log "$W"/log/slurmd.log "$W"/log/slurmctld.out "$W"/log/slurmd.out; do
    [ -f "$f" ] && { echo "---- $f (last 30 lines)" >&2; tail -n 30 "$f" >&2; }
  done
  exit 1
}

# A pid that is alive and not a zombie (kill -0 succeeds on zombies).
alive() {
  local pid=$1
  [ -n "$pid" ] && [ -r "/proc/$pid/stat" ] && [ "$(awk '{print $3}' "/proc/$pid/stat")" != Z ]
}

# Waits up to $1 seconds for the command "${@:2}" to succeed.
wait_for() {
  local limit=$1
  shift
  local end=$((SECONDS + limit))
  until "$@" >/dev/null 2>&1; do
    [ $SECONDS -ge $end ] && return 1
    sleep 0.2
  done
}

install_packages() {
  local missing=()
  for p in munge slurmctld slurmd slurm-client; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  # Package scripts must not start daemons this script does not control.
  if [ ! -e /usr/sbin/policy-rc.d ]; then
    printf '#!/bin/sh\nexit 101\n' > /usr/sbin/policy-rc.d
    chmod 755 /usr/sbin/policy-rc.d
    # Removed again however the install ends: left behind, it would keep every later package
    # on this machine from starting its service.
    trap 'rm -f /usr/sbin/policy-rc.d' EXIT
  fi
  log "installing ${missing[*]}"
  apt-get update -q >/dev/null || die "apt-get update failed"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q -o DPkg::Lock::Timeout=300 \
    --no-install-recommends "${missing[@]}" >/dev/null || die "apt-get install ${missing[*]} failed"
}

write_conf() {
  local cpus mem
  cpus=$(nproc)
  mem=$(( $(free -m | awk '/^Mem:/ {print $2}') - 1024 ))
  mkdir -p "$W/state/ctld" "$W/state/d" "$W/log"
  cat > "$CONF" <<EOF
# Written by wetgranular's scripts/slurm_cluster.sh: a one-node test cluster.
ClusterName=wetgranular
SlurmctldHost=$NODE(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
SlurmctldPort=$CTLD_PORT
SlurmdPort=$D_PORT
StateSaveLocation=$W/state/ctld
SlurmdSpoolDir=$W/state/d
SlurmctldPidFile=$W/state/slurmctld.pid
SlurmdPidFile=$W/state/slurmd.pid
SlurmctldLogFile=$W/log/slurmctld.log
SlurmdLogFile=$W/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
MailProg=/bin/true
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/filetxt
JobCompLoc=$W/log/jobcomp.txt
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MinJobAge=300
MaxArraySize=1001
KillWait=5
InactiveLimit=0
NodeName=$NODE NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
  # Each extra line replaces the line of its key.
  local line
  while IFS= read -r line; do
    [ -z "$line" ] && continue
    sed -i "/^${line%%=*}=/d" "$CONF"
    printf '%s\n' "$line" >> "$CONF"
  done <<< "$EXTRA"
}

# munged is shared by every cluster on this machine: two starts at once (the test suite starts
# its two clusters side by side) take turns, and the second finds it answering.
start_munge() {
  (
    flock 9
    if [ -r /run/munge/munged.pid ] && alive "$(cat /run/munge/munged.pid)" &&
      munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
      exit 0
    fi
    if [ ! -s /etc/munge/munge.key ]; then
      mungekey --create --keyfile=/etc/munge/munge.key
      chown munge:munge /etc/munge/munge.key
      chmod 600 /etc/munge/munge.key
    fi
    install -d -o munge -g munge -m 0755 /run/munge
    # 9>&-: the daemon must not inherit the lock, or it would hold it for as long as it lives
    # and every later start would wait on it.
    runuser -u munge -- /usr/sbin/munged 9>&- || exit 1
    wait_for 10 bash -c 'munge -n | unmunge | grep -q Success' || exit 2
  ) 9> /tmp/wetgranular-slurm-munge.lock || die "munged did not start or does not answer"
}

start() {
  command -v slurmctld >/dev/null || die "slurmctld not installed (run: $0 install)"
  local ctld=0 d=0
  [ -r "$W/state/slurmctld.pid" ] && alive "$(cat "$W/state/slurmctld.pid")" && ctld=1
  [ -r "$W/state/slurmd.pid" ] && alive "$(cat "$W/state/slurmd.pid")" && d=1
  if [ $ctld -eq 1 ] && [ $d -eq 1 ]; then
    log "already running ($W)"
    return 0
  fi
  # Only what is not running starts: after stop-controller, the controller comes back to the
  # node and jobs it left running, from its saved state.
  [ $ctld -eq 0 ] && [ $d -eq 0 ] && write_conf
  start_munge
  if [ $ctld -eq 0 ]; then
    setsid slurmctld -D -f "$CONF" >> "$W/log/slurmctld.out" 2>&1 < /dev/null &
    echo $! > "$W/state/slurmctld.pid"
    wait_for 30 bash -c 'scontrol ping | grep -q UP' || die "slurmctld did not come up"
  fi
  if [ $d -eq 0 ]; then
    setsid slurmd -D -f "$CONF" -N "$NODE" >> "$W/log/slurmd.out" 2>&1 < /dev/null &
    echo $! > "$W/state/slurmd.pid"
  fi
  wait_for 60 bash -c 'case "$(sinfo -h -o %T | head -n1)" in idle|mixed|allocated) exit 0;; esac; exit 1' ||
    die "the node did not come up"
  log "up: node $NODE, $(nproc) CPUs, state in $W"
}

# The controller alone goes (as when it crashes or its host is down): sbatch and squeue fail,
# and the jobs already running go on on the node.
stop_controller() {
  local pid
  [ -r "$W/state/slurmctld.pid" ] || die "no controller in $W"
  pid=$(cat "$W/state/slurmctld.pid")
  kill -TERM "$pid" 2>/dev/null || true
  end=$((SECONDS + 20))
  end_or_kill "$pid"
  log "controller stopped; the node and its jobs go on"
}

# Waits up to the deadline `end` for pid $1 to end, then kills it.
end_or_kill() {
  while alive "$1" && [ $SECONDS -lt "$end" ]; do sleep 0.2; done
  if alive "$1"; then kill -KILL "$1" 2>/dev/null || true; fi
}

stop() {
  local slurm_pids=() m=""
  for f in "$W/state/slurmctld.pid" "$W/state/slurmd.pid"; do
    [ -r "$f" ] && slurm_pids+=("$(cat "$f")")
  done
  [ -r /run/munge/munged.pid ] && m=$(cat /run/munge/munged.pid)
  if command -v scontrol >/dev/null; then scontrol shutdown >/dev/null 2>&1 || true; fi
  # munged last: slurmctld and slurmd talk to it while they shut down.
  end=$((SECONDS + 20))
  for pid in "${slurm_pids[@]}"; do end_or_kill "$pid"; done
  # munged serves every cluster on this machine: it stays while another one still runs.
  if [ -n "$m" ] && pgrep -x 'slurmctld|slurmd' >/dev/null; then
    log "munged stays: another cluster's daemons still run"
    m=""
  fi
  if [ -n "$m" ]; then
    kill -TERM "$m" 2>/dev/null || true
    end_or_kill "$m"
  fi
  for pid in "${slurm_pids[@]}" $m; do
    if alive "$pid"; then die "pid $pid still runs after stop"; fi
  done
  rm -f "$W/state/slurmctld.pid" "$W/state/slurmd.pid"
  log "stopped"
}

status() {
  local any=0
  for name in slurmctld slurmd; do
    if [ -r "$W/state/$name.pid" ] && alive "$(cat "$W/state/$name.pid")"; then
      echo "$name: running (pid $(cat "$W/state/$name.pid"))"
      any=1
    else
      echo "$name: not running"
    fi
  done
  [ $any -eq 1 ] && sinfo 2>/dev/null || true
}

case "$cmd" in
  install) install_packages ;;
  start) start ;;
  stop) stop ;;
  stop-controller) stop_controller ;;
  status) status ;;
  env) echo "export SLURM_CONF=$CONF" ;;
  *)
    echo "usage: $0 install | start [DIR] | stop [DIR] | stop-controller [DIR] | status [DIR] | env [DIR]" >&2
    exit 2
    ;;
esac
