#!/usr/bin/env bash
# End to end with the hub, the virtual EPOS and seactl in their own processes:
#  A. `seactl run` with backend: epos (simulated clock, lock-step) gives the force-tracking
#     figures of backend: sim with one sample of measurement delay (within the tolerances of
#     test/epos/epos_backend_test.cpp, where they are justified).
#  B. SIGKILL of seactl mid-run (real-time clock): the virtual drive's heartbeat consumer
#     (0x1016:01 = 50 ms) fires within its time and the drive quick-stops (0x6007 = 3) to
#     standstill.
# usage: epos_processes.sh SEACTL CONFIG_DIR WORK
set -euo pipefail
SEACTL=$1 CONFIG_DIR=$2 WORK=$3
rm -rf "$WORK"; mkdir -p "$WORK"; cp -r "$CONFIG_DIR" "$WORK/config"
SOCK=$WORK/can0.sock
RUN=$WORK/config/srpar/run_epos_virtual.yaml
SIMRUN=$WORK/config/srpar/run_sim_delay1.yaml
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }

sed -i -e "s|bus: unix:/tmp/seactl_can0.sock|bus: unix:$SOCK|" -e 's|url: "file://build/seactl_run_epos.lcmlog?mode=w"|url: "memq://"|' "$RUN"
sed -e 's|clock: realtime |clock: simulated|' -e 's|measurement_delay: 0 |measurement_delay: 1 |' \
    -e 's|url: "file://build/seactl_run.lcmlog?mode=w"|url: "memq://"|' \
    -e 's|file://build/seactl_run_paper.lcmlog?mode=w|memq://|' \
    "$WORK/config/srpar/run_paper.yaml" > "$SIMRUN"
cp "$RUN" "$WORK/config/srpar/run_epos_sim_clock.yaml"
# B runs on the real-time clock on a shared CI machine whose loop wake-ups are sometimes
# milliseconds late (no PREEMPT_RT): with the default 2 stale cycles such a hiccup ends the run
# in a (correct) safe stop before the kill. B is about what the drive does when seactl dies,
# so it tolerates 200 stale cycles; the staleness stop itself is tested in the gtest suite.
RUNB=$WORK/config/srpar/run_epos_kill.yaml
sed -e 's|stale_cycles: 2 |stale_cycles: 200 |' "$RUN" > "$RUNB"
grep -q "stale_cycles: 200" "$RUNB" || fail "could not relax stale_cycles"
# Lock-step runs as fast as the machine allows and a loaded machine may pause it for tens of
# ms, which the drive's heartbeat consumer (wall time after 20 ms without SYNC) would take for a
# dead master: 500 ms here; B tests the consumer at its shipped 50 ms on the real-time clock.
sed -i -e 's|clock: realtime |clock: simulated|' \
    -e 's|drive_heartbeat_consumer_ms: 50 |drive_heartbeat_consumer_ms: 500 |' "$WORK/config/srpar/run_epos_sim_clock.yaml"
grep -q "drive_heartbeat_consumer_ms: 500" "$WORK/config/srpar/run_epos_sim_clock.yaml" || fail "could not set the consumer time"

# The hub and the drive stand for hardware: give them SCHED_FIFO (below the loop's 80) where
# the privilege is there, so that a loaded machine does not make their answers late.
RT=()
if chrt -f 70 true 2>/dev/null; then RT=(chrt -f 70); fi
"${RT[@]}" "$SEACTL" canhub "$SOCK" 2>"$WORK/hub.err" & pids+=($!)
for _ in $(seq 50); do [ -S "$SOCK" ] && break; sleep 0.05; done
[ -S "$SOCK" ] || fail "the hub did not create $SOCK"

# ---- A: figures ----
"$SEACTL" virtual-epos --bus "unix:$SOCK" --node-id 1 --config "$RUN" --json >"$WORK/ve_a.json" 2>"$WORK/ve_a.err" & VE=$!; pids+=($VE)
sleep 0.3
"$SEACTL" run --config "$WORK/config/srpar/run_epos_sim_clock.yaml" --json >"$WORK/epos.json" || fail "epos run: $(cat "$WORK/epos.json")"
kill -TERM "$VE"; wait "$VE" || true
"$SEACTL" run --config "$SIMRUN" --json >"$WORK/sim.json" || fail "sim run"
python3 - "$WORK/epos.json" "$WORK/sim.json" "$WORK/ve_a.json" <<'PY' || fail "figures differ"
import json, sys
e, s, v = (json.load(open(p)) for p in sys.argv[1:4])
fe, fs = e["measured"], s["measured"]
def check(key, rel):
    a, b = fe[key], fs[key]
    ok = abs(a - b) <= rel * abs(b)
    print(f"  {key}: epos {a:.4f}  sim(delay 1) {b:.4f}  (tolerance {100*rel:.0f} %) {'ok' if ok else 'FAIL'}")
    return ok
print("A. backend epos (processes) vs backend sim:")
ok = check("force_tracking_rms_error_n", 0.02) & check("max_abs_spring_force", 0.03) & check("max_abs_motor_velocity_rad_s", 0.05)
print(f"  virtual drive: {v['syncs']} SYNCs, {v['missed_rpdos']} without their RPDO")
ok &= e["completed"] and v["missed_rpdos"] == 0
sys.exit(0 if ok else 1)
PY

# ---- B: SIGKILL ----
"${RT[@]}" "$SEACTL" virtual-epos --bus "unix:$SOCK" --node-id 1 --config "$RUN" >"$WORK/ve_b.out" 2>"$WORK/ve_b.err" & VE=$!; pids+=($VE)
sleep 0.3
"$SEACTL" run --config "$RUNB" >"$WORK/run_b.out" 2>&1 & RUNPID=$!; pids+=($RUNPID)
sleep 2
grep -q "switched on -> operation enabled" "$WORK/ve_b.err" || fail "the drive was not enabled: $(cat "$WORK/ve_b.err" "$WORK/run_b.out")"
kill -0 "$RUNPID" 2>/dev/null || fail "seactl ended before the kill: $(tail -3 "$WORK/run_b.out")"
kill -KILL "$RUNPID"
sleep 0.5
kill -TERM "$VE"; wait "$VE" || true
echo "B. SIGKILL of seactl; the virtual drive said:"
grep -E "heartbeat|quick stop" "$WORK/ve_b.err" | sed 's/^/  /'
grep -q "NMT enter pre-operational" "$WORK/ve_b.err" && fail "seactl ended normally: not killed mid-run"
line=$(grep -m1 "heartbeat of node 127 lost" "$WORK/ve_b.err") || fail "the heartbeat consumer did not fire"
silence=$(sed -E 's/.*none for ([0-9.]+) ms.*/\1/' <<<"$line")
# It must not fire early (a master alive for less than 0x1016:01 = 50 ms is not lost), and it
# fires at the first millisecond tick past 50 ms of silence: measured 51.0 ms. This VM is not
# PREEMPT_RT and stalls for milliseconds now and then (the README's latency figures), so the
# upper bound allows 20 ms of scheduling beyond the consumer time; a consumer that did not
# work would let the drive run on for the rest of the test (seconds).
python3 -c "import sys; s = float('$silence'); sys.exit(0 if 50.0 <= s <= 70.0 else 1)" ||
  fail "fired after $silence ms (0x1016:01 = 50 ms; expected 50-70 ms)"
grep -q "quick stop (abort connection option 3)" "$WORK/ve_b.err" || fail "no quick stop on heartbeat loss"
grep -q "quick stop complete" "$WORK/ve_b.err" || fail "the quick stop did not reach standstill"
echo "PASS"
