# Shared by epos_processes.sh (SRPAR, CSV) and epos_rotary_processes.sh (rotary joint, CST):
# the hub, the virtual EPOS and seactl each in their own process. Source it after
# `set -euo pipefail` with SEACTL, CONFIG_DIR and WORK set; it copies the config into WORK and
# defines SOCK, fail, the cleanup of every started process, and the steps both tests share.

EPOS_TEST_DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
rm -rf "$WORK"; mkdir -p "$WORK"; cp -r "$CONFIG_DIR" "$WORK/config"
SOCK=$WORK/can0.sock
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }

# B runs on the real-time clock on a shared CI machine whose loop wake-ups are sometimes
# milliseconds late (no PREEMPT_RT): with the default 2 stale cycles such a hiccup ends the run
# in a (correct) safe stop before the kill. B is about what the drive does when seactl dies,
# so it tolerates 200 stale cycles; the staleness stop itself is tested in the gtest suite.
# usage: relax_staleness RUN RUNB
relax_staleness() {
  sed -e 's|stale_cycles: [0-9]*|stale_cycles: 200|' "$1" > "$2"
  grep -q "stale_cycles: 200" "$2" || fail "could not relax stale_cycles"
}

# The hub and the drive stand for hardware: give them SCHED_FIFO (below the loop's 80) where
# the privilege is there, so that a loaded machine does not make their answers late.
RT=()
if chrt -f 70 true 2>/dev/null; then RT=(chrt -f 70); fi
start_hub() {
  "${RT[@]}" "$SEACTL" canhub "$SOCK" 2>"$WORK/hub.err" & pids+=($!)
  for _ in $(seq 50); do [ -S "$SOCK" ] && break; sleep 0.05; done
  [ -S "$SOCK" ] || fail "the hub did not create $SOCK"
}

# A: from RUN (the drive's and seactl's run file, in DIR) the lock-step run file, and the kill
# run file B needs (RUNB); the hub; the lock-step run against the virtual drive, then the
# simulated backend's run file SIMRUN; their figures compared by compare_epos_runs.py with the
# rest of the arguments (LABEL KEY=REL... [--report TEXT]...).
# usage: run_part_a RUN DIR SIMRUN LABEL KEY=REL...
run_part_a() {
  local run=$1 dir=$2 simrun=$3
  shift 3
  local runa=$dir/run_epos_sim_clock.yaml
  lockstep_run "$run" "$runa"
  RUNB=$dir/run_epos_kill.yaml
  relax_staleness "$run" "$RUNB"
  start_hub
  "$SEACTL" virtual-epos --bus "unix:$SOCK" --node-id 1 --config "$run" --json >"$WORK/ve_a.json" 2>"$WORK/ve_a.err" & VE=$!; pids+=($VE)
  sleep 0.3
  "$SEACTL" run --config "$runa" --json >"$WORK/epos.json" || fail "epos run: $(cat "$WORK/epos.json")"
  kill -TERM "$VE"; wait "$VE" || true
  "$SEACTL" run --config "$simrun" --json >"$WORK/sim.json" || fail "sim run"
  python3 "$EPOS_TEST_DIR/compare_epos_runs.py" "$WORK/epos.json" "$WORK/sim.json" "$WORK/ve_a.json" "$@" ||
    fail "figures differ"
}

# B: SIGKILL of seactl mid-run (real-time clock): the virtual drive's heartbeat consumer
# (0x1016:01 = 50 ms) fires within its time and the drive quick-stops (0x6007 = 3) to
# standstill.
# usage: kill_mid_run RUN_FOR_THE_DRIVE RUNB WHAT
kill_mid_run() {
  "${RT[@]}" "$SEACTL" virtual-epos --bus "unix:$SOCK" --node-id 1 --config "$1" >"$WORK/ve_b.out" 2>"$WORK/ve_b.err" & VE=$!; pids+=($VE)
  sleep 0.3
  "$SEACTL" run --config "$2" >"$WORK/run_b.out" 2>&1 & RUNPID=$!; pids+=($RUNPID)
  sleep 2
  grep -q "switched on -> operation enabled" "$WORK/ve_b.err" || fail "the drive was not enabled: $(cat "$WORK/ve_b.err" "$WORK/run_b.out")"
  kill -0 "$RUNPID" 2>/dev/null || fail "seactl ended before the kill: $(tail -3 "$WORK/run_b.out")"
  kill -KILL "$RUNPID"
  sleep 0.5
  kill -TERM "$VE"; wait "$VE" || true
  echo "B. SIGKILL of seactl $3; the virtual drive said:"
  grep -E "heartbeat|quick stop" "$WORK/ve_b.err" | sed 's/^/  /'
  grep -q "NMT enter pre-operational" "$WORK/ve_b.err" && fail "seactl ended normally: not killed mid-run"
  local line silence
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
}

# A on the simulated clock (lock-step): it runs as fast as the machine allows and a loaded
# machine may pause it for tens of ms, which the drive's heartbeat consumer (wall time after
# 20 ms without SYNC) would take for a dead master: 500 ms here; B tests the consumer at its
# shipped 50 ms on the real-time clock.
# usage: lockstep_run RUN RUNA
lockstep_run() {
  sed -e 's|clock: realtime |clock: simulated|' \
      -e 's|drive_heartbeat_consumer_ms: 50 |drive_heartbeat_consumer_ms: 500 |' "$1" > "$2"
  grep -q "clock: simulated" "$2" && grep -q "drive_heartbeat_consumer_ms: 500" "$2" ||
    fail "could not make the lock-step run file"
}

