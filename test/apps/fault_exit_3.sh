#!/usr/bin/env bash
# A fault during a run ends it in the safe stop and exit code 3, with the reason. The open-loop
# SRPAR run with a fixed (locked) ankle and a held 20 rad/s velocity command winds the spring up
# at 4 mm/s: within a second the motor's current, pushing against the wound spring, passes its
# rating over the RMS watchdog's window (0.8 s: "motor current RMS above its limit"), or the spring
# force passes the prescription's interaction torque (20 N m / J = 667 N, at 0.5 s) before the
# URDF's limit (effort / J); either way the supervisor stops the drive.
set -u
seactl=$(realpath "$1")
config_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r "$config_dir" "$work/config"
run="$work/config/srpar/run_open_loop.yaml"
python3 - "$run" <<'PY'
import sys
p = sys.argv[1]
s = open(p).read()
s = s.replace("    modes: [passive]", "    modes: [fixed]")
s = s.replace("""  command:            # motor velocity [rad/s]: +-3.8 mm of nut travel, about +-0.12 rad of ankle
    type: sine
    amplitude: 60.0
    frequency: 0.5
    phase: 1.5707963  # a cosine, so the nut swings about its start position""",
"""  command:
    type: constant
    value: 20.0""")
open(p, "w").write(s)
PY
grep -q "value: 20.0" "$run" || { echo "could not edit $run"; exit 1; }
out=$("$seactl" run --config "$run" --json 2>&1)
rc=$?
echo "$out" | tail -c 600
[[ $rc -eq 3 ]] || { echo "FAIL: exit code $rc, expected 3"; exit 1; }
echo "$out" | grep -q '"outcome":"fault"' || { echo "FAIL: not reported as a fault"; exit 1; }
echo "$out" | grep -Eq '"stop_reason":"safe stop at cycle [0-9]+ \([a-z ]+\): (interaction torque above the prescribed maximum|spring force above its limit|sensor at its rail|motor current RMS above its limit)' ||
  { echo "FAIL: the reason is not named"; exit 1; }
echo "ok: exit 3, safe stop named"
