#!/usr/bin/env bash
# Runs a command and checks what a user sees: its exit code, a pattern in its output, and, for
# --json, that stdout is one valid JSON document. (ctest's PASS_REGULAR_EXPRESSION alone ignores
# the exit code.)
# usage: expect.sh EXIT_CODE PATTERN json|text COMMAND [ARGS...]
#   PATTERN is an extended regular expression matched against stdout and stderr together
#   (empty: no pattern).
set -u
want=$1 pattern=$2 kind=$3
shift 3
out=$(mktemp) err=$(mktemp)
trap 'rm -f "$out" "$err"' EXIT
"$@" >"$out" 2>"$err"
rc=$?
fail=0
if [[ $rc -ne $want ]]; then
  echo "FAIL: exit code $rc, expected $want: $*"; fail=1
fi
if [[ -n $pattern ]] && ! cat "$out" "$err" | grep -Eq -- "$pattern"; then
  echo "FAIL: output does not match /$pattern/: $*"; fail=1
fi
if [[ $kind == json ]] && ! python3 -c 'import json,sys; json.load(open(sys.argv[1]))' "$out"; then
  echo "FAIL: stdout is not valid JSON: $*"; fail=1
fi
if ((fail)); then
  echo "--- stdout"; head -c 4000 "$out"; echo; echo "--- stderr"; head -c 4000 "$err"; exit 1
fi
echo "ok (exit $rc): $*"
