#!/usr/bin/env bash
# seactl identify --out on the shipped SRPAR rig (2 periods: a shorter run than the default):
# the file is read back by PyYAML (not our parser), its figures are where the shipped platform
# puts them, and tools/identify/plot_identification.py draws it to a PNG of plausible size.
# usage: identify_plot.sh SEACTL REPO
set -u
seactl=$(realpath "$1")
repo=$(realpath "$2")
python=$repo/.venv/bin/python
[[ -x $python ]] || { echo "FAIL: $python missing: run tools/setup.sh"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$seactl" identify --config "$repo/config/srpar/run_default.yaml" --periods 2 --out "$work/id.yaml" \
  > "$work/out.txt" || { echo "FAIL: identify"; cat "$work/out.txt"; exit 1; }
"$python" - "$work/id.yaml" <<'PY' || exit 1
import sys, yaml
d = yaml.safe_load(open(sys.argv[1]))
assert d["kind"] == "seactl_identification" and d["rig"] == "srpar", d.get("kind")
ks = d["motor_load"]["spring_stiffness"]
assert abs(ks["value"] - 320000) < 0.05 * 320000, ks
assert d["drive"]["drive_delay_samples"] == 2 and d["drive"]["transport_samples"] == 1, d["drive"]
assert d["small_signal"]["peak_current"] < 0.5 * 25.0, d["small_signal"]
lines = d["velocity_response"]
assert len(lines) >= 40 and all(len(r) == 6 for r in lines), len(lines)
assert lines[0][0] < 1.5 and lines[-1][0] > 150, (lines[0][0], lines[-1][0])
print(f"ok: K_s {ks['value']:.0f} +- {ks['ci95']:.0f} N/m, {len(lines)} lines, "
      f"bandwidth {d['drive']['bandwidth']['value']:.1f} Hz")
PY
env -u PYTHONPATH "$python" "$repo/tools/identify/plot_identification.py" "$work/id.yaml" \
  --out "$work/id.png" || { echo "FAIL: plot"; exit 1; }
size=$(stat -c %s "$work/id.png")
head -c 8 "$work/id.png" | od -An -tx1 | grep -q "89 50 4e 47 0d 0a 1a 0a" || { echo "FAIL: not a PNG"; exit 1; }
[[ $size -gt 20000 ]] || { echo "FAIL: PNG of $size bytes"; exit 1; }
echo "identify_plot: PASS ($size bytes)"
