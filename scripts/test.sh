#!/usr/bin/env bash
# Installs and builds what the tests need (and the browser the dashboard test drives), then runs the whole suite (unit, physics, service).
# Usage: scripts/test.sh [ctest options, e.g. -L unit]
set -euo pipefail
cd "$(dirname "$0")/.."

# What only the tests need: a headless browser for the dashboard's test, pytest for the Python
# client's (Debian packages; scripts/setup.sh for the main job does not install them).
TEST_PACKAGES=(chromium chromium-driver python3-selenium python3-pytest)
missing=()
for p in "${TEST_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  echo "test: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get install -y --no-install-recommends "${missing[@]}" ||
    { $SUDO apt-get update && $SUDO apt-get install -y --no-install-recommends "${missing[@]}"; }
fi

scripts/setup.sh build
ctest --test-dir build --output-on-failure --timeout 900 "$@"
