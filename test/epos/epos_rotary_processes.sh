#!/usr/bin/env bash
# The rotary joint's EPOS4 in CST (mode 10) end to end, the hub, the virtual drive and seactl in
# their own processes:
#  A. `seactl run` of config/fourbythree/run_epos_virtual.yaml (simulated clock, lock-step) gives
#     the trapezoid figures of backend: sim with one sample of command delay (the tolerances of
#     test/epos/epos_torque_axis_test.cpp, where they are justified).
#  B. SIGKILL of seactl mid-trapezoid (real-time clock): the virtual drive's heartbeat consumer
#     (0x1016:01 = 50 ms) fires and the drive quick-stops (0x6007 = 3): torque to zero, the joint
#     coasts to standstill.
#  C. The same drive on the real-time clock with its shipped 50 ms heartbeat consumer: two
#     normal stops are quiet (no EMCY, no heartbeat loss); after a SIGKILL has left it in quick
#     stop active, the next run starts from there.
# usage: epos_rotary_processes.sh SEACTL CONFIG_DIR WORK
set -euo pipefail
SEACTL=$1 CONFIG_DIR=$2 WORK=$3
. "$(dirname "$0")/epos_processes_lib.sh"
DIR=$WORK/config/fourbythree
RUN=$DIR/run_epos_virtual.yaml

sed -i -e "s|bus: unix:/tmp/seactl_can0.sock|bus: unix:$SOCK|" \
    -e 's|url: "file://../../build/seactl_run_fourbythree_epos.lcmlog?mode=w"|url: "memq://"|' "$RUN"
grep -q "bus: unix:$SOCK" "$RUN" || fail "could not point $RUN at the hub"
# The simulated backend with the CANopen path's one sample: command_delay 1.
SIMRUN=$DIR/run_sim_command_delay1.yaml
sed -e 's|command_delay: 0 |command_delay: 1 |' \
    -e 's|url: "file://../../build/seactl_run_fourbythree.lcmlog?mode=w"|url: "memq://"|' \
    "$DIR/run_default.yaml" > "$SIMRUN"
grep -q "command_delay: 1 " "$SIMRUN" || fail "could not set the command delay"

# ---- A: figures ----
# The tolerances of the gtest (0.2 %: a missing sample of delay moves the RMS by 0.7 %; the peak
# torque sees the per-mille rounding itself: 1 %).
run_part_a "$RUN" "$DIR" "$SIMRUN" "backend epos, CST (processes) vs backend sim (command delay 1)" \
  force_tracking_rms_error_n=0.002 max_abs_spring_force=0.002 max_abs_motor_velocity_rad_s=0.002 \
  max_abs_command=0.01 --report "5 (SYNC, RPDO1 4 B, TPDO1 8 B, TPDO2 8 B, TPDO3 4 B)" --report "CST (10)"

# ---- B: SIGKILL ----
kill_mid_run "$RUN" "$RUNB" "mid-trapezoid"

# ---- C: quiet stops, restart from quick stop active ----
quiet_stop_and_restart "$RUN" "$RUNB" "rotary joint, CST"
echo "PASS"
