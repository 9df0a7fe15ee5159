#!/usr/bin/env bash
# seactl's EPOS master against the drive "as maxon built it": tools/canopen_peer/strict_epos.py,
# python-canopen's LocalNode with maxon's own object dictionary (the EDS/DCF imported by
# canopen.import_od), strict on every SDO access (the abort codes of CiA 301, the file's value
# ranges), with NMT, heartbeats, EMCY, SYNC-synchronous PDOs, the whole CiA 402 state machine and
# a plant written from the physics of the run file's rig, on the unix hub, seactl in lock-step.
#  0. the strict drive's own self-test (tools/canopen_peer/strict_epos_selftest.py, python-canopen's
#     RemoteNode as its master: every abort code on the wire, the state machine, PDOs, homing)
#  1. SRPAR, EPOS4 50/15 DCF: config/srpar/run_default.yaml as an EPOS run (CSV, homing
#     actual_position, 3 s), twice on the same drive
#  2. the rotary joint, EPOS4 50/15 DCF: config/fourbythree/run_epos_virtual.yaml (CST), twice
#  3. SRPAR from each --initial-state a crashed master leaves (fault, quick stop active, switched
#     on, operation enabled, switch on disabled)
#  4. SRPAR, EPOS2 70/10 EDS, device: epos2 (PVM, homing method 35)
#  5. the emergency-stop input (0x60FD bit 16 in TPDO3) pressed 1 s into the loop, both rigs: the
#     quick stop named for it, the drive in quick stop active one SYNC after it sampled the press
# Checked per run: the run completes (summary "result completed"), the drive ends switch on
# disabled (pre-operational), no EMCY, no NMT state change by the drive itself, homing done (SRPAR:
# method 37 on the EPOS4, 35 on the EPOS2); every SDO the drive aborted is printed with its code.
# maxon's files are materialised into WORK by tools/device_descriptions.sh (never into the
# repository); if that fails the test is skipped (exit 77).
# usage: strict_drive.sh SEACTL REPO WORK        exit 0: every check passed; 77: skipped
set -uo pipefail
SEACTL=$1 REPO=$2 WORK=$3
PY=$REPO/.venv/bin/python
PEER=$REPO/tools/canopen_peer
hard_fail() { echo "FAIL: $*"; exit 1; }
[ -x "$PY" ] || hard_fail "$PY missing: run tools/setup.sh (it installs canopen and python-can into .venv)"
"$PY" -c "import canopen, can, yaml" || hard_fail "canopen/python-can/PyYAML not in .venv: run tools/setup.sh"
[ -x "$SEACTL" ] || hard_fail "$SEACTL is not an executable"
rm -rf "$WORK"; mkdir -p "$WORK"; cp -r "$REPO/config" "$WORK/config"
DESC=$WORK/device_descriptions
if ! msg=$("$REPO/tools/device_descriptions.sh" "$DESC" 2>&1); then
  echo "SKIPPED: maxon's device descriptions are not available: $msg"
  exit 77
fi
echo "$msg"
EPOS4=$DESC/epos4_50_15_fw0170.dcf
EPOS2=$DESC/epos2_70_10_fw2122.eds
SOCK=$WORK/can0.sock

pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
RT=(); if chrt -f 70 true 2>/dev/null; then RT=(chrt -f 70); fi
"${RT[@]}" "$SEACTL" canhub "$SOCK" 2>"$WORK/hub.err" & pids+=($!)
for _ in $(seq 50); do [ -S "$SOCK" ] && break; sleep 0.05; done
[ -S "$SOCK" ] || hard_fail "the hub did not create $SOCK"

failed=0
ok() { echo "  ok   $*"; }
bad() { echo "  FAIL $*"; failed=$((failed + 1)); }

