#!/usr/bin/env bash
# The virtual rig in one step: the CAN hub and the virtual EPOS for RUN.yaml (the run file the
# master will use: its epos.bus names the hub's socket, its plant is what the drive simulates,
# its epos.device / epos.device_description the dictionary the drive has). Both run SCHED_FIFO
# 70 where the privilege is there (the loop runs at 80), so that a loaded machine does not make
# the drive's answers late. Then, in another terminal:  seactl run --config RUN.yaml
#
# Between runs the drive needs no restart: after a run that ended normally it starts the next on
# a fresh plant (the patient relaxed at neutral); after a killed run it keeps the plant as the
# drive's quick stop left it (its log says which), as a real rig would.
#
# usage: tools/virtual_rig.sh RUN.yaml [-- VIRTUAL_EPOS_OPTIONS...]    Ctrl-C (or TERM) stops both
#   e.g. tools/virtual_rig.sh config/srpar/run_epos_virtual.yaml -- --fault emcy@2000:0x8611
# SEACTL (default: build/release/apps/seactl) names the binary.
set -euo pipefail
run=${1:?usage: tools/virtual_rig.sh RUN.yaml [-- VIRTUAL_EPOS_OPTIONS...]}
shift
[[ "${1:-}" == "--" ]] && shift
root=$(cd "$(dirname "$0")/.." && pwd)
seactl=${SEACTL:-$root/build/release/apps/seactl}
[[ -x "$seactl" ]] || { echo "virtual_rig: $seactl not built (cmake --build --preset release)" >&2; exit 2; }
# The run file must be one the master can run: check-config says so, or names what is wrong.
"$seactl" check-config --config "$run" >/dev/null || exit 2
bus=$(sed -nE 's/^  bus: *"?(unix:[^" #]+)"?.*/\1/p' "$run" | head -n 1)
[[ -n "$bus" ]] || { echo "virtual_rig: $run has no 'epos: bus: unix:PATH' (backend: epos on the hub)" >&2; exit 2; }
sock=${bus#unix:}
[[ -e "$sock" ]] && { echo "virtual_rig: $sock exists: another hub is running (or remove it)" >&2; exit 2; }
rt=(); if chrt -f 70 true 2>/dev/null; then rt=(chrt -f 70); else echo "virtual_rig: no SCHED_FIFO privilege: hub and drive at normal priority" >&2; fi
pids=()
stop() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; rm -f "$sock"; }
trap stop EXIT INT TERM
"${rt[@]}" "$seactl" canhub "$sock" & pids+=($!)
for _ in $(seq 100); do [[ -S "$sock" ]] && break; sleep 0.02; done
[[ -S "$sock" ]] || { echo "virtual_rig: the hub did not create $sock" >&2; exit 1; }
"${rt[@]}" "$seactl" virtual-epos --bus "$bus" --node-id "$(sed -nE 's/^  node_id: *([0-9]+).*/\1/p' "$run" | head -n 1)" --config "$run" "$@" & pids+=($!)
echo "virtual_rig: hub on $bus, virtual EPOS for $run; now: $seactl run --config $run" >&2
wait -n "${pids[@]}"
