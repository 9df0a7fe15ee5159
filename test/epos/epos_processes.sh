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
# usage: epos_processes.sh SEACTL CONFIG_DIR WORK
set -euo pipefail
SEACTL=$1 CONFIG_DIR=$2 WORK=$3
. "$(dirname "$0")/epos_processes_lib.sh"
RUN=$WORK/config/srpar/run_epos_virtual.yaml
SIMRUN=$WORK/config/srpar/run_sim_delay1.yaml

sed -i -e "s|bus: unix:/tmp/seactl_can0.sock|bus: unix:$SOCK|" -e 's|url: "file://build/seactl_run_epos.lcmlog?mode=w"|url: "memq://"|' "$RUN"
grep -q "bus: unix:$SOCK" "$RUN" || fail "could not point $RUN at the hub"
sed -e 's|clock: realtime |clock: simulated|' -e 's|measurement_delay: 0 |measurement_delay: 1 |' \
    -e 's|url: "file://build/seactl_run.lcmlog?mode=w"|url: "memq://"|' \
    -e 's|file://build/seactl_run_paper.lcmlog?mode=w|memq://|' \
    "$WORK/config/srpar/run_paper.yaml" > "$SIMRUN"

# ---- A: figures ----
run_part_a "$RUN" "$WORK/config/srpar" "$SIMRUN" "backend epos (processes) vs backend sim (measurement delay 1)" \
  force_tracking_rms_error_n=0.02 max_abs_spring_force=0.03 max_abs_motor_velocity_rad_s=0.05

# ---- B: SIGKILL ----
kill_mid_run "$RUN" "$RUNB" "mid-run"

# ---- C: quiet stops, restart from quick stop active ----
quiet_stop_and_restart "$RUN" "$RUNB" "SRPAR, CSV" 's|max_rest_force: 20.0 |max_rest_force: 300.0|'
echo "PASS"