# The run files, as YAML edits (robust to keys the run files gain): the SRPAR's default run with
# run_epos_virtual.yaml's epos section; the rotary joint's EPOS run. Lock-step (simulated clock)
# with the drive's consumer of our heartbeat at 500 ms, as test/epos/epos_processes_lib.sh does
# for the lock-step runs (a loaded machine may pause a simulated-clock master for tens of ms).
# usage: make_run KIND OUT [DEVICE [PRESS_AT]]
make_run() {
  "$PY" - "$1" "$2" "${3:-epos4}" "$WORK/config" "$SOCK" ${4:+"$4"} <<'EOF'
import sys, yaml
kind, out, device, cfg, sock = sys.argv[1:6]
load = lambda p: yaml.safe_load(open(p))
if kind == "srpar":
    run = load(f"{cfg}/srpar/run_default.yaml")
    epos = load(f"{cfg}/srpar/run_epos_virtual.yaml")["epos"]
    run["backend"] = "epos"
    run["epos"] = epos
    run["loop"]["duration"] = 3.0
    epos.setdefault("homing", {})["method"] = "actual_position"
    if device == "epos2":
        epos["velocity_notation"] = 0  # an EPOS2's velocity unit is rpm
        epos["emergency_stop_input"] = {"bit": 15}  # 0x2071:01 has 16 bits
else:
    run = load(f"{cfg}/fourbythree/run_epos_virtual.yaml")
    epos = run["epos"]
epos.update(bus=f"unix:{sock}", node_id=1, device=device, drive_heartbeat_consumer_ms=500)
if len(sys.argv) > 6:  # the operator presses the emergency stop at this time [s] of the loop
    run["sim"]["emergency_stop"] = {"press_at": float(sys.argv[6])}
run["loop"]["clock"] = "simulated"
run["telemetry"]["url"] = "memq://"
yaml.safe_dump(run, open(out, "w"), sort_keys=False)
EOF
}
RUN=$WORK/config/srpar/run_strict_epos4.yaml
RUN2=$WORK/config/srpar/run_strict_epos2.yaml
RUNR=$WORK/config/fourbythree/run_strict_epos4.yaml
RUNE=$WORK/config/srpar/run_strict_estop.yaml
RUNRE=$WORK/config/fourbythree/run_strict_estop.yaml
make_run srpar "$RUN" epos4 && make_run srpar "$RUN2" epos2 && make_run rotary "$RUNR" epos4 &&
  make_run srpar "$RUNE" epos4 2.0 && make_run rotary "$RUNRE" epos4 1.0 ||
  hard_fail "could not write the run files"

