#!/usr/bin/env bash
# End to end with the hub, the virtual EPOS and seactl in their own processes:
#  A. `seactl run` with backend: epos (simulated clock, lock-step) gives the force-tracking
#     figures of backend: sim with one sample of measurement delay (within the tolerances of
#     test/epos/epos_backend_test.cpp, where they are justified).
#  B. SIGKILL of seactl mid-run (real-time clock): the virtual drive's heartbeat consumer
#     (0x1016:01 = 50 ms) fires within its time and the drive quick-stops (0x6007 = 3) to
#     standstill.
#  C. The same drive on the real-time clock with its shipped 50 ms heartbeat consumer: two
#     normal stops are quiet (no EMCY, no heartbeat loss); after a SIGKILL has left it in quick
#     stop active, the next run starts from there.
#  D. A signal during homing (current-threshold homing, the search toward the lower stop takes
#     ~7 s): the start-up ends in the drive's quick stop to rest, the drive disabled, outcome
#     interrupted (exit 0), and the drive's heartbeat consumer never fires. Once this killed
#     seactl with the drive moving (exit 143).
# usage: epos_processes.sh SEACTL CONFIG_DIR WORK
set -euo pipefail
SEACTL=$1 CONFIG_DIR=$2 WORK=$3
. "$(dirname "$0")/epos_processes_lib.sh"
RUN=$WORK/config/srpar/run_epos_virtual.yaml
SIMRUN=$WORK/config/srpar/run_sim_delay1.yaml

sed -i -e "s|bus: unix:/tmp/seactl_can0.sock|bus: unix:$SOCK|" -e 's|url: "file://../../build/seactl_run_epos.lcmlog?mode=w"|url: "memq://"|' "$RUN"
grep -q "bus: unix:$SOCK" "$RUN" || fail "could not point $RUN at the hub"
sed -e 's|clock: realtime |clock: simulated|' -e 's|measurement_delay: 0 |measurement_delay: 1 |' \
    -e 's|url: "file://../../build/seactl_run.lcmlog?mode=w"|url: "memq://"|' \
    -e 's|file://../../build/seactl_run_paper.lcmlog?mode=w|memq://|' \
    "$WORK/config/srpar/run_paper.yaml" > "$SIMRUN"

# ---- A: figures ----
run_part_a "$RUN" "$WORK/config/srpar" "$SIMRUN" "backend epos (processes) vs backend sim (measurement delay 1)" \
  force_tracking_rms_error_n=0.02 max_abs_spring_force=0.03 max_abs_motor_velocity_rad_s=0.05

# ---- B: SIGKILL ----
kill_mid_run "$RUN" "$RUNB" "mid-run"

# ---- C: quiet stops, restart from quick stop active ----
quiet_stop_and_restart "$RUN" "$RUNB" "SRPAR, CSV" 's|max_rest_force: 20.0 |max_rest_force: 300.0|'
# ---- D: a signal during homing ----
RUND=$WORK/config/srpar/run_epos_homing_signal.yaml
sed -e 's|^    method: actual_position |    method: current_threshold_negative |' "$RUNB" > "$RUND"
grep -q "method: current_threshold_negative" "$RUND" || fail "could not make the homing run file"
"${RT[@]}" "$SEACTL" virtual-epos --bus "unix:$SOCK" --node-id 1 --config "$RUN" >"$WORK/ve_d.out" 2>"$WORK/ve_d.err" & VE=$!; pids+=($VE)
sleep 0.3
for sig in TERM INT HUP QUIT XCPU; do
  before=$(wc -l < "$WORK/ve_d.err")
  "$SEACTL" run --config "$RUND" --json >"$WORK/run_d.json" 2>"$WORK/run_d.err" & RUNPID=$!; pids+=($RUNPID)
  for _ in $(seq 100); do
    tail -n +"$((before + 1))" "$WORK/ve_d.err" | grep -q "searching the lower stop" && break
    sleep 0.05
  done
  tail -n +"$((before + 1))" "$WORK/ve_d.err" | grep -q "searching the lower stop" || fail "SIG$sig: homing did not start: $(cat "$WORK/run_d.err")"
  sleep 0.6
  kill -"$sig" "$RUNPID"
  rc=0; wait "$RUNPID" || rc=$?
  [[ $rc -eq 0 ]] || fail "SIG$sig during homing: exit $rc (expected 0): $(cat "$WORK/run_d.json" "$WORK/run_d.err")"
  grep -q '"interrupted":true' "$WORK/run_d.json" || fail "SIG$sig during homing: not interrupted: $(cat "$WORK/run_d.json")"
  grep -q "SIG$sig received during the start-up: drive stopped and disabled" "$WORK/run_d.json" ||
    fail "SIG$sig during homing: $(grep -o '"stop_reason":"[^"]*"' "$WORK/run_d.json")"
  sleep 0.2
  log=$(tail -n +"$((before + 1))" "$WORK/ve_d.err")
  grep -q "operation enabled -> quick stop active" <<<"$log" || fail "SIG$sig: no quick stop during homing: $log"
  grep -q "quick stop complete" <<<"$log" || fail "SIG$sig: the quick stop did not reach rest: $log"
  grep -q "quick stop active -> switch on disabled" <<<"$log" || fail "SIG$sig: not disabled after the quick stop: $log"
  grep -q "heartbeat of node 127 lost" <<<"$log" && fail "SIG$sig: the drive's heartbeat consumer fired: $log"
  echo "D. SIG$sig during homing: $(grep -o 'quick stop complete[^;]*' <<<"$log" | head -1)"
done
kill -TERM "$VE"; wait "$VE" || true
echo "PASS"
