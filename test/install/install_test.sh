#!/usr/bin/env bash
# The install a rig PC uses (issue 23, item 2), from this build:
#  1. `cmake --install` with prefix /usr into a staging root (DESTDIR): the program, the shipped
#     configuration, the telemetry tools and their LCM types, the systemd unit, /etc/default.
#  2. The installed program finds the installed configuration by itself (`seactl --help` names
#     it), checks the shipped run files there, and runs from a copy of them (0.3 s, simulated
#     clock) writing a telemetry log.
#  3. The tools with a plain python3 (no .venv): decode_log.py reads that log; plot_log.py draws
#     it, or says in one line what to install.
#  4. `systemd-analyze verify` passes on the unit (ExecStart pointed at the staged program),
#     with nothing to say; the unit runs as its own user with the real-time limits set.
#  5. `cpack -G DEB`: the package holds the same files under /usr, names its dependencies
#     (the shared libraries, adduser) and its Python recommendations, creates the user in its
#     postinst, keeps /etc/default/seactl as a conffile; its program runs from the package's
#     files.
# usage: install_test.sh BUILD_DIR WORK      exit 0: every check passed
set -uo pipefail
BUILD=$1 WORK=$2
rm -rf "$WORK"; mkdir -p "$WORK"
failed=0
ok() { echo "  ok   $*"; }
bad() { echo "  FAIL $*"; failed=$((failed + 1)); }
check() { local what=$1; shift; if "$@"; then ok "$what"; else bad "$what"; fi; }

echo "1. cmake --install (prefix /usr, DESTDIR $WORK/root)"
if ! DESTDIR=$WORK/root cmake --install "$BUILD" --prefix /usr >"$WORK/install.log" 2>&1; then
  cat "$WORK/install.log"; echo "FAIL: cmake --install"; exit 1
fi
R=$WORK/root
for f in usr/bin/seactl usr/share/seactl/config/srpar/run_default.yaml \
         usr/share/seactl/config/srpar/run_epos_rig.yaml \
         usr/share/seactl/config/fourbythree/run_epos_rig.yaml usr/share/seactl/config/urdf/srpar.urdf \
         usr/share/seactl/tools/telemetry/decode_log.py usr/share/seactl/tools/telemetry/plot_log.py \
         usr/share/seactl/python/seactl_lcm/__init__.py usr/lib/systemd/system/seactl.service \
         etc/default/seactl usr/share/doc/seactl/safety.md usr/share/doc/seactl/README.md; do
  check "installed: /$f" test -e "$R/$f"
done
check "no telemetry log or build output among the installed configuration" \
  test -z "$(find "$R/usr/share/seactl/config" -name '*.lcmlog' -o -type d -name build)"
check "the program is executable" test -x "$R/usr/bin/seactl"

echo "2. the installed program and its configuration"
SE=$R/usr/bin/seactl
help=$("$SE" --help)
check "seactl --help names the installed configuration ($(grep 'shipped configuration' <<<"$help"))" \
  grep -q "shipped configuration: $R/usr/bin/../share/seactl/config" <<<"$help"
for f in srpar/run_default.yaml srpar/run_epos_rig.yaml fourbythree/run_default.yaml fourbythree/run_epos_rig.yaml; do
  check "check-config on the installed $f" "$SE" check-config --config "$R/usr/share/seactl/config/$f"
done
# A run from a copy, as a lab changes a patient: every path in a run file is relative to it.
cp -r "$R/usr/share/seactl/config" "$WORK/cfg"
PY3=/usr/bin/python3
"$PY3" - "$WORK/cfg/srpar/run_default.yaml" "$WORK/run.lcmlog" <<'PYEOF'
import re, sys
p, log = sys.argv[1:3]
s = open(p).read()
s = re.sub(r"(\n  duration:)\s*[0-9.]+", r"\1 0.3", s, count=1)
s = re.sub(r"(\n  clock:)\s*\w+", r"\1 simulated", s, count=1)
s = re.sub(r'(\n  url:)\s*"?[^"\n]*"?', rf'\1 "file://{log}?mode=w"', s, count=1)
open(p, "w").write(s)
PYEOF
(cd "$WORK" && "$SE" run --config "$WORK/cfg/srpar/run_default.yaml" >"$WORK/run.out" 2>&1)
check "a 0.3 s run from a copy of the installed configuration completes" \
  grep -Eq "^\s*result\s+completed" "$WORK/run.out"
check "it wrote its telemetry log" test -s "$WORK/run.lcmlog"

