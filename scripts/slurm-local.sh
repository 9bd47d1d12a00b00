#!/usr/bin/env bash
# A one-node Slurm on localhost, from Debian's slurm-wlm and munge, for trying and testing
# `sphd --executor slurm`. Usage: scripts/slurm-local.sh start|stop|status
#   start: writes /etc/slurm/slurm.conf for this machine's CPUs and memory (no cgroups, no
#          accounting database), starts munged, slurmctld and slurmd, and returns once sinfo shows
#          the node idle. Idempotent: a running local Slurm is left as it is.
#   stop:  cancels the jobs left, stops slurmd, slurmctld and the munged it started, and returns
#          once none of them runs (no job step either). Idempotent.
# Needs root (or sudo) and the packages slurm-wlm and munge (scripts/test.sh installs them). A
# slurm.conf that this script did not write is never overwritten. State, spool and logs go to
# $SPH_SLURM_DIR (default /var/tmp/sph-slurm-local).
set -euo pipefail

ROOT=${SPH_SLURM_DIR:-/var/tmp/sph-slurm-local}
CONF=/etc/slurm/slurm.conf
MARK="# Written by sph scripts/slurm-local.sh"
DEADLINE_S=${SPH_SLURM_TIMEOUT:-60}

die() {
  echo "slurm-local: $*" >&2
  exit 1
}
say() { echo "slurm-local: $*"; }

if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || die "needs root (or sudo)"
  exec sudo --preserve-env=SPH_SLURM_DIR,SPH_SLURM_TIMEOUT "$0" "$@"
fi

# The process of a pid file runs (a zombie, not yet reaped, does not).
alive() {
  [ -f "$1" ] || return 1
  local pid state
  pid=$(cat "$1")
  state=$(awk '{print $3}' "/proc/$pid/stat" 2>/dev/null) || return 1
  [ -n "$state" ] && [ "$state" != Z ]
}

# Waits until the command succeeds, at most DEADLINE_S seconds.
wait_for() {
  local what=$1
  shift
  local end=$((SECONDS + DEADLINE_S))
  until "$@"; do
    [ $SECONDS -lt $end ] || return 1
    sleep 0.2
  done
  : "$what"
}

# The job steps left by this Slurm: slurmstepd processes (they daemonize, so no parent tells
# them), found by their executable; only looked for once slurmd and slurmctld are stopped.
stepd_pids() {
  local p exe
  for p in /proc/[0-9]*; do
    exe=$(readlink "$p/exe" 2>/dev/null) || continue
    case "$exe" in */slurmstepd | */slurmstepd-wlm) echo "${p#/proc/}" ;; esac
  done
  return 0
}

# True when none of the given processes runs.
none_alive() {
  local p
  for p in "$@"; do
    case $(awk '{print $3}' "/proc/$p/stat" 2>/dev/null) in "" | Z) ;; *) return 1 ;; esac
  done
  return 0
}

# A process and all its descendants, deepest first (from /proc: procps may be missing).
tree_pids() {
  local c stat
  for stat in /proc/[0-9]*/stat; do
    # Field 4 is the parent's pid; the command name (field 2) may hold spaces: cut after ')'.
    c=$(sed -e 's/^.*) [A-Za-z] \([0-9]*\) .*$/\1/' "$stat" 2>/dev/null) || continue
    [ "$c" = "$1" ] && tree_pids "$(basename "$(dirname "$stat")")"
  done
  echo "$1"
}

node_ready() {
  sinfo -h -o '%T' 2>/dev/null | grep -Eq '^(idle|mixed|allocated)$'
}

write_conf() {
  if [ -f "$CONF" ] && ! grep -qF "$MARK" "$CONF"; then
    die "$CONF exists and was not written by this script; not touching it"
  fi
  local node
  # slurmd -C prints this machine's CPUs, sockets, cores, threads and memory.
  node=$(slurmd -C | head -n 1 | sed -e 's/^NodeName=[^ ]*//')
  [ -n "$node" ] || die "slurmd -C printed nothing"
  mkdir -p /etc/slurm
  cat >"$CONF.tmp" <<EOF
$MARK: a one-node Slurm on localhost.
ClusterName=sphlocal
SlurmctldHost=localhost
SlurmUser=root
# Jobs that ask no memory get 1 GiB per CPU (not the whole node).
DefMemPerCPU=1024
SlurmdUser=root
AuthType=auth/munge
# A requeued job waits cred_expire seconds before it starts again (120 by default).
AuthInfo=cred_expire=10
CredType=cred/munge
StateSaveLocation=$ROOT/state
SlurmdSpoolDir=$ROOT/spool
SlurmctldPidFile=$ROOT/run/slurmctld.pid
SlurmdPidFile=$ROOT/run/slurmd.pid
SlurmctldLogFile=$ROOT/log/slurmctld.log
SlurmdLogFile=$ROOT/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# No cgroups: processes are tracked by their parents, tasks are not bound.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
# No accounting database: sacct has nothing, squeue and scontrol tell the states.
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
# Quick to notice a lost slurmd, quick to bring its node back when it registers again.
SlurmdTimeout=10
ReturnToService=2
# Finished jobs stay visible to scontrol for 10 minutes.
MinJobAge=600
JobRequeue=1
KillWait=5
NodeName=localhost NodeAddr=127.0.0.1$node State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
  mv "$CONF.tmp" "$CONF"
}

