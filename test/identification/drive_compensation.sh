#!/usr/bin/env bash
# A rig whose EPOS velocity loop is tuned 0.3 times the modelled gains (21 Hz against 117 Hz),
# as a lab runs it: seactl identify, seactl design rrdmjls --identified (which compensates the
# drive to the design file's drive_compensation target), then the run and verify with that
# table. The table carries the compensation under its digest: a hand edit of it is refused.
# usage: drive_compensation.sh SEACTL REPO
source "$(dirname "$0")/srpar_run.sh" "$@"

sed -e "s#velocity_kp: 0.344#velocity_kp: 0.1032#" -e "s#velocity_ki: 32.4#velocity_ki: 9.72#" \
    -e "s#file: ../urdf/srpar.urdf#file: $repo/config/urdf/srpar.urdf#" \
    "$cfg/platform.yaml" > "$work/plant.yaml"
grep -q "velocity_kp: 0.1032" "$work/plant.yaml" || fail "plant file"
# The run on that plant. $1: the identification line (or nothing), $2: the gain table.
run() { make_run "$1" "$cfg/patients/table1_subject.yaml" "$2" "\n  platform: $work/plant.yaml"; }
run "" "$cfg/gains_rrdmjls_rig.yaml" > "$work/run_shipped.yaml"
run "\nidentification: $work/id.yaml" "$work/gains.yaml" > "$work/run_id.yaml"
run "\nidentification: $work/id.yaml" "$work/edited.yaml" > "$work/run_edited.yaml"

"$seactl" identify --config "$work/run_shipped.yaml" --out "$work/id.yaml" > "$work/identify.txt" \
  || { cat "$work/identify.txt"; fail "identify"; }
"$seactl" design rrdmjls --config "$cfg/design_rrdmjls_rig.yaml" --identified "$work/id.yaml" \
  --out "$work/gains.yaml" > "$work/design.txt" || { cat "$work/design.txt"; fail "design"; }
grep -q "drive compensated: its lag delays a slow command by 6\.[0-9]* samples more" \
  "$work/design.txt" || { cat "$work/design.txt"; fail "the design does not say it compensates"; }
grep -q "^drive_compensation:" "$work/gains.yaml" || fail "the table has no drive_compensation"
grep -q "^  target: {gain: 1, natural_frequency: 115.5, damping: 0.69999" "$work/gains.yaml" \
  || { grep -A2 "^drive_compensation" "$work/gains.yaml"; fail "the table's target"; }

"$seactl" run --config "$work/run_id.yaml" --json > "$work/run.json" || fail "run"
python3 - "$work/run.json" <<'PY' || fail "the compensated run misses the default run's goals"
import json, sys
d = json.load(open(sys.argv[1]))
m, g = d["measured"], d["ground_truth"]
print(f"tracking {m['force_tracking_rms_error_n']:.3f} N, current {m['rms_drive_current_a']:.3f} / "
      f"{m['max_abs_drive_current_a']:.2f} A, at the limit {g['current_limited_cycles']} cycles, "
      f"command limited {m['command_limited_cycles']}, I2t {g['max_i2t_load']:.4f}")
assert d["completed"], d["stop_reason"]
assert m["force_tracking_rms_error_n"] <= 1.5
assert m["rms_drive_current_a"] < 5.77
assert g["current_limited_cycles"] == 0 and m["command_limited_cycles"] == 0
PY
"$seactl" verify --config "$work/run_id.yaml" > "$work/verify.txt" 2>&1 \
  || { cat "$work/verify.txt"; fail "verify fails the compensated design"; }
grep -q "^PASS" "$work/verify.txt" || { cat "$work/verify.txt"; fail "verify"; }

# The compensation edited by hand (the measured drive's damping): the digest refuses it.
sed -E "s#^(  measured: \{gain: [0-9.e+-]+, natural_frequency: [0-9.e+-]+, damping: )[0-9.e+-]+#\\11.2#" \
  "$work/gains.yaml" > "$work/edited.yaml"
cmp -s "$work/gains.yaml" "$work/edited.yaml" && fail "the edit did not change the table"
"$seactl" check-config --config "$work/run_edited.yaml" > "$work/e1.txt" 2>&1
[[ $? -eq 2 ]] && grep -q "content_hash" "$work/e1.txt" \
  || { cat "$work/e1.txt"; fail "an edited compensation was not refused"; }

echo "drive_compensation: PASS"