echo "3. the tools with a plain python3 ($("$PY3" --version 2>&1))"
T=$R/usr/share/seactl/tools/telemetry
if "$PY3" "$T/decode_log.py" "$WORK/run.lcmlog" >"$WORK/decode.out" 2>&1; then
  ok "decode_log.py reads the log ($(head -c 120 "$WORK/decode.out" | tr '\n' ' '))"
else
  bad "decode_log.py: $(tail -3 "$WORK/decode.out")"
fi
if "$PY3" -c "import matplotlib" 2>/dev/null; then
  check "plot_log.py draws it" "$PY3" "$T/plot_log.py" "$WORK/run.lcmlog" --out "$WORK/run.png"
else
  out=$("$PY3" "$T/plot_log.py" "$WORK/run.lcmlog" --out "$WORK/run.png" 2>&1)
  rc=$?
  check "without matplotlib plot_log.py says in one line what to install ($out)" \
    test "$rc" -ne 0 -a "$(wc -l <<<"$out")" -eq 1 -a -n "$(grep 'apt install python3-matplotlib' <<<"$out")"
fi

echo "4. the systemd unit"
U=$R/usr/lib/systemd/system/seactl.service
for line in "User=seactl" "LimitRTPRIO=95" "LimitMEMLOCK=infinity" "CPUAffinity=1" \
            "WorkingDirectory=/var/lib/seactl" "StateDirectory=seactl" "EnvironmentFile=-/etc/default/seactl" \
            'ExecStart=/usr/bin/seactl run --config ${SEACTL_RUN}' "KillSignal=SIGTERM"; do
  check "the unit has $line" grep -qxF "$line" "$U"
done
check "/etc/default/seactl names a rig's run file that is installed" \
  test -f "$R$(sed -n 's/^SEACTL_RUN=//p' "$R/etc/default/seactl")"
if command -v systemd-analyze >/dev/null; then
  mkdir -p "$WORK/unit"
  sed "s|/usr/bin/seactl|$SE|" "$U" >"$WORK/unit/seactl.service"
  out=$(systemd-analyze verify "$WORK/unit/seactl.service" 2>&1)
  rc=$?
  check "systemd-analyze verify passes with nothing to say (exit $rc${out:+: $out})" test "$rc" -eq 0 -a -z "$out"
else
  bad "systemd-analyze not found (tools/setup.sh installs systemd)"
fi

echo "5. the Debian package (cpack -G DEB)"
if ! cpack -G DEB --config "$BUILD/CPackConfig.cmake" -B "$WORK/pkg" >"$WORK/cpack.log" 2>&1; then
  tail -20 "$WORK/cpack.log"; echo "FAIL: cpack"; exit 1
fi
DEB=$(ls "$WORK"/pkg/seactl_*.deb 2>/dev/null | head -1)
check "cpack wrote a package ($(basename "${DEB:-none}"))" test -f "$DEB"
info=$(dpkg-deb -I "$DEB")
depends=$(sed -n 's/^ Depends: //p' <<<"$info")
for d in adduser liblcm1 libyaml-cpp liburdfdom-model libstdc++6; do
  check "Depends names $d ($depends)" grep -q "$d" <<<"$depends"
done
check "Recommends python3-matplotlib" grep -q "Recommends: .*python3-matplotlib" <<<"$info"
contents=$(dpkg-deb -c "$DEB")
for f in ./usr/bin/seactl ./usr/lib/systemd/system/seactl.service ./etc/default/seactl \
         ./usr/share/seactl/config/srpar/run_epos_rig.yaml ./usr/share/seactl/tools/telemetry/plot_log.py \
         ./usr/share/seactl/python/seactl_lcm/__init__.py; do
  check "the package holds $f" grep -q " $f\$" <<<"$contents"
done
mkdir -p "$WORK/deb"
dpkg-deb -e "$DEB" "$WORK/deb/DEBIAN"
check "its conffiles keep /etc/default/seactl" grep -qx "/etc/default/seactl" "$WORK/deb/DEBIAN/conffiles"
check "its postinst creates the user seactl" grep -q "adduser --system --group" "$WORK/deb/DEBIAN/postinst"
check "its postinst is a valid shell script" sh -n "$WORK/deb/DEBIAN/postinst"
dpkg-deb -x "$DEB" "$WORK/deb"
check "the package's program checks the package's rig file" \
  "$WORK/deb/usr/bin/seactl" check-config --config "$WORK/deb/usr/share/seactl/config/srpar/run_epos_rig.yaml"

if ((failed)); then echo "FAILED: $failed checks"; exit 1; fi
echo "PASS"
