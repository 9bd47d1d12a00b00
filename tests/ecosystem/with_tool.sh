#!/usr/bin/env bash
# with_tool.sh PROGRAM ARGS...: runs PROGRAM, or exits 77 (the test is skipped) when it is not
# installed. The scripts themselves exit 77 when a Python module they need is missing.
if ! command -v "$1" >/dev/null 2>&1; then
  echo "$1 is not installed (scripts/test.sh installs it): skipped"
  exit 77
fi
exec "$@"