start_munge() {
  # A munged already serving (the system's, or ours) is used as it is.
  if munge -n </dev/null 2>/dev/null | unmunge >/dev/null 2>&1; then return 0; fi
  if [ ! -s /etc/munge/munge.key ]; then
    mkdir -p /etc/munge
    dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 status=none
  fi
  chown munge:munge /etc/munge /etc/munge/munge.key
  chmod 0700 /etc/munge
  chmod 0400 /etc/munge/munge.key
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge
  rm -f /run/munge/munged.pid
  runuser -u munge -- /usr/sbin/munged --pid-file=/run/munge/munged.pid \
    --log-file=/var/log/munge/munged.log
  wait_for "munged" sh -c 'munge -n </dev/null 2>/dev/null | unmunge >/dev/null 2>&1' ||
    die "munged did not start (see /var/log/munge/munged.log)"
  # Ours to stop.
  cp /run/munge/munged.pid "$ROOT/run/munged.pid"
}

start() {
  command -v slurmctld >/dev/null || die "no slurmctld: install slurm-wlm and munge (scripts/test.sh does)"
  mkdir -p "$ROOT/state" "$ROOT/spool" "$ROOT/log" "$ROOT/run"
  if alive "$ROOT/run/slurmctld.pid" && alive "$ROOT/run/slurmd.pid" && node_ready; then
    say "already running"
    return 0
  fi
  write_conf
  start_munge
  if ! alive "$ROOT/run/slurmctld.pid"; then
    # -c: a clean start, no jobs kept from an earlier one; -i: ignore a stale state file.
    /usr/sbin/slurmctld -c -i
  fi
  wait_for slurmctld sh -c 'scontrol ping 2>/dev/null | grep -q UP' ||
    die "slurmctld did not start (see $ROOT/log/slurmctld.log)"
  if ! alive "$ROOT/run/slurmd.pid"; then /usr/sbin/slurmd -N localhost; fi
  if ! wait_for node node_ready; then
    # A node left DOWN or DRAINED by an earlier run: bring it back once.
    scontrol update NodeName=localhost State=RESUME >/dev/null 2>&1 || true
    wait_for node node_ready ||
      die "the node is not idle: $(sinfo -h -o '%T %E' 2>&1) (see $ROOT/log/slurmd.log)"
  fi
  say "running: $(sinfo -h -o '%P %D %T %c CPUs %m MiB' | head -n 1)"
}

stop_pid() {
  local file=$1 name=$2
  alive "$file" || {
    rm -f "$file"
    return 0
  }
  local pid
  pid=$(cat "$file")
  kill "$pid" 2>/dev/null || true
  if ! wait_for "$name" none_alive "$pid"; then
    kill -9 "$pid" 2>/dev/null || true
  fi
  rm -f "$file"
}

stop() {
  if alive "$ROOT/run/slurmctld.pid"; then
    local jobs
    jobs=$(squeue -h -o %i 2>/dev/null || true)
    # shellcheck disable=SC2086
    [ -z "$jobs" ] || scancel $jobs 2>/dev/null || true
    # Without slurmd the jobs cannot end: their steps are ended below.
    if alive "$ROOT/run/slurmd.pid"; then
      wait_for "jobs to end" sh -c '[ -z "$(squeue -h -o %i 2>/dev/null)" ]' ||
        echo "slurm-local: jobs still listed after scancel; stopping anyway" >&2
    fi
  fi
  stop_pid "$ROOT/run/slurmd.pid" slurmd
  stop_pid "$ROOT/run/slurmctld.pid" slurmctld
  # Job steps outlive a killed slurmd; with slurmd gone they are ours to end.
  local left="" s
  for s in $(stepd_pids); do left="$left $(tree_pids "$s" | tr '\n' ' ')"; done
  if [ -n "${left// /}" ]; then
    # shellcheck disable=SC2086
    kill -9 $left 2>/dev/null || true
  fi
  stop_pid "$ROOT/run/munged.pid" munged
  wait_for "job steps" none_alive $left || die "job steps still running:$left"
  say "stopped"
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status)
    if node_ready; then sinfo; else
      echo "slurm-local: not running"
      exit 1
    fi
    ;;
  *)
    echo "usage: $0 start|stop|status" >&2
    exit 2
    ;;
esac
