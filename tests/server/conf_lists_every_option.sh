#!/usr/bin/env bash
# conf_lists_every_option.sh SPHD CONF: the shipped configuration names every option of
# `sphd --help` (set, or commented out), and sphd reads it as it is.
set -euo pipefail
sphd=$1 conf=$2
missing=()
for opt in $("$sphd" --help | grep -oE '^  --[a-z][a-z-]*' | sed 's/^  --//'); do
  case "$opt" in help | version | config) continue ;; esac
  grep -qE "^(# )?$opt = " "$conf" || missing+=("$opt")
done
[ ${#missing[@]} -eq 0 ] || { echo "$conf lacks: ${missing[*]}"; exit 1; }
"$sphd" --config "$conf" --help >/dev/null || { echo "sphd cannot read $conf"; exit 1; }
echo "every option is in $conf"
