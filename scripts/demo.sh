#!/usr/bin/env bash
# The main job, end to end: installs and builds (scripts/setup.sh), starts sphd with its embedded
# defaults (data in $XDG_DATA_HOME/sph or ~/.local/share/sph, SQLite, 127.0.0.1:7878) unless one
# already runs there, submits a case with `sphctl submit ... --watch` to follow it live, says
# where its snapshots are, and stops the daemon it started.
# Usage: scripts/demo.sh [CASE.json [--set KEY=VALUE ...]]
# Default: the Re = 100 cylinder, coarsened to D/dx = 10 and cut to t U/D = 30 so that it runs in a
# few minutes on 2 cores (C_D, C_L stream live; the shedding starts near the end).
# The shipped resolution and length: scripts/demo.sh cases/cylinder_re100.json
# SKIP_SETUP=1 skips the install and build; BUILD_DIR (default build) names the build folder.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
if [ $# -gt 0 ]; then
  CASE=$1
  shift
else
  CASE=cases/cylinder_re100.json
  set -- --set dx=0.1 --set end_time=30
fi

if [ "${SKIP_SETUP:-}" != 1 ]; then scripts/setup.sh "$BUILD_DIR"; fi
SPHD=$BUILD_DIR/server/sphd
SPHCTL=$BUILD_DIR/client/sphctl
DATA=${XDG_DATA_HOME:-$HOME/.local/share}/sph

started=""
stop_daemon() {
  if [ -n "$started" ] && kill -0 "$started" 2>/dev/null; then
    kill -TERM "$started"
    wait "$started" || true
  fi
}
trap stop_daemon EXIT

# Starts sphd with ARGS and waits until it answers; fails when it exits first.
start_daemon() {
  "$SPHD" --log-level warn "$@" &
  started=$!
  for _ in $(seq 300); do
    "$SPHCTL" server >/dev/null 2>&1 && return 0
    kill -0 "$started" 2>/dev/null || { started=""; return 1; }
    sleep 0.1
  done
  return 1
}

if "$SPHCTL" server >/dev/null 2>&1; then
  echo "demo: using the sphd already running for $DATA"
elif ! start_daemon; then
  echo "demo: 127.0.0.1:7878 is taken; starting sphd on a free port (sphctl finds it in $DATA/endpoint)"
  start_daemon --listen 127.0.0.1:0 || { echo "demo: sphd did not start (see $DATA/sphd.log)" >&2; exit 1; }
fi
"$SPHCTL" server

# The idempotency key names this submission, so its job id can be asked for afterwards.
key="demo-$(date +%s)-$$"
rc=0
"$SPHCTL" submit "$CASE" "$@" --idempotency-key "$key" --watch || rc=$?
job=$("$SPHCTL" submit "$CASE" "$@" --idempotency-key "$key" --json | jq -r .job_id)

echo
"$SPHCTL" status "$job"
echo
echo "Snapshots: $DATA/jobs/$job/snapshots/ (HDF5, one file per snapshot)."
echo "Open them in ParaView: paraview $DATA/jobs/$job/snapshots/snapshots.xmf"
echo "  (File > Open snapshots.xmf with the Xdmf3 reader, Apply; representation Point Gaussian,"
echo "   colour by p or vx; Play steps through the snapshots.)"
echo "From another machine: sphctl fetch $job --all -o snapshots/  (the HDF5 files, checked)"
exit "$rc"
