#!/usr/bin/env bash
# A new patient as a lab commissions one (issue 21: "a new patient is one command that writes
# what the run needs"), on the simulated rig with a person whose ankle is half as stiff as the
# run's patient file says (sim.patient): seactl identify patient writes the patient's file,
# seactl design rrdmjls --patient designs for it, and the run names both. The runtime refuses
# the table for another patient, and the file identify patient wrote may be replaced by it
# again, where another file may not.
# usage: identify_patient.sh SEACTL REPO
source "$(dirname "$0")/srpar_run.sh" "$@"

# The run with the simulated person half as stiff. $1: the patient file, $2: the gain table.
run() { make_run "" "$1" "$2" "\n  patient: $cfg/simulated/table1_subject_half_stiffness.yaml"; }
file_patient=$cfg/patients/table1_subject.yaml
run "$file_patient" "$cfg/gains_rrdmjls_rig.yaml" > "$work/run_shipped.yaml"
run "$work/patient.yaml" "$work/gains.yaml" > "$work/run_patient.yaml"
run "$file_patient" "$work/gains.yaml" > "$work/run_wrong_patient.yaml"
grep -q "^  patient: .*half_stiffness" "$work/run_patient.yaml" || fail "run file"

"$seactl" identify patient --config "$work/run_shipped.yaml" --out "$work/patient.yaml" --json \
  > "$work/patient.json" || { cat "$work/patient.json"; fail "identify patient"; }
python3 - "$work/patient.json" <<'PY' || fail "the measured ankle"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["ok"], d
for mode, truth in (("resistive", 100.0), ("passive", 10.0)):
    k = d["modes"][mode]["stiffness_n_m_rad"]
    print(f"{mode}: K_h {k['value']:.3f} +- {k['ci95']:.3f} N m/rad (the simulated person: {truth})")
    assert abs(k["value"] - truth) <= k["ci95"] and k["ci95"] < 0.05 * truth, k
    assert d["modes"][mode]["file"]["stiffness_n_m_rad"] == 2 * truth
PY
# The file it wrote is the run's patient file: check-config reads it (with the shipped gains:
# refused, they are for the patient file's modes, and the message says what to do).
run "$work/patient.yaml" "$cfg/gains_rrdmjls_rig.yaml" > "$work/run_patient_shipped.yaml"
"$seactl" check-config --config "$work/run_patient_shipped.yaml" > "$work/e0.txt" 2>&1
[[ $? -eq 2 ]] && grep -q -- "--patient PATIENT.yaml" "$work/e0.txt" \
  || { cat "$work/e0.txt"; fail "the shipped gains on the measured patient were not refused"; }

"$seactl" design rrdmjls --config "$cfg/design_rrdmjls_rig.yaml" --patient "$work/patient.yaml" \
  --out "$work/gains.yaml" > "$work/design.txt" || { cat "$work/design.txt"; fail "design"; }
grep "for the patient" "$work/design.txt" || fail "the design does not say its patient"
grep -q '^patient: {file: "patient.yaml", name: "table1_subject"}' "$work/gains.yaml" \
  || fail "the table names no patient"
"$seactl" check-config --config "$work/run_patient.yaml" > "$work/c1.txt" 2>&1 \
  || { cat "$work/c1.txt"; fail "the run with the measured patient and its gains"; }
# The table for the measured patient with the run's old patient file: refused.
"$seactl" check-config --config "$work/run_wrong_patient.yaml" > "$work/e1.txt" 2>&1
[[ $? -eq 2 ]] && grep -q "designed for the patient file patient.yaml" "$work/e1.txt" \
  || { cat "$work/e1.txt"; fail "the table for another patient was not refused"; }

"$seactl" verify --config "$work/run_patient.yaml" --json > "$work/verify.json" \
  || { cat "$work/verify.json"; fail "verify on the measured patient's design"; }
"$seactl" run --config "$work/run_patient.yaml" --json > "$work/run.json" || fail "the run"
python3 -c "
import json,sys; d=json.load(open(sys.argv[1])); m=d['measured']
print('run: tracking %.3f N, %.3f A rms' % (m['force_tracking_rms_error_n'], m['rms_drive_current_a']))
sys.exit(0 if d['completed'] and m['force_tracking_rms_error_n'] <= 1.5 else 1)" "$work/run.json" \
  || fail "the run on the measured patient's design"

# --out: the patient file identify patient wrote may be written again; the run's own patient
# file (an input: the same file) and another existing file may not.
"$seactl" identify patient --config "$work/run_patient.yaml" --out "$work/patient.yaml" \
  > "$work/e3.txt" 2>&1
[[ $? -eq 2 ]] && grep -q "an input of this command" "$work/e3.txt" \
  || { cat "$work/e3.txt"; fail "the run's own patient file was not refused as --out"; }
"$seactl" identify patient --config "$work/run_shipped.yaml" --out "$work/patient.yaml" \
  > "$work/again.txt" 2>&1 || { cat "$work/again.txt"; fail "writing its own file again"; }
cp "$cfg/patients/second_subject.yaml" "$work/other.yaml"
"$seactl" identify patient --config "$work/run_shipped.yaml" --out "$work/other.yaml" \
  > "$work/e2.txt" 2>&1
[[ $? -eq 2 ]] && grep -q "is not a patient file written by" "$work/e2.txt" \
  && cmp -s "$work/other.yaml" "$cfg/patients/second_subject.yaml" \
  || { cat "$work/e2.txt"; fail "a hand-written patient file was overwritten"; }
# --name: a new person's name in the file (their prescription names it); a name that is no
# plain word is refused before the run.
"$seactl" identify patient --config "$work/run_shipped.yaml" --name new_subject \
  --out "$work/new.yaml" > /dev/null || fail "identify patient --name"
grep -q "^name: new_subject$" "$work/new.yaml" || fail "the file does not carry --name"
"$seactl" identify patient --config "$work/run_shipped.yaml" --name "a b" > "$work/e4.txt" 2>&1
[[ $? -eq 2 ]] && grep -q "expected a patient name" "$work/e4.txt" \
  || { cat "$work/e4.txt"; fail "a bad --name was not refused"; }
echo "identify_patient: PASS"
