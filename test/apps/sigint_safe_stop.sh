#!/usr/bin/env bash
# Every signal that would end a real-time `seactl run` ends it in a safe stop and a clean exit
# (0), reported as an interruption, not a fault: SIGINT, SIGTERM, SIGHUP (a closed SSH
# session), SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, the kernel's limit signals SIGXCPU and SIGXFSZ,
# SIGVTALRM, SIGPROF, SIGSTKFLT, SIGPWR, SIGSYS, SIGTRAP. SIGPIPE and the job-control stops
# SIGTSTP, SIGTTIN, SIGTTOU are ignored and the run goes on (a loop frozen with the drive enabled
# is the worst outcome).
# usage: sigint_safe_stop.sh SEACTL CONFIG_DIR RUN_FILE (relative to CONFIG_DIR) SIGNAL...
# The run file is run on the real-time clock (a copy of the config folder, clock: realtime).
set -u
seactl=$(realpath "$1")
config_dir=$2
run_file=$3
shift 3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r "$config_dir" "$work/config"
sed -i 's/^  clock: simulated/  clock: realtime/' "$work/config/$run_file"
grep -q '^  clock: realtime' "$work/config/$run_file" || { echo "no loop.clock in $run_file"; exit 1; }
duration=$(sed -n 's/^  duration: *\([0-9.]*\).*/\1/p' "$work/config/$run_file")
full=$(awk -v d="$duration" 'BEGIN { printf "%d", d * 1000 }')
# The stop a signal gets (docs/safety.md): the SRPAR's force law releases the ankle first; the
# rotary joint's cascade brakes its payload to rest before the torque goes off.
case "$run_file" in
  srpar/*) stop="compliant stop" ;;
  *) stop="braking stop" ;;
esac
for sig in "$@"; do
  out="$work/out.json"
  (cd "$work" && exec "$seactl" run --config "config/$run_file" --json) > "$out" 2>/dev/null &
  pid=$!
  sleep 1.5
  for ignored in PIPE TSTP TTIN TTOU; do kill -"$ignored" "$pid"; done  # the run goes on
  sleep 0.2
  if [[ $(ps -o state= -p "$pid") == T* ]]; then
    echo "SIG$sig: the loop was stopped (frozen) by a job-control signal"; kill -KILL "$pid"; exit 1
  fi
  kill -"$sig" "$pid"
  wait "$pid"
  rc=$?
  if [[ $rc -ne 0 ]]; then
    echo "SIG$sig: exit code $rc, expected 0"; cat "$out"; exit 1
  fi
  if ! grep -q '"interrupted":true' "$out" || ! grep -q '"supervisor":"stop requested"' "$out" ||
     ! grep -q "\"stop_reason\":\"SIG$sig received: safe stop completed ($stop" "$out" ||
     ! grep -q "\"stop\":{\"first\":\"$stop\",\"done\":\"$stop\"" "$out"; then
    echo "SIG$sig: not reported as an interrupted safe stop:"; cat "$out"; exit 1
  fi
  cycles=$(sed -n 's/^{"rig[^}]*"cycles":\([0-9]*\).*/\1/p' "$out")
  if [[ -z "$cycles" || $cycles -ge $full ]]; then
    echo "SIG$sig: the run was not cut short ($cycles of $full cycles)"; cat "$out"; exit 1
  fi
  echo "SIG$sig: safe stop after $cycles cycles"
done