# The drive: DESCRIPTION RUN_FOR_ITS_PLANT NAME [strict_epos options]; its status file (the
# summary, rewritten at every NMT command) is $WORK/NAME.status.json, its final summary NAME.json.
DRIVE=
start_drive() {
  local desc=$1 run=$2 name=$3
  shift 3
  rm -f "$WORK/$name.status.json"
  "$PY" "$PEER/strict_epos.py" "$desc" "$SOCK" 1 "$run" --timeout 600 --quiet \
    --status-file "$WORK/$name.status.json" "$@" >"$WORK/$name.json" 2>"$WORK/$name.log" & DRIVE=$!
  pids+=($DRIVE)
  for _ in $(seq 200); do [ -s "$WORK/$name.status.json" ] && break; sleep 0.05; done
  [ -s "$WORK/$name.status.json" ] || { cat "$WORK/$name.log"; hard_fail "the strict drive $name did not start"; }
}
stop_drive() {
  kill -TERM "$DRIVE" 2>/dev/null
  wait "$DRIVE" 2>/dev/null
  echo "  the drive's summary ($1, full JSON: $WORK/$1.json, SDO log: $WORK/$1.log):"
  digest "$WORK/$1.json"
}
digest() {
  "$PY" - "$1" <<'EOF'
import json, sys
try:
    s = json.load(open(sys.argv[1]))
except (OSError, ValueError) as e:
    print(f"    (no summary: {e})"); sys.exit(0)
p = lambda k, v: print(f"    {k:26s} {v}")
p("drive", f"{s['product']} ({s['description']}), node {s['node_id']}, started {s['initial_state']}")
p("final state", f"{s['cia402_state']} (statusword {s['statusword']}), NMT {s['nmt_state']}, mode {s['mode']}")
p("EMCY sent", f"{s['emcy']['count']} {s['emcy']['codes'] or ''}")
p("own NMT changes", len(s["own_nmt_changes"]))
p("SDO writes / aborts", f"{s['sdo']['writes']} / {s['sdo']['aborts']}")
for a in s["sdo"]["abort_list"]:
    p("  abort", f"[session {a['session']}] {a['op']} {a['object']}" + (f" = {a['value']}" if a["value"] is not None else "")
      + f": {a['abort']} ({a['abort_name']})")
sy = s["sync"]
p("SYNCs", f"{sy['count']}, interval p50 {sy['interval_us_p50']} us, p99 {sy['interval_us_p99']} us, max {sy['interval_us_max']} us")
p("PDOs", f"{s['pdo']['rpdos']} RPDOs, {s['pdo']['tpdos']} TPDOs, length errors {len(s['pdo']['length_errors'])}")
for k, r in s["pdo"]["values_outside_file_range"].items():
    p("  outside the file's range", f"{k} by RPDO {r['count']} times, seen [{r['min_seen']}, {r['max_seen']}], file [{r['file_low']}, {r['file_high']}]")
p("modes seen", s["modes_seen"])
h = s["homing"]
p("homing", f"method {h.get('method')}: {h.get('result')}" + (f" ({h['how']})" if h.get("how") else ""))
p("plant", ", ".join(f"{k} {v}" for k, v in s["plant"].items() if k != "plant"))
for n in s["notes"]:
    p("note", n)
EOF
}

# The checks of one run: the run's output, the drive's status after it (the sessions the run
# opened: NMT reset communication starts one).
# EMCY: none at all, or (RESET_EMCY_OK=1, a drive started in fault) none but the error reset
# 0x0000 that a fault reset makes.
# usage: judge NAME RUN_OUT SESSIONS_BEFORE EXIT_CODE WANT_HOMING(0|37|35) WHAT RESET_EMCY_OK
judge() {
  "$PY" - "$WORK/$1.status.json" "$2" "$3" "$4" "$5" "$6" "$7" <<'EOF'
import json, re, sys
status, out_path, before, rc, homing, what, reset_ok = sys.argv[1:8]
s = json.load(open(status))
out = open(out_path).read()
sessions = s["sessions"][int(before):]
fails = 0
def check(ok, text):
    global fails
    print(("  ok   " if ok else "  FAIL ") + text)
    fails += 0 if ok else 1
m = re.search(r"^\s*result\s+(.*)$", out, re.M)
result = m.group(1).strip() if m else f"(no result line; exit {rc})"
check(result == "completed" and rc == "0", f"{what}: the run completes (result: {result})")
aborts = [a for x in sessions for a in x["sdo_aborts"]]
if aborts:
    a = aborts[0]
    print(f"       first SDO abort: {a['op']} {a['object']}" + (f" = {a['value']}" if a["value"] is not None else "")
          + f" -> {a['abort']} ({a['abort_name']}); {len(aborts)} in this run")
check(s["cia402_state"] == "switch on disabled",
      f"{what}: the drive ends switch on disabled ({s['cia402_state']}, statusword {s['statusword']}, NMT {s['nmt_state']})")
emcy = [e for x in sessions for e in x["emcy"]]
listed = ", ".join(f"{e['code']} {e['name']} in '{e['state']}' at SYNC {e['sync']}" for e in emcy) or "none"
if reset_ok == "1":
    check(all(e["code"] == "0x0000" for e in emcy), f"{what}: no error EMCY from the drive, the fault reset's 0x0000 aside ({listed})")
else:
    check(not emcy, f"{what}: no EMCY from the drive ({listed})")
own = [e for x in sessions for e in x["own_nmt_changes"]]
check(not own, f"{what}: no NMT state change by the drive itself ({'; '.join(e['from'] + ' -> ' + e['to'] + ': ' + e['why'] for e in own) or 'none'})")
if homing != "0":
    hm = [x["homing"] for x in sessions if x["homing"]]
    h = hm[-1] if hm else None
    check(h is not None and h["method"] == int(homing) and h["result"] == "attained",
          f"{what}: homing method {homing} (actual position) done ({h and (str(h['method']) + ' ' + h['result']) or 'no homing'})")
sys.exit(fails)
EOF
}
sessions_now() { "$PY" -c "import json,sys; print(len(json.load(open(sys.argv[1]))['sessions']))" "$WORK/$1.status.json"; }

