#!/usr/bin/env bash
# The rotary joint's EPOS4 in CST as three processes (hub, virtual drive, seactl) on the
# real-time clock, while freeze_processes holds all three up together for 1.25-3.75 ms every
# 23 ms: what this CI machine's VM does now and then, 150 times in a run. The master then runs
# late cycles back to back, and the drive answers the SYNCs queued at it in bursts. The link
# speed estimated from the link encoder must stay what it is without the freezes (within 5 %:
# the same run's peak, 1.09 rad/s, unfrozen; with the answers given to the latest SYNC by time
# alone, a burst differenced several periods of motion over one: up to 1.41 rad/s, the
# supervisor's speed stop at 1.3), and the run must complete.
# See hal/canopen/include/seactl/hal/canopen/sync_answers.h.
# usage: epos_freezes.sh SEACTL FREEZE_PROCESSES CONFIG_DIR WORK REPO
set -euo pipefail
SEACTL=$1 FREEZE=$2 CONFIG_DIR=$3 WORK=$4 REPO=$5
. "$(dirname "$0")/epos_processes_lib.sh"
PY=$REPO/.venv/bin/python
[[ -x $PY ]] || fail "$PY missing: run tools/setup.sh"
DIR=$WORK/config/fourbythree
RUN=$DIR/run_epos_virtual.yaml
sed -i -e "s|bus: unix:/tmp/seactl_can0.sock|bus: unix:$SOCK|" -e 's|^  duration: 7.0|  duration: 4.0|' \
    -e "s|url: \"file://../../build/seactl_run_fourbythree_epos.lcmlog?mode=w\"|url: \"file://$WORK/run.lcmlog?mode=w\"|" "$RUN"
grep -q "bus: unix:$SOCK" "$RUN" && grep -q "^  duration: 4.0" "$RUN" && grep -q "$WORK/run.lcmlog" "$RUN" ||
  fail "could not point $RUN at the hub, 4 s and the log"
start_hub
HUB=${pids[-1]}

# usage: one_run NAME [FREEZE_US]
one_run() {
  "${RT[@]}" "$SEACTL" virtual-epos --bus "unix:$SOCK" --node-id 1 --config "$RUN" >"$WORK/ve_$1.out" 2>"$WORK/ve_$1.err" & VE=$!; pids+=($VE)
  sleep 0.3
  "$SEACTL" run --config "$RUN" --json >"$WORK/$1.json" 2>"$WORK/$1.err" & R=$!; pids+=($R)
  if [[ -n "${2:-}" ]]; then
    for _ in $(seq 100); do grep -q "switched on -> operation enabled" "$WORK/ve_$1.err" && break; sleep 0.05; done
    grep -q "switched on -> operation enabled" "$WORK/ve_$1.err" || fail "$1: the drive was not enabled"
    "$FREEZE" "$2" 23 "$R" "$VE" "$HUB" >"$WORK/freezes.out"
  fi
  wait "$R" || fail "$1: seactl run: $(tail -3 "$WORK/$1.err"; python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["stop_reason"])' "$WORK/$1.json" 2>/dev/null)"
  kill -TERM "$VE"; wait "$VE" || true
  mv "$WORK/run.lcmlog" "$WORK/$1.lcmlog"
  env -u PYTHONPATH "$PY" "$REPO/tools/telemetry/export_csv.py" "$WORK/$1.lcmlog" --out "$WORK/$1.csv" >/dev/null
}
one_run reference
one_run frozen 2500
python3 - "$WORK" "$(cat "$WORK/freezes.out")" <<'PY' || fail "the frozen run"
import csv, json, re, sys
work, freezes = sys.argv[1], int(sys.argv[2].split()[0])
def peak(name):
    rows = list(csv.DictReader(open(f"{work}/{name}.csv")))
    return max(abs(float(r["link_velocity_rad_per_s"])) for r in rows), len(rows)
ref, n_ref = peak("reference")
frz, n_frz = peak("frozen")
run = json.load(open(f"{work}/frozen.json"))
report = run["backend_report"]
late = re.search(r"(\d+) late TPDOs \((\d+) answering an earlier SYNC, (\d+) taken as lost\)", report)
assert late, report
print(f"  {freezes} freezes of 1.25-3.75 ms every 23 ms; overruns {run['overruns']}, "
      f"wake-up latency max {run['wake_latency_ns']['max'] / 1e3:.0f} us, longest sensor wait "
      f"{run['longest_stale_cycles']} cycles")
print(f"  late TPDOs {late.group(1)}, of them answering an earlier SYNC {late.group(2)}, "
      f"taken as lost {late.group(3)}")
print(f"  peak link speed: unfrozen {ref:.4f} rad/s, frozen {frz:.4f} rad/s ({100 * (frz / ref - 1):+.2f} %)")
assert freezes >= 100, f"only {freezes} freezes: the run was not held up as meant"
assert run["completed"], run["stop_reason"]
assert int(late.group(2)) > 0, "no answer came after a later SYNC: the freezes did not make the case"
assert frz <= 1.05 * ref, f"the frozen run's link speed {frz:.4f} rad/s is more than 5 % above {ref:.4f}"
PY
echo "PASS"
