#!/usr/bin/env bash
# The commissioning path of issue 21, item 2, as a lab runs it, on a simulated rig whose spring
# is 1.4 times what its platform file says (sim.platform): seactl identify, then
# seactl design rrdmjls --identified, then the run naming its identification. The shipped
# files read the spring's force 1.4 times too low; the identified rig's run reads it right.
# The runtime refuses a table and an identification that do not belong together, either way,
# and an identification edited after the design.
# usage: design_from_identification.sh SEACTL REPO
source "$(dirname "$0")/srpar_run.sh" "$@"

# The plant: the shipped platform with K_s x1.4 (its URDF by absolute path).
sed -e "s#stiffness: 320000.0#stiffness: 448000.0#" \
    -e "s#file: ../urdf/srpar.urdf#file: $repo/config/urdf/srpar.urdf#" \
    "$cfg/platform.yaml" > "$work/plant.yaml"
grep -q "stiffness: 448000.0" "$work/plant.yaml" || fail "plant file"
# The run on that plant. $1: the identification line (or nothing), $2: the gain table.
run() { make_run "$1" "$cfg/patients/table1_subject.yaml" "$2" "\n  platform: $work/plant.yaml"; }
shipped=$cfg/gains_rrdmjls_rig.yaml
run "" "$shipped" > "$work/run_shipped.yaml"
run "\nidentification: $work/id.yaml" "$shipped" > "$work/run_id_shipped.yaml"
run "\nidentification: $work/id.yaml" "$work/gains.yaml" > "$work/run_id.yaml"
run "" "$work/gains.yaml" > "$work/run_no_id.yaml"
grep -q "clock: simulated" "$work/run_id.yaml" && grep -q "^identification: " "$work/run_id.yaml" \
  || fail "run file"

# A figure of a run's --json: section and key.
figure() {
  python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(d[sys.argv[2]][sys.argv[3]])" "$@"
}

"$seactl" identify --config "$work/run_shipped.yaml" --out "$work/id.yaml" > "$work/identify.txt" \
  || { cat "$work/identify.txt"; fail "identify"; }
grep "motor load" "$work/identify.txt"

"$seactl" run --config "$work/run_shipped.yaml" --json > "$work/shipped.json" || fail "shipped run"
shipped_err=$(figure "$work/shipped.json" ground_truth force_estimate_rms_error)
echo "shipped files on the x1.4 spring: force estimate RMS error $shipped_err N"
python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) > 10 else 1)" "$shipped_err" \
  || fail "the shipped files should misread a spring 1.4 times stiffer (got $shipped_err N)"

# An identification with a table designed without it: refused, saying what to do.
"$seactl" check-config --config "$work/run_id_shipped.yaml" > "$work/e1.txt" 2>&1
[[ $? -eq 2 ]] && grep -q "designed without an identification" "$work/e1.txt" \
  || { cat "$work/e1.txt"; fail "a table without the run's identification was not refused"; }

"$seactl" design rrdmjls --config "$cfg/design_rrdmjls_rig.yaml" --identified "$work/id.yaml" \
  --out "$work/gains.yaml" > "$work/design.txt" || { cat "$work/design.txt"; fail "design"; }
grep -A4 "from the identification" "$work/design.txt"
grep -q "^identification: {file: \"id.yaml\"" "$work/gains.yaml" || fail "the table names no identification"

"$seactl" run --config "$work/run_id.yaml" --json > "$work/id.json" || fail "identified run"
id_err=$(figure "$work/id.json" ground_truth force_estimate_rms_error)
track=$(figure "$work/id.json" measured force_tracking_rms_error_n)
done_=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['completed'])" "$work/id.json")
echo "identified rig: force estimate RMS error $id_err N, tracking $track N, completed $done_"
[[ $done_ == True ]] || fail "the identified run did not complete"
# The shipped rig's estimate error is 0.49 N (the potentiometer's noise): within 2x of it.
python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) < 1.0 else 1)" "$id_err" \
  || fail "force estimate RMS error $id_err N on the identified rig (expected < 1 N)"
python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) < 1.5 else 1)" "$track" \
  || fail "force tracking $track N on the identified rig (the default run's goal: 1.5 N)"

# check-config --print says which K_s the run uses, and that the platform file's is not.
"$seactl" check-config --config "$work/run_id.yaml" --print > "$work/print.txt" || fail "check-config"
grep -E "spring.stiffness +320000 N/m  \(not used: the identification .*id.yaml measured 4[0-9]{5} N/m\)" \
  "$work/print.txt" || { grep spring "$work/print.txt"; fail "--print shows the platform's K_s as used"; }

# The table designed from the identification, in a run that names none: refused.
"$seactl" check-config --config "$work/run_no_id.yaml" > "$work/e2.txt" 2>&1
[[ $? -eq 2 ]] && grep -q "designed from the identification id.yaml" "$work/e2.txt" \
  || { cat "$work/e2.txt"; fail "a table designed from an identification ran without it"; }

# The identification edited after the design (its K_s's last digit): refused.
sed -i -E "s#(spring_stiffness: \{value: [0-9]+)[0-9]#\19#" "$work/id.yaml"
"$seactl" check-config --config "$work/run_id.yaml" > "$work/e3.txt" 2>&1
[[ $? -eq 2 ]] && grep -q "designed from the identification id.yaml" "$work/e3.txt" \
  || { cat "$work/e3.txt"; fail "an identification edited after the design was not refused"; }

echo "design_from_identification: PASS"