# After the run, longer than the drive's consumer of our heartbeat (500 ms): a master that stops
# its heartbeat without clearing 0x1016:01 shows as the drive's EMCY 0x8130 in that time.
# usage: run_and_judge NAME RUNFILE TAG HOMING WHAT [RESET_EMCY_OK]
run_and_judge() {
  local name=$1 run=$2 tag=$3 homing=$4 what=$5 reset_ok=${6:-0} before rc
  before=$(sessions_now "$name")
  timeout 300 "$SEACTL" run --config "$run" >"$WORK/$name.$tag.out" 2>&1
  rc=$?
  sleep 0.8
  judge "$name" "$WORK/$name.$tag.out" "$before" "$rc" "$homing" "$what" "$reset_ok"
  local j=$?
  if ((j)); then
    failed=$((failed + j))
    grep -E "^\s*result" "$WORK/$name.$tag.out" | head -3 | sed 's/^ */       seactl: /'
  fi
}

echo "0. the strict drive's self-test (python-canopen RemoteNode as its master)"
if "$PY" "$PEER/strict_epos_selftest.py" "$EPOS4" "$SOCK" "$WORK/config/srpar/run_epos_virtual.yaml" \
    "$WORK/config/fourbythree/run_epos_virtual.yaml" >"$WORK/selftest.out" 2>&1; then
  grep -c "^  ok" "$WORK/selftest.out" | xargs -I{} echo "  ok   self-test: {} checks passed (log: $WORK/selftest.out)"
else
  grep -E "FAIL" "$WORK/selftest.out" | sed 's/^/  /'
  bad "self-test of the strict drive ($WORK/selftest.out)"
fi

echo "1. SRPAR, EPOS4 50/15 (CSV): $RUN, twice on the same drive"
start_drive "$EPOS4" "$RUN" srpar_epos4
run_and_judge srpar_epos4 "$RUN" run1 37 "SRPAR EPOS4 run 1"
run_and_judge srpar_epos4 "$RUN" run2 37 "SRPAR EPOS4 run 2 (same drive)"
stop_drive srpar_epos4

echo "2. rotary joint, EPOS4 50/15 (CST): $RUNR, twice on the same drive"
start_drive "$EPOS4" "$RUNR" rotary_epos4
run_and_judge rotary_epos4 "$RUNR" run1 0 "rotary EPOS4 run 1"
run_and_judge rotary_epos4 "$RUNR" run2 0 "rotary EPOS4 run 2 (same drive)"
stop_drive rotary_epos4

echo "3. SRPAR, EPOS4 50/15, from each state a crashed master leaves the drive in"
for state in fault quick-stop-active switched-on operation-enabled switch-on-disabled; do
  start_drive "$EPOS4" "$RUN" "initial_$state" --initial-state "$state"
  run_and_judge "initial_$state" "$RUN" run1 37 "from '$state'" "$([ "$state" = fault ] && echo 1 || echo 0)"
  stop_drive "initial_$state"
done

