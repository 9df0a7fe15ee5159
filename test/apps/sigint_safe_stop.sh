#!/usr/bin/env bash
# SIGINT and SIGTERM during a real-time `seactl run` end in a safe stop and a clean exit (0),
# reported as an interruption, not a fault.
set -u
seactl=$1
config=$2
for sig in INT TERM; do
  out=$(mktemp)
  "$seactl" run --config "$config" --json > "$out" 2>/dev/null &
  pid=$!
  sleep 1.5
  kill -"$sig" "$pid"
  wait "$pid"
  rc=$?
  if [[ $rc -ne 0 ]]; then
    echo "SIG$sig: exit code $rc, expected 0"; cat "$out"; exit 1
  fi
  if ! grep -q '"interrupted":true' "$out" || ! grep -q '"supervisor":"stop requested"' "$out"; then
    echo "SIG$sig: not reported as an interrupted safe stop:"; cat "$out"; exit 1
  fi
  cycles=$(sed -n 's/.*"cycles":\([0-9]*\).*/\1/p' "$out")
  if [[ -z "$cycles" || $cycles -ge 10000 ]]; then
    echo "SIG$sig: the run was not cut short ($cycles cycles)"; exit 1
  fi
  echo "SIG$sig: safe stop after $cycles cycles"
  rm -f "$out"
done
