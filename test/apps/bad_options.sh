#!/usr/bin/env bash
# Every numeric command-line option, given a bad value, ends in exit code 2 with a message that
# names the option and what was expected: never a crash, never a run.
set -u
seactl=$1
config_dir=$2
fail=0
check() {  # expected-message-fragment, then the command line
  local want=$1; shift
  local err rc
  err=$("$seactl" "$@" 2>&1 >/dev/null)
  rc=$?
  if [[ $rc -ne 2 ]]; then
    echo "FAIL (exit $rc, expected 2): seactl $*"; echo "  $err"; fail=1; return
  fi
  if [[ "$err" != *"$want"* ]]; then
    echo "FAIL (message): seactl $*"; echo "  got: $err"; echo "  expected to contain: $want"
    fail=1; return
  fi
  echo "ok: seactl $* -> $err"
}
hinf=$config_dir/srpar/hinf_paper.yaml
for v in abc nan inf -1 1e999 "" 0.5x 101 2000; do
  check "--bv: expected a number in [0, 100] N m s/rad, got '$v'" \
    experiment impedance --controller rrdmjls --bv "$v"
done
for v in abc 0 1e-4 nan inf 1e999 31 1x; do
  check "--period: expected a number in [0.001, 30] s, got '$v'" \
    experiment random-switching --controller rrdmjls --period "$v"
done
check "--period: expected a whole number of samples" \
  experiment random-switching --controller rrdmjls --period 0.0015
for v in abc -1 1.5 99999999999999999999 "" 1e3; do
  check "--seed: expected an integer in [0, 4611686018427387904], got '$v'" \
    experiment random-switching --controller rrdmjls --seed "$v"
done
for v in abc 1 22 -3 1.5 ""; do
  check "--box: expected an integer in [2, 21], got '$v'" design tune --box "$v"
done
check "no option --speed" experiment trapezoid --speed 3
check "--frozen is an option of 'experiment trapezoid' only" \
  experiment impedance --controller rrdmjls --frozen
check "cannot open the file" experiment trapezoid --payload "$config_dir/fourbythree/nope.yaml"
for v in 0 -1 nan abc inf 1e999 2; do
  check "--sample-time: expected a number in [1e-06, 1] s, got '$v'" \
    design hinf --c2d --config "$hinf" --sample-time "$v"
done
check "--bv given twice" experiment impedance --controller rrdmjls --bv 1 --bv 2
check "'experiment' has no option --speed" experiment impedance --controller rrdmjls --speed 1
check "'run' has no option --bv" run --config "$config_dir/srpar/run_open_loop.yaml" --bv 5
check "option '--seed' needs a value" experiment random-switching --controller rrdmjls --seed
for v in abc 0 0.05 201 nan ""; do
  check "--f-end: expected a number in [0.1, 200] Hz, got '$v'" \
    experiment force-chirp --controller rrdmjls --f-end "$v"
done
for v in abc 0 -100 1e5; do
  check "--amplitude: expected a number in [1e-06, 10000] N, got '$v'" \
    experiment force-chirp --controller rrdmjls --amplitude "$v"
done
check "--amplitude: expected a number in [1e-06, 1] rad, got '2'" \
  experiment impedance-chirp --controller rrdmjls --amplitude 2
check "--sweep-time: expected a number in [1, 3600] s, got '0.5'" \
  experiment force-chirp --controller rrdmjls --sweep-time 0.5
check "--points: expected an integer in [2, 5000], got '1'" \
  experiment force-chirp --controller rrdmjls --points 1
check "--mode: expected fixed, resistive or passive, got 'sleepy'" \
  experiment force-chirp --controller rrdmjls --mode sleepy
check "expected an SRPAR run file whose controller.type is rrdmjls or hinf" \
  experiment force-chirp --config "$config_dir/fourbythree/run_default.yaml"
for v in 2 11 abc; do
  check "--velocity-crossover: expected an integer in [3, 10], got '$v'" \
    experiment nyquist --velocity-crossover "$v"
done
check "unknown option '--'" canhub -- /tmp/seactl_no_hub.sock
check "--config given twice" check-config --config "$hinf" --config "$hinf"
check "--config needs a file" experiment force-steps --controller rrdmjls --mode fixed --config ""
check "unexpected argument 'junk'" canhub /tmp/seactl_no_hub.sock junk
# A flag the command does not read is refused, not ignored.
check "--frozen is not an option of 'virtual-epos'" virtual-epos --bus unix:/tmp/seactl_no_hub.sock --frozen
check "--sweep is not an option of 'run'" run --config "$hinf" --sweep
check "--c2d is not an option of 'design rrdmjls'" design rrdmjls --config "$config_dir/srpar/design_rrdmjls_rig.yaml" --c2d
check "--log given twice" experiment force-steps --controller rrdmjls --mode fixed --log --log
exit $fail