echo "4. SRPAR, EPOS2 70/10 (PVM): $RUN2"
start_drive "$EPOS2" "$RUN2" srpar_epos2
run_and_judge srpar_epos2 "$RUN2" run1 35 "SRPAR EPOS2 run"
"$PY" -c "import json,sys; sys.exit(0 if 3 in json.load(open(sys.argv[1]))['modes_seen'] else 1)" \
  "$WORK/srpar_epos2.status.json" && ok "SRPAR EPOS2: profile velocity mode (3) used" || bad "SRPAR EPOS2: mode 3 (PVM) never set"
stop_drive srpar_epos2

# The operator's emergency stop on the drive's input (epos.emergency_stop_input, 0x60FD in
# TPDO3), pressed while the motor turns (2 s into the SRPAR's sine, 1 s into the rotary
# trapezoid): the run ends in the quick stop named for it, and the drive goes to quick stop
# active at the SYNC after the one whose TPDO3 first carried the press.
# usage: judge_estop NAME RUN_OUT SESSIONS_BEFORE EXIT_CODE WHAT
judge_estop() {
  "$PY" - "$WORK/$1.status.json" "$2" "$3" "$4" "$5" <<'EOF'
import json, re, sys
status, out_path, before, rc, what = sys.argv[1:6]
s = json.load(open(status))
out = open(out_path).read()
sessions = s["sessions"][int(before):]
fails = 0
def check(ok, text):
    global fails
    print(("  ok   " if ok else "  FAIL ") + text)
    fails += 0 if ok else 1
m = re.search(r"^\s*result\s+(.*)$", out, re.M)
result = m.group(1).strip() if m else f"(no result line; exit {rc})"
check(rc == "3" and "safe stop at cycle" in result and "(quick stop): emergency stop pressed" in result,
      f"{what}: the run ends in the quick stop for the emergency stop (exit {rc}; result: {result})")
press = [x["emergency_stop"]["pressed_sync"] for x in sessions if x["emergency_stop"]["pressed_sync"] is not None]
# The drive's first state change out of operation enabled after the press: the quick stop
# (CiA 402 transition 11), one SYNC after the press was sampled.
left = [c for c in s["state_changes"] if c["from"] == "operation enabled" and press and c["sync"] >= press[0]]
first = left[0] if left else None
check(first is not None and first["to"] == "quick stop active" and first["sync"] - press[0] == 1,
      f"{what}: the press sampled at SYNC {press[0] if press else None}, the drive left operation enabled "
      f"for '{first['to'] if first else None}' at SYNC {first['sync'] if first else None}: latency "
      f"{first['sync'] - press[0] if first else None} cycle (1 expected, to quick stop active)")
check(s["cia402_state"] == "switch on disabled",
      f"{what}: the drive ends switch on disabled ({s['cia402_state']}, statusword {s['statusword']})")
emcy = [e for x in sessions for e in x["emcy"]]
check(not emcy, f"{what}: no EMCY from the drive ({emcy or 'none'})")
sys.exit(fails)
EOF
}
estop_run() {
  local name=$1 run=$2 what=$3 before rc j
  start_drive "$EPOS4" "$run" "$name"
  before=$(sessions_now "$name")
  timeout 300 "$SEACTL" run --config "$run" >"$WORK/$name.run.out" 2>&1
  rc=$?
  sleep 0.8
  judge_estop "$name" "$WORK/$name.run.out" "$before" "$rc" "$what"
  j=$?
  failed=$((failed + j))
  stop_drive "$name"
}
echo "5. the emergency-stop input, pressed with the motor turning (EPOS4 50/15, 0x60FD bit 16 in TPDO3)"
estop_run estop_srpar "$RUNE" "SRPAR (CSV)"
estop_run estop_rotary "$RUNRE" "rotary joint (CST)"

if ((failed)); then
  echo "FAILED: $failed checks"
  exit 1
fi
echo "PASS"
