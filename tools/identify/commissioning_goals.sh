#!/usr/bin/env bash
# Issue 21's goal, as a lab would run it, on the simulated rig: for each plant the shipped
# design has never seen (set in a run file: the drive's velocity loop x0.3 and x3, one and two
# more samples of delay, K_s x1.4, a patient with half Table 1's stiffness), and the shipped
# plant itself:
#   1. seactl verify with the shipped gains (it should flag the plants that are off),
#   2. seactl identify, then seactl design rrdmjls --identified,
#   2b. the new patient (half_stiffness_patient): seactl identify patient under that design,
#      then seactl design rrdmjls --identified --patient, and the run names the measured
#      patient file,
#   3. seactl run (the default run's goals) and seactl verify with the identified design,
#   4. seactl experiment force-steps in each mode with the identified design.
# Writes every file into OUTDIR (kept) and prints the goal table (commissioning_goals.py);
# --check fails on a goal that is met today and is missed (the ctest identify.commissioning_goals).
# usage: tools/identify/commissioning_goals.sh SEACTL OUTDIR [--check] [CASE...]
set -u
seactl=$(realpath "$1")
out=$(realpath -m "$2")
shift 2
check=""
[[ ${1:-} == --check ]] && { check=--check; shift; }
repo=$(realpath "$(dirname "$0")/../..")
cfg=$repo/config/srpar
mkdir -p "$out"
cases=("$@")
[[ ${#cases[@]} -eq 0 ]] && cases=(shipped delay_plus_1 delay_plus_2 ks_x1.4 vel_loop_x0.3 \
  vel_loop_x3 half_stiffness_patient)

# The plant's platform: the shipped one, with sed expressions applied (its URDF by absolute path).
plant() {
  sed -e "s#file: ../urdf/srpar.urdf#file: $repo/config/urdf/srpar.urdf#" "$@" \
    "$cfg/platform.yaml"
}
# A run: run_default on the simulated clock, no telemetry, files by absolute path.
# $1: plant platform file, $2: command delay, $3: simulated patient line (or ""),
# $4: identification line (or ""), $5: gain table, $6: patient file (default: Table 1's).
make_run() {
  sed -e "s#^platform: platform.yaml#platform: $cfg/platform.yaml$4#" \
      -e "s#^patient: patients/table1_subject.yaml#patient: ${6:-$cfg/patients/table1_subject.yaml}#" \
      -e "s#^prescription: prescriptions/#prescription: $cfg/prescriptions/#" \
      -e "s#simulated_patient: simulated/#simulated_patient: $cfg/simulated/#" \
      -e "s#design: design_rrdmjls_rig.yaml#design: $cfg/design_rrdmjls_rig.yaml#" \
      -e "s#gains: gains_rrdmjls_rig.yaml#gains: $5#" \
      -e "s#clock: realtime #clock: simulated#" \
      -e "s#^  enabled: true#  enabled: false#" \
      -e "s#^  command_delay: 1 #  command_delay: $2 #" \
      -e "s#^  seed: 1#  seed: 1\n  platform: $1$3#" \
      "$cfg/run_default.yaml"
}

for c in "${cases[@]}"; do
  d=$out/$c
  mkdir -p "$d"
  delay=1
  patient=""
  case $c in
    shipped) plant > "$d/plant.yaml" ;;
    delay_plus_1) plant > "$d/plant.yaml"; delay=2 ;;
    delay_plus_2) plant > "$d/plant.yaml"; delay=3 ;;
    ks_x1.4) plant -e "s#stiffness: 320000.0#stiffness: 448000.0#" > "$d/plant.yaml" ;;
    vel_loop_x0.3) plant -e "s#velocity_kp: 0.344#velocity_kp: 0.1032#" \
                         -e "s#velocity_ki: 32.4#velocity_ki: 9.72#" > "$d/plant.yaml" ;;
    vel_loop_x3) plant -e "s#velocity_kp: 0.344#velocity_kp: 1.032#" \
                       -e "s#velocity_ki: 32.4#velocity_ki: 97.2#" > "$d/plant.yaml" ;;
    half_stiffness_patient) plant > "$d/plant.yaml"
      patient="\n  patient: $cfg/simulated/table1_subject_half_stiffness.yaml" ;;
    *) echo "unknown case $c"; exit 1 ;;
  esac
  cmp -s "$d/plant.yaml" <(plant) && [[ $c != shipped && $c != delay_* && $c != half_* ]] \
    && { echo "$c: the plant file did not change"; exit 1; }
  make_run "$d/plant.yaml" $delay "$patient" "" "$cfg/gains_rrdmjls_rig.yaml" > "$d/run_shipped.yaml"
  make_run "$d/plant.yaml" $delay "$patient" "\nidentification: $d/id.yaml" "$d/gains.yaml" \
    > "$d/run_id.yaml"

  "$seactl" verify --config "$d/run_shipped.yaml" --out "$d/verify_shipped.yaml" --json \
    > "$d/verify_shipped.json" 2> "$d/verify_shipped.err"
  "$seactl" identify --config "$d/run_shipped.yaml" --out "$d/id.yaml" --json > "$d/id.json" \
    2> "$d/id.err" || { echo "$c: identify failed"; cat "$d/id.err"; continue; }
  "$seactl" design rrdmjls --config "$cfg/design_rrdmjls_rig.yaml" --identified "$d/id.yaml" \
    --out "$d/gains.yaml" > "$d/design.txt" 2>&1 || { echo "$c: design failed"; tail -3 "$d/design.txt"; continue; }
  if [[ $c == half_stiffness_patient ]]; then
    # A new patient: measured under the rig's identified design, then designed for.
    "$seactl" identify patient --config "$d/run_id.yaml" --out "$d/patient.yaml" --json \
      > "$d/patient.json" 2> "$d/patient.err" \
      || { echo "$c: identify patient failed"; cat "$d/patient.err"; continue; }
    "$seactl" design rrdmjls --config "$cfg/design_rrdmjls_rig.yaml" --identified "$d/id.yaml" \
      --patient "$d/patient.yaml" --out "$d/gains_patient.yaml" > "$d/design_patient.txt" 2>&1 \
      || { echo "$c: design for the patient failed"; tail -3 "$d/design_patient.txt"; continue; }
    make_run "$d/plant.yaml" $delay "$patient" "\nidentification: $d/id.yaml" \
      "$d/gains_patient.yaml" "$d/patient.yaml" > "$d/run_id.yaml"
  fi
  "$seactl" run --config "$d/run_id.yaml" --json > "$d/run.json" 2> "$d/run.err" \
    || { echo "$c: run failed"; tail -3 "$d/run.err"; }
  "$seactl" verify --config "$d/run_id.yaml" --out "$d/verify_id.yaml" --json \
    > "$d/verify_id.json" 2> "$d/verify_id.err"
  for m in fixed resistive passive; do
    "$seactl" experiment force-steps --config "$d/run_id.yaml" --controller rrdmjls --mode $m \
      --json > "$d/steps_$m.json" 2> "$d/steps_$m.err"
  done
done
python3 "$repo/tools/identify/commissioning_goals.py" "$out" "${cases[@]}" $check
