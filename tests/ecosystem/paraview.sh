#!/usr/bin/env bash
# paraview.sh [--render] SCRIPT ARGS...: runs SCRIPT in pvpython, off screen. Reading needs no
# display. Debian's ParaView renders through X even off screen, so with --render and no DISPLAY
# it starts its own Xvfb for the run (and stops it after). Exits 77 (skipped) when pvpython or,
# for --render without a display, Xvfb is not installed (scripts/test.sh installs both).
set -u
render=0
if [ "${1:-}" = "--render" ]; then render=1; shift; fi
if ! command -v pvpython >/dev/null 2>&1; then
  echo "pvpython is not installed (scripts/test.sh installs paraview): skipped"
  exit 77
fi
if [ "$render" = 0 ] || [ -n "${DISPLAY:-}" ]; then
  exec pvpython --force-offscreen-rendering "$@"
fi
if ! command -v Xvfb >/dev/null 2>&1; then
  echo "no X display and no Xvfb (scripts/test.sh installs xvfb): skipped"
  exit 77
fi
# A display number no other server holds.
n=$((100 + $$ % 400))
while [ -e "/tmp/.X11-unix/X$n" ] || [ -e "/tmp/.X$n-lock" ]; do n=$((n + 1)); done
Xvfb ":$n" -screen 0 1024x768x24 -nolisten tcp >/dev/null 2>&1 &
xvfb=$!
trap 'kill $xvfb 2>/dev/null; wait $xvfb 2>/dev/null' EXIT
for _ in $(seq 100); do [ -S "/tmp/.X11-unix/X$n" ] && break; sleep 0.1; done
export DISPLAY=":$n"
# A fresh Xvfb on a loaded machine now and then refuses ParaView's first connection ("bad X
# server connection"); that, and only that, is tried again.
for attempt in 1 2 3; do
  out=$(pvpython --force-offscreen-rendering "$@" 2>&1)
  rc=$?
  if [ "$rc" -eq 0 ] || ! grep -q "bad X server connection" <<<"$out"; then break; fi
  echo "attempt $attempt: ParaView could not connect to Xvfb :$n; again"
  sleep 1
done
echo "$out"
exit "$rc"
