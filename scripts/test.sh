#!/usr/bin/env bash
# Installs and builds what the tests need, then runs the whole suite (unit, physics, service,
# ecosystem, browser). Usage: scripts/test.sh [ctest options, e.g. -L unit]
# Beyond scripts/setup.sh (the main job's packages): the `ecosystem` tests open a run in ParaView
# and meshio (about 600 MB, ParaView most of it), the dashboard's test drives headless Chromium,
# the Python client's tests run under pytest, and the `slurm` tests run sphd --executor slurm on
# a one-node Slurm (scripts/slurm-local.sh). Those packages are installed here only.
set -euo pipefail
cd "$(dirname "$0")/.."

TEST_PACKAGES=(
  paraview python3-paraview python3-h5py python3-meshio python3-numpy
  xvfb libgl1-mesa-dri libglx-mesa0
  dpkg-dev file
  chromium chromium-driver python3-selenium python3-pytest
  slurm-wlm munge
)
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
