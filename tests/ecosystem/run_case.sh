#!/usr/bin/env bash
# run_case.sh SPH_RUN ROOT DIR: a short Taylor–Green run into DIR, three snapshots (t = 0, 0.1,
# 0.2), for the readers to open.
set -euo pipefail
rm -rf "$3"
"$1" "$2/cases/taylor_green.json" --out "$3" --set dx=0.05 --set end_time=0.2 \
  --set output.snapshot_every=0.1 --threads 2
ls "$3/snapshots"
