#!/usr/bin/env bash
# Measures the EPOS backend over the unix hub on this machine: `seactl canhub`, `seactl
# virtual-epos` and `seactl run` (backend: epos, real-time clock) in their own processes for
# SECONDS (default 60). Prints the drive's view (SYNC -> next RPDO, RPDO -> its SYNC, SYNC
# interval, SYNCs without their RPDO) and the run's summary (frames per cycle, bus load, missed
# cycles, overruns, wake-up latency).
# usage: tools/epos_latency.sh [SECONDS] [BUILD_DIR]
# STALE_CYCLES (default 20, run_epos_virtual.yaml's): set it higher on a shared machine whose
# scheduling hiccups would otherwise end the measurement in a (correct) staleness safe stop;
# the missed cycles are counted either way.
set -euo pipefail
SECONDS_RUN=${1:-60}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SEACTL=${2:-$ROOT/build/release}/apps/seactl
WORK=$(mktemp -d); trap 'kill ${pids[*]} 2>/dev/null || true; wait 2>/dev/null; rm -rf "$WORK"' EXIT
pids=()
cp -r "$ROOT/config" "$WORK/config"
RUN=$WORK/config/srpar/run_epos_virtual.yaml
sed -i -e "s|bus: unix:/tmp/seactl_can0.sock|bus: unix:$WORK/can0.sock|" \
       -e "s|duration: 10.0 |duration: $SECONDS_RUN |" -e "s|stale_cycles: [0-9]*|stale_cycles: ${STALE_CYCLES:-20}|" -e 's|url: "file://../../build/seactl_run_epos.lcmlog?mode=w"|url: "memq://"|' "$RUN"
RT=(); if chrt -f 70 true 2>/dev/null; then RT=(chrt -f 70); fi
"${RT[@]}" "$SEACTL" canhub "$WORK/can0.sock" 2>/dev/null & pids+=($!)
sleep 0.3
"${RT[@]}" "$SEACTL" virtual-epos --bus "unix:$WORK/can0.sock" --node-id 1 --config "$RUN" >"$WORK/ve.out" 2>"$WORK/ve.err" & VE=$!; pids+=($VE)
sleep 0.3
"$SEACTL" run --config "$RUN" || true
kill -TERM "$VE"; wait "$VE" || true
cat "$WORK/ve.out"
