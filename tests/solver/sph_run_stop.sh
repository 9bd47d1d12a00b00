#!/usr/bin/env bash
# sph_run_stop.sh SPH_RUN ROOT DIR: SIGTERM stops a run cleanly (exit 3, a checkpoint, a partial
# summary with "finished": false), and --restart from that checkpoint finishes it (exit 0).
set -euo pipefail
run=$1 root=$2 out=$3
rm -rf "$out"
"$run" "$root/cases/taylor_green.json" --out "$out" --set dx=0.05 --set end_time=1000 \
  --threads 1 >"$out.log" 2>&1 &
pid=$!
# Wait for a few output rows (header, t = 0, and later ones).
for _ in $(seq 1 600); do
  [ -f "$out/diagnostics.csv" ] && [ "$(wc -l <"$out/diagnostics.csv")" -ge 4 ] && break
  sleep 0.1
done
kill -TERM "$pid"
rc=0
wait "$pid" || rc=$?
[ "$rc" -eq 3 ] || { echo "exit status $rc after SIGTERM, not 3"; cat "$out.log"; exit 1; }
[ -f "$out/checkpoint.h5" ] || { echo "no checkpoint after SIGTERM"; exit 1; }
python3 - "$out/summary.json" false <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["finished"] is (sys.argv[2] == "true"), s["finished"]
assert s["steps"] > 0 and 0 < s["t"], (s["steps"], s["t"])
print("stopped at t =", s["t"], "after", s["steps"], "steps")
PY
t_stop=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['t'])" "$out/summary.json")
end=$(python3 -c "print(float('$t_stop') + 0.2)")
"$run" --restart "$out/checkpoint.h5" --out "$out" --set end_time="$end" --threads 1 >>"$out.log" 2>&1 ||
  { echo "the restart failed"; tail -n 5 "$out.log"; exit 1; }
python3 - "$out/summary.json" true <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["finished"] is True, s
assert abs(s["t"] - s["end_time"]) < 1e-9, (s["t"], s["end_time"])
print("finished at t =", s["t"])
PY