# C: on the real-time clock with the shipped 50 ms consumer: a normal stop is quiet (the master
# disarms 0x1016:01 while its heartbeat runs: no EMCY, no heartbeat loss, the drive ends switch
# on disabled), twice in a row on the same drive; then a SIGKILL leaves the drive in quick stop
# active (its consumer fired), and the next run on that same drive, not power-cycled, starts
# from there (quick stop active -> disable voltage -> switched on) and completes.
# usage: quiet_stop_and_restart RUN_FOR_THE_DRIVE RUNB WHAT [RESTART_SED]
quiet_stop_and_restart() {
  local runc
  runc=$(dirname "$2")/run_epos_quiet.yaml  # beside it: its paths are relative to it
  sed -e 's|^  duration: [0-9.]*|  duration: 4.0|' "$2" > "$runc"
  grep -q "^  duration: 4.0" "$runc" || fail "could not shorten $2"
  "${RT[@]}" "$SEACTL" virtual-epos --bus "unix:$SOCK" --node-id 1 --config "$1" --json >"$WORK/ve_c.json" 2>"$WORK/ve_c.err" & VE=$!; pids+=($VE)
  sleep 0.3
  local n
  for n in 1 2; do
    "$SEACTL" run --config "$runc" >"$WORK/run_c$n.out" 2>&1 || fail "run $n: $(tail -5 "$WORK/run_c$n.out")"
    grep -q "result *completed" "$WORK/run_c$n.out" || fail "run $n did not complete: $(tail -3 "$WORK/run_c$n.out")"
  done
  grep -q "heartbeat of node 127 lost" "$WORK/ve_c.err" && fail "a normal stop fired the drive's heartbeat consumer: $(grep -m1 'heartbeat of node' "$WORK/ve_c.err")"
  grep -q "EMCY sent" "$WORK/ve_c.err" && fail "the drive sent an EMCY at a normal stop: $(grep -m1 'EMCY' "$WORK/ve_c.err")"
  # The SIGKILL: the consumer fires, the drive quick-stops and stays in quick stop active.
  "$SEACTL" run --config "$2" >"$WORK/run_c3.out" 2>&1 & RUNPID=$!; pids+=($RUNPID)
  sleep 1.5
  kill -0 "$RUNPID" 2>/dev/null || fail "run 3 ended before its SIGKILL: $(grep -E 'result|seactl:' "$WORK/run_c3.out")"
  kill -KILL "$RUNPID"; wait "$RUNPID" 2>/dev/null || true
  sleep 0.5
  grep -q "heartbeat of node 127 lost" "$WORK/ve_c.err" || fail "the SIGKILL did not fire the consumer"
  # The SRPAR's quick stop held the ankle against the simulated patient's push: its home check
  # rightly refuses the loaded platform first (it measures the load), then the restart run file
  # accepts that load (RESTART_SED: this part tests the CiA 402 restart, not the home check).
  local rund=$runc
  if [[ -n "${4:-}" ]]; then
    "$SEACTL" run --config "$runc" >"$WORK/run_c4a.out" 2>&1 && fail "a loaded platform passed the home check"
    grep -q "the platform is loaded" "$WORK/run_c4a.out" || fail "not refused for the load: $(grep -E 'result' "$WORK/run_c4a.out")"
    grep -q "found: statusword 0x[0-9A-F]*, quick stop active" "$WORK/run_c4a.out" ||
      fail "the first run after the SIGKILL did not find the drive in quick stop active"
    echo "   the home check refused the platform the quick stop left loaded: $(grep -o 'spring force up to [0-9.]* N' "$WORK/run_c4a.out")"
    rund=$(dirname "$2")/run_epos_quiet_loaded.yaml
    sed -e "$4" "$runc" > "$rund"
    cmp -s "$runc" "$rund" && fail "could not apply '$4'"
  fi
  "$SEACTL" run --config "$rund" >"$WORK/run_c4.out" 2>&1 || fail "the run after the SIGKILL: $(grep -E 'result|seactl:' "$WORK/run_c4.out")"
  grep -q "result *completed" "$WORK/run_c4.out" || fail "the run after the SIGKILL did not complete"
  if [[ -z "${4:-}" ]]; then
    grep -q "found: statusword 0x[0-9A-F]*, quick stop active" "$WORK/run_c4.out" ||
      fail "the run after the SIGKILL did not find the drive in quick stop active: $(grep -A6 'start-up (CiA 402)' "$WORK/run_c4.out")"
  fi
  kill -TERM "$VE"; wait "$VE" || true
  python3 - "$WORK/ve_c.json" <<'PY' || fail "the drive's report after the runs"
import json, sys
r = json.load(open(sys.argv[1]))
# One EMCY (0x8130) and one heartbeat loss: the SIGKILL's, none of the three normal stops'.
assert r["emcy_sent"] == 1, r
assert r["state"] == "switch on disabled", r
print(f"  drive after 3 normal stops and 1 SIGKILL: {r['emcy_sent']} EMCY, state {r['state']}, "
      f"SYNC interval p50 {r['sync_interval']['p50_us']:.0f} us p99 {r['sync_interval']['p99_us']:.0f} us")
PY
  echo "C. $3: 2 normal stops with the 50 ms consumer: 0 EMCY, no heartbeat loss; after a SIGKILL"
  echo "   the next run started from quick stop active:"
  grep -A8 "start-up (CiA 402)" "${WORK}/run_c4${4:+a}.out" | sed 's/^/  /'
}
