#!/usr/bin/env bash
# python-canopen (PyPI canopen + python-can, pinned in tools/requirements.txt, in .venv) as an
# independent CANopen master on the unix hub: its RemoteNode (tools/canopen_peer/remote_master.py)
# drives `seactl virtual-epos`: boot, SDO, PDO mapping, enable, 10 s of 1 kHz SYNC/PDO exchange,
# quick stop, disable. (The other way, seactl's master against python-canopen's LocalNode as the
# drive, is test/epos/strict_drive.sh, with maxon's own object dictionary.)
# usage: canopen_peer.sh SEACTL REPO WORK
set -euo pipefail
SEACTL=$1 REPO=$2 WORK=$3
PY=$REPO/.venv/bin/python
fail() { echo "FAIL: $*"; exit 1; }
[ -x "$PY" ] || fail "$PY missing: run tools/setup.sh (it installs canopen and python-can into .venv)"
"$PY" -c "import canopen, can" || fail "canopen/python-can not in .venv: run tools/setup.sh"
rm -rf "$WORK"; mkdir -p "$WORK"; cp -r "$REPO/config" "$WORK/config"
SOCK=$WORK/can0.sock
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true' EXIT
RT=(); if chrt -f 70 true 2>/dev/null; then RT=(chrt -f 70); fi
"${RT[@]}" "$SEACTL" canhub "$SOCK" 2>"$WORK/hub.err" & pids+=($!)
for _ in $(seq 50); do [ -S "$SOCK" ] && break; sleep 0.05; done
cd "$REPO/tools/canopen_peer"

echo "python-canopen RemoteNode (master) -> seactl virtual-epos (slave)"
# The plant of part 1 (Table 1's idealized drive): this part checks the protocol, and its
# standstill check needs a velocity actual finer than the rig-like drive's, which differences a
# 2,000-count encoder at 1 kHz (3.14 rad/s per count) like a real EPOS.
"${RT[@]}" "$SEACTL" virtual-epos --bus "unix:$SOCK" --node-id 1 --config "$WORK/config/srpar/run_open_loop.yaml" >"$WORK/ve.out" 2>"$WORK/ve.err" & VE=$!; pids+=($VE)
sleep 0.3
"$PY" remote_master.py "$SOCK" 1 10 || { cat "$WORK/ve.err"; fail "the RemoteNode's checks"; }
kill -TERM "$VE"; wait "$VE" || true
cat "$WORK/ve.out"
echo "PASS"
