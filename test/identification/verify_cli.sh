#!/usr/bin/env bash
# `seactl verify` as a lab runs it (issue 21, item 3), on the simulated rig: the default run
# passes in every mode, exit 0, and writes its file, which plot_verification.py draws; the same
# run on a plant with two more samples of delay than the design's, the shipped gains left in
# place, fails naming the phase and the time it lags by, exit 2, and still writes its file
# (pass: false); a run whose force law is not a rig design's is refused, naming why. The rotary
# joint's verify writes its file, which the same script draws; with a weight on the link it says
# the spring stayed on one side of the backlash's gap, and names a weight declared but absent.
# usage: verify_cli.sh SEACTL REPO
set -u
seactl=$(realpath "$1")
repo=$(realpath "$2")
python=$repo/.venv/bin/python
[[ -x $python ]] || { echo "FAIL: $python missing: run tools/setup.sh"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cp -r "$repo/config" "$work/config"
cfg=$work/config/srpar
# The simulated clock (as fast as the machine allows), no telemetry.
sed -i -e 's#clock: realtime #clock: simulated#' -e 's#^  enabled: true#  enabled: false#' \
    "$cfg/run_default.yaml" "$cfg/run_paper.yaml"
grep -q "clock: simulated" "$cfg/run_default.yaml" || fail "could not set the simulated clock"
sed -e 's#^  command_delay: 1 #  command_delay: 3 #' "$cfg/run_default.yaml" > "$cfg/run_late.yaml"
grep -q "^  command_delay: 3 " "$cfg/run_late.yaml" || fail "could not add the delay"

"$seactl" verify --config "$cfg/run_default.yaml" --out "$work/ok.yaml" > "$work/ok.out" 2>&1
rc=$?
cat "$work/ok.out"
[[ $rc -eq 0 ]] || fail "the default run: exit $rc"
[[ $(grep -c "^PASS:" "$work/ok.out") -eq 1 && $(grep -Ec "^  (fixed|resistive|passive) +PASS" "$work/ok.out") -eq 3 ]] ||
  fail "the default run did not pass in all three modes"
grep -q "^pass: true" "$work/ok.yaml" || fail "ok.yaml does not say pass: true"
env -u PYTHONPATH "$python" "$repo/tools/identify/plot_verification.py" "$work/ok.yaml" --out "$work/ok.png" ||
  fail "plot_verification.py"
[[ $(head -c 8 "$work/ok.png" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || fail "not a PNG"
[[ $(stat -c %s "$work/ok.png") -gt 20000 ]] || fail "the PNG is too small to hold the plots"

"$seactl" verify --config "$cfg/run_late.yaml" --out "$work/late.yaml" > "$work/late.out" 2>&1
rc=$?
cat "$work/late.out"
[[ $rc -eq 2 ]] || fail "two more samples of delay: exit $rc, expected 2"
grep -q "^FAIL: the loop is not the one its design predicts. Do not use this design" "$work/late.out" ||
  fail "no FAIL verdict"
grep -Eq "its phase is -[0-9]+ deg off the prediction .*ms later than the design's loop" "$work/late.out" ||
  fail "the failure does not name the phase and the lag"
grep -q "^pass: false" "$work/late.yaml" || fail "late.yaml does not say pass: false"

"$seactl" verify --config "$cfg/run_paper.yaml" > "$work/paper.out" 2>&1
rc=$?
[[ $rc -eq 2 ]] || fail "the paper's design: exit $rc, expected 2"
grep -q "rig design's gain table" "$work/paper.out" || fail "the refusal does not say why: $(cat "$work/paper.out")"
# The rotary joint: its tracking against its files' joint; the file, which the same script
# draws (one column, with the rules' linear loop beside the simulated prediction).
rot=$work/config/fourbythree
sed -i -e 's#^  enabled: true#  enabled: false#' "$rot/run_default.yaml"
"$seactl" verify --config "$rot/run_default.yaml" --out "$work/rotary.yaml" > "$work/rotary.out" 2>&1 ||
  { cat "$work/rotary.out"; fail "the rotary joint's default run: exit $?"; }
grep -q "^rig: fourbythree_joint" "$work/rotary.yaml" || fail "rotary.yaml names no rotary joint"
grep -q "^pass: true" "$work/rotary.yaml" || fail "rotary.yaml does not say pass: true"
env -u PYTHONPATH "$python" "$repo/tools/identify/plot_verification.py" "$work/rotary.yaml" \
  --out "$work/rotary.png" || fail "plot_verification.py on the rotary joint's file"
[[ $(stat -c %s "$work/rotary.png") -gt 20000 ]] || fail "the rotary PNG is too small to hold the plots"
grep -q "^crosses_gap: true" "$work/rotary.yaml" || fail "without a preload the spring crosses the gap"
# The joint with a weight on its link (5 N m, constant: a cord on a drum), declared: the spring
# stays on one side of the backlash's gap, and verify says so; declared on the joint without
# the weight, it names the preload the drive held instead.
sed -e 's#^    type: zero#    type: constant\n    value: 5.0#' "$rot/run_default.yaml" > "$rot/run_weight.yaml"
grep -q "^    value: 5.0" "$rot/run_weight.yaml" || fail "could not hang the weight"
"$seactl" verify --config "$rot/run_weight.yaml" --preload 5 --rms 0.01 --out "$work/weight.yaml" \
  > "$work/weight.out" 2>&1 || { cat "$work/weight.out"; fail "the preloaded joint: exit $?"; }
cat "$work/weight.out"
grep -q "over a period (the preload the drive held, 4.9[0-9] N m, less J_l q''): on one side of the backlash's gap" \
  "$work/weight.out" || fail "the preloaded run does not say the spring stayed on one side"
grep -q "^crosses_gap: false" "$work/weight.yaml" || fail "weight.yaml: the gap crossed"
env -u PYTHONPATH "$python" "$repo/tools/identify/plot_verification.py" "$work/weight.yaml" \
  --out "$work/weight.png" || fail "plot_verification.py on the preloaded joint's file"
"$seactl" verify --config "$rot/run_default.yaml" --preload 5 --rms 0.01 > "$work/noweight.out" 2>&1
rc=$?
[[ $rc -eq 2 ]] || fail "a preload declared on the joint without it: exit $rc, expected 2"
grep -q "where the prediction has a preload of 5.00 N m (allowed +-0.50): is the weight on the link the one declared" \
  "$work/noweight.out" || fail "the missing weight is not named: $(cat "$work/noweight.out")"
echo "verify_cli: PASS"
