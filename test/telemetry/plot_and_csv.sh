#!/usr/bin/env bash
# The telemetry tools on an experiment's own log: `seactl experiment impedance` writes
# build/experiment_impedance.lcmlog (in its working directory); export_csv.py turns it into one
# CSV row per cycle, which must be every cycle the run reports (the simulated clock's telemetry
# is lossless) in order; plot_log.py draws it to a PNG, which must be a PNG of plausible size.
# Both find the generated LCM types of the build by themselves (no PYTHONPATH).
# usage: plot_and_csv.sh SEACTL REPO
set -u
seactl=$(realpath "$1")
repo=$(realpath "$2")
python=$repo/.venv/bin/python
[[ -x $python ]] || { echo "FAIL: $python missing: run tools/setup.sh"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
json=$("$seactl" experiment impedance --controller rrdmjls --bv 5 --json) || { echo "FAIL: experiment"; exit 1; }
cycles=$(python3 -c 'import json,sys; print(json.loads(sys.argv[1])["run"]["cycles"])' "$json")
log=build/experiment_impedance.lcmlog
[[ -s $log ]] || { echo "FAIL: no log $log"; exit 1; }
env -u PYTHONPATH "$python" "$repo/tools/telemetry/export_csv.py" "$log" --out s.csv || exit 1
rows=$(($(wc -l < s.csv) - 1))
[[ $rows -eq $cycles ]] || { echo "FAIL: $rows CSV rows, the run had $cycles cycles"; exit 1; }
python3 - s.csv <<'PY' || exit 1
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
cycles = [int(r["cycle"]) for r in rows]
assert cycles == list(range(len(rows))), "cycles not 0..N-1 in order"
assert all(r["motor_current_A"] != "" for r in rows)
assert "force_reference_N" in rows[0] and "spring_force_N" in rows[0], list(rows[0])
assert "wall_torque_Nm" in rows[0], list(rows[0])
assert abs(float(rows[0]["t_s"])) < 1e-9 and abs(float(rows[1000]["t_s"]) - 1.0) < 1e-6
# The end of the run is the compliant stop (docs/safety.md): running (1), then releasing (4)
# for at least its 0.5 s ramp, then the quick stop from rest (2 or 3), in that order.
states = [int(r["supervisor_state"]) for r in rows]
runs = []
for s in states:
    if not runs or runs[-1][0] != s:
        runs.append([s, 0])
    runs[-1][1] += 1
order = [s for s, _ in runs]
assert order[:2] == [1, 4] and set(order[2:]) <= {2, 3} and len(order) >= 3, f"states {runs}"
assert runs[1][1] >= 500, f"released for {runs[1][1]} cycles, the ramp is 500"
print("csv ok:", len(rows), "rows, cycles in order; supervisor states", runs)
PY
env -u PYTHONPATH "$python" "$repo/tools/telemetry/plot_log.py" "$log" --out p.png || exit 1
# The PNG decodes, at the figure's size (10 x 9 in at 110 dpi), with more than a few colours
# (four panels of lines and text; a blank or one-colour image would mean nothing was drawn).
"$python" - p.png <<'PY' || exit 1
import sys
from PIL import Image
im = Image.open(sys.argv[1])
im.load()
assert im.size == (1100, 1210), f"size {im.size}, expected (1100, 1210)"
colours = im.convert("RGB").getcolors(maxcolors=1 << 22)
assert colours and len(colours) > 16, f"{len(colours or [])} colours"
print(f"png ok: {im.size[0]} x {im.size[1]}, {len(colours)} colours")
PY
echo "ok: $rows samples exported, PNG decoded"
