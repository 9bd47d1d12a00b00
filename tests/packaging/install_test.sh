#!/usr/bin/env bash
# install_test.sh BUILD_DIR SCRATCH: what users install works where it is installed.
#   1. `cmake --install` into a prefix: the three programs, the cases, the docs, the units; the
#      installed sph-run runs a small shipped case from the installed cases folder.
#   2. The .deb (cpack -G DEB), unpacked into a scratch root with dpkg -x: the same files under
#      /usr, the systemd system unit with its own user and /var/lib/sph, the maintainer scripts;
#      its sph-run runs too.
set -euo pipefail
build=$1 scratch=$2
rm -rf "$scratch" && mkdir -p "$scratch"
fail() { echo "FAIL: $*"; exit 1; }

run_installed() {  # PREFIX: sph-run --version, then a short Taylor–Green run
  local prefix=$1 out=$scratch/run-$(basename "$1")
  [[ $("$prefix/bin/sph-run" --version) =~ ^sph-run\ [0-9.]+$ ]] || fail "$prefix/bin/sph-run --version"
  "$prefix/bin/sphd" --version >/dev/null || fail "sphd --version"
  "$prefix/bin/sphctl" --version >/dev/null || fail "sphctl --version"
  "$prefix/bin/sph-run" "$prefix/share/sph/cases/taylor_green.json" --out "$out" \
    --set dx=0.05 --set end_time=0.05 --threads 1 >"$out.log" 2>&1 || { cat "$out.log"; fail "installed sph-run"; }
  [ -s "$out/summary.json" ] || fail "the installed sph-run wrote no summary.json"
  [ -f "$out/snapshots/snapshots.xmf" ] || fail "the installed sph-run wrote no snapshots.xmf"
  echo "ok   $prefix/bin/sph-run ran $prefix/share/sph/cases/taylor_green.json"
  # Errors a user can act on: why a file cannot be read, the key a typo meant.
  local err rc=0
  err=$("$prefix/bin/sph-run" "$scratch/missing.json" --out "$out-x" 2>&1) && fail "a missing case ran"
  grep -q "missing.json: cannot read it: No such file or directory" <<<"$err" || fail "sph-run: $err"
  err=$("$prefix/bin/sph-run" "$prefix/share/sph/cases/taylor_green.json" --out "$out-x" \
    --set end_tmie=1 2>&1) || rc=$?
  [ "$rc" = 2 ] || fail "sph-run with a mistyped key exited $rc"
  grep -q '/end_tmie: unknown key (did you mean "end_time"?)' <<<"$err" || fail "sph-run: $err"
}

# 1. cmake --install
prefix=$scratch/prefix
cmake --install "$build" --prefix "$prefix" >"$scratch/install.log"
for f in bin/sphd bin/sphctl bin/sph-run share/sph/cases/taylor_green.json \
  share/sph/cases/suites/quick.json share/sph/sphd.conf share/doc/sph/README.md \
  share/doc/sph/LICENSE share/doc/sph/protocol.md lib/systemd/system/sphd.service; do
  [ -e "$prefix/$f" ] || fail "cmake --install put no $f into the prefix"
done
run_installed "$prefix"
# sphd reads its installed config file (every option at its default).
"$prefix/bin/sphd" --config "$prefix/share/sph/sphd.conf" --help >/dev/null ||
  fail "sphd does not accept its installed config file"

# 2. the .deb
command -v dpkg-deb >/dev/null || { echo "dpkg-deb is not installed: skipped"; exit 77; }
(cd "$scratch" && cpack --config "$build/CPackConfig.cmake" -G DEB -B "$scratch/deb" >"$scratch/cpack.log" 2>&1) ||
  { tail -n 20 "$scratch/cpack.log"; fail "cpack -G DEB"; }
deb=$(ls "$scratch"/deb/*.deb | head -n 1)
[ -n "$deb" ] || fail "cpack made no .deb"
info=$(dpkg-deb -I "$deb")  # not piped into grep -q: with pipefail its early exit would fail it
grep -q "Depends:.*libhdf5" <<<"$info" || fail "$deb does not depend on the HDF5 library"
root=$scratch/root
dpkg-deb -x "$deb" "$root"
for f in usr/bin/sphd usr/bin/sphctl usr/bin/sph-run usr/lib/systemd/system/sphd.service \
  usr/share/sph/cases/taylor_green.json usr/share/sph/sphd.conf usr/share/doc/sph/README.md; do
  [ -e "$root/$f" ] || fail "$deb has no /$f"
done
unit=$root/usr/lib/systemd/system/sphd.service
for k in "User=sph" "StateDirectory=sph" "ExecStart=/usr/bin/sphd --config /etc/sph/sphd.conf --data /var/lib/sph" \
  "NoNewPrivileges=yes" "ProtectSystem=strict" "WantedBy=multi-user.target"; do
  grep -qx "$k" "$unit" || fail "the unit lacks $k"
done
dpkg-deb -e "$deb" "$scratch/control"
grep -q "adduser --system" "$scratch/control/postinst" || fail "postinst creates no system user"
grep -q "/etc/sph/sphd.conf" "$scratch/control/postinst" || fail "postinst installs no /etc/sph/sphd.conf"
run_installed "$root/usr"
echo "ok   $(basename "$deb")"
