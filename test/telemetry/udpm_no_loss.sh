#!/usr/bin/env bash
# ctest: 10,000 CycleSamples over LCM UDP multicast at 1 kHz, none lost.
#
# Runs entirely inside a private network namespace (loopback only, multicast routed to lo), so
# no packet leaves it: lcm-logger records udpm://239.255.76.67:7667?ttl=0 while
# seactl_telemetry_udpm_publisher pushes cycles 0..9999 through TelemetryChannels ->
# TelemetryThread -> LcmTelemetryPublisher on a 1 ms grid; decode_log.py then checks that every
# cycle is in the log exactly once. The namespace and the temp dir are removed on any exit.
# Needs root and `ip netns`: without them it FAILS (it does not skip).
#
# usage: udpm_no_loss.sh PUBLISHER DECODE_LOG_PY LCM_PYTHON_DIR [COUNT]
set -euo pipefail

publisher=$1 decoder=$2 pydir=$3 count=${4:-10000}
url='udpm://239.255.76.67:7667?ttl=0'

die() { echo "udpm_no_loss: FAIL: $*" >&2; exit 1; }

[[ $(id -u) -eq 0 ]] || die "must run as root (it creates a network namespace); run ctest as root"
command -v ip >/dev/null || die "the ip command (iproute2) is not installed"
command -v lcm-logger >/dev/null || die "lcm-logger not found (Debian package liblcm-bin)"
python=$(command -v python3) || die "python3 not found on PATH"
[[ -x $publisher ]] || die "publisher $publisher is not executable"

ns="seactl_udpm_$$_$RANDOM"
work=$(mktemp -d "${TMPDIR:-/tmp}/seactl_udpm.XXXXXX")
logger_pid=""
cleanup() {
  local rc=$?
  if [[ -n $logger_pid ]] && kill -0 "$logger_pid" 2>/dev/null; then
    kill -INT "$logger_pid" 2>/dev/null || true
    sleep 0.3
    kill -KILL "$logger_pid" 2>/dev/null || true
    wait "$logger_pid" 2>/dev/null || true
  fi
  ip netns del "$ns" 2>/dev/null || true
  rm -rf "$work"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

ip netns add "$ns" || die "cannot create network namespace $ns (ip netns add): need root / CAP_SYS_ADMIN"
ip -n "$ns" link set lo up
ip -n "$ns" link set lo multicast on
ip -n "$ns" route add 224.0.0.0/4 dev lo
in_ns() { ip netns exec "$ns" "$@"; }

log="$work/udpm.lcmlog"
# The receiver's socket buffer: the kernel's default (rmem_default, ~208 KB, about a second of
# samples) overflows when the logger is starved of CPU for a moment on a loaded machine. LCM's
# recv_buf_size asks for 4 MiB (capped by net.core.rmem_max, which is global, not per namespace:
# the rig-PC guide raises it).
logger_url="$url&recv_buf_size=4194304"
# And the logger at a real-time priority where the machine allows it (root): on this 2-core VM a
# logger descheduled behind a busy neighbour lost bursts of 10-20 samples even with the buffer.
rt=()
if command -v chrt >/dev/null && chrt -f 60 true 2>/dev/null; then rt=(chrt -f 60); fi
# Not via in_ns: $! must be lcm-logger itself (ip netns exec execs it) to receive the SIGINT.
ip netns exec "$ns" "${rt[@]}" lcm-logger -q -f "--lcm-url=$logger_url" "$log" >"$work/logger.out" 2>&1 &
logger_pid=$!
# Let the logger join the group before the first sample (it creates the log file at start).
for _ in $(seq 50); do
  [[ -e $log ]] && break
  kill -0 "$logger_pid" 2>/dev/null || die "lcm-logger exited: $(cat "$work/logger.out")"
  sleep 0.02
done
sleep 0.5
kill -0 "$logger_pid" 2>/dev/null || die "lcm-logger exited: $(cat "$work/logger.out")"

echo "udpm_no_loss: namespace $ns, publishing $count samples at 1 kHz on $url"
in_ns "$publisher" --url "$url" --count "$count" --period-us 1000 | tee "$work/publisher.json" \
  || die "publisher failed (ring drops or LCM send failures): $(cat "$work/publisher.json")"

sleep 0.5
kill -INT "$logger_pid"
wait "$logger_pid" || die "lcm-logger exited with status $?: $(cat "$work/logger.out")"
logger_pid=""

summary=$(PYTHONPATH="$pydir${PYTHONPATH:+:$PYTHONPATH}" "$python" "$decoder" --json \
            --expect-cycles "0:$((count - 1))" "$log") && complete=1 || complete=0
received=$("$python" -c 'import json,sys; print(json.loads(sys.stdin.read())["samples"]["unique"])' <<<"$summary") \
  || die "cannot read the decoder's output: $summary"
missing=$("$python" -c 'import json,sys; s=json.loads(sys.stdin.read())["samples"]; print(s["missing_count"], s["missing_ranges"][:10])' <<<"$summary")
echo "udpm_no_loss: received $received of $count cycles (missing: $missing)"
((complete)) || die "lost, duplicated or undecodable samples over UDP multicast (see above)"
echo "udpm_no_loss: PASS"
