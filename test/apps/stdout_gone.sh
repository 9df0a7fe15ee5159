#!/usr/bin/env bash
# Stdout's reader gone (a pipe whose reader has exited, a closed stdout): seactl never dies of
# SIGPIPE (exit 141, issue 22). A run still gives its summary, on stderr, and keeps its exit
# code; another command says on stderr that its output was lost and exits 2.
set -u
seactl=$(realpath "$1")
config_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run=$config_dir/srpar/run_open_loop.yaml  # simulated clock: ~1 s
fail=0
# gone WANT_EXIT "STDERR FRAGMENT" ARGS...: seactl started 0.3 s after its stdout's reader has
# exited (`true` reads nothing), so that every write to stdout fails with EPIPE.
gone() {
  local want=$1 msg=$2
  shift 2
  { sleep 0.3; exec "$seactl" "$@" 2>"$work/err"; } | true
  local rc=${PIPESTATUS[0]}
  check "$rc" "$want" "$msg" "| true: seactl $*"
}
closed() {  # the same with stdout closed (>&-)
  local want=$1 msg=$2
  shift 2
  "$seactl" "$@" 2>"$work/err" >&-
  check $? "$want" "$msg" ">&-: seactl $*"
}
check() {
  local rc=$1 want=$2 msg=$3 what=$4
  if [[ $rc -ne $want ]]; then
    echo "FAIL (exit $rc, expected $want): $what"; head -c 1500 "$work/err"; fail=1; return
  fi
  if ! grep -qF -- "$msg" "$work/err"; then
    echo "FAIL (stderr has no '$msg'): $what"; head -c 1500 "$work/err"; fail=1; return
  fi
  echo "ok (exit $rc): $what -> $(grep -m1 -F -- "$msg" "$work/err")"
}
gone 0 "seactl: cannot write the run's summary to stdout (Broken pipe); here it is:" run --config "$run"
grep -q "cycles" "$work/err" || { echo "FAIL: the summary is not on stderr"; fail=1; }
gone 0 '"completed":true' run --config "$run" --json
closed 0 "seactl: cannot write the run's summary to stdout (Bad file descriptor); here it is:" run --config "$run"
gone 2 "seactl: cannot write to stdout (Broken pipe): its output was lost" check-config --config "$run"
# (a long text: glibc's first failed write may be inside fputs, its errno gone by the end)
gone 2 "seactl: cannot write to stdout (" help
grep -q "its output was lost" "$work/err" || { echo "FAIL: help: not said"; fail=1; }
gone 2 "seactl: cannot write to stdout (Broken pipe): its output was lost" design tune --json
closed 2 "seactl: cannot write to stdout (" experiment nyquist --points 20 --json
# A failed command keeps its own exit code.
gone 2 "needs --config FILE" run
exit $fail
