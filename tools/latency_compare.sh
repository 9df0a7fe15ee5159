#!/usr/bin/env bash
# Wake-up latency of the seactl loop against cyclictest's on the same machine, same period,
# same priority, same duration (run one after the other so they do not compete for the CPUs).
# The goal: seactl's percentiles within 1.25x of cyclictest's. A report, never a pass/fail test.
#
#   tools/latency_compare.sh [SECONDS]     (default 30; needs root for SCHED_FIFO and mlockall)
set -euo pipefail
cd "$(dirname "$0")/.."
dur=${1:-30}
prio=80
command -v cyclictest >/dev/null || { echo "cyclictest missing: run tools/setup.sh" >&2; exit 2; }
[[ -x build/release/apps/seactl ]] || { echo "build first: cmake --preset release && cmake --build --preset release" >&2; exit 2; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# seactl: the default run with the requested duration, telemetry off, real-time clock.
sed -e "s/^  duration: .*/  duration: ${dur}/" -e "s/^  clock: .*/  clock: realtime/" \
    -e "s/^  priority: .*/  priority: ${prio}/" -e "s/^  enabled: true/  enabled: false/" \
    config/srpar/run_default.yaml > config/srpar/.latency_compare.yaml
trap 'rm -rf "$tmp" config/srpar/.latency_compare.yaml' EXIT
echo "seactl run for ${dur} s ..." >&2
build/release/apps/seactl run --config config/srpar/.latency_compare.yaml --json > "$tmp/seactl.json"

echo "cyclictest for ${dur} s ..." >&2
cyclictest -m -p "$prio" -i 1000 -t 1 -D "$dur" -q -h 20000 > "$tmp/cyclictest.txt"

python3 - "$tmp/seactl.json" "$tmp/cyclictest.txt" <<'PY'
import json, sys
seactl = json.load(open(sys.argv[1]))["wake_latency_ns"]
hist = {}
for line in open(sys.argv[2]):
    if line.startswith("#") or not line.strip():
        continue
    us, n = line.split()[:2]
    hist[int(us)] = int(n)
total = sum(hist.values())
def pct(q):
    rank, seen = q * total, 0
    for us in sorted(hist):
        seen += hist[us]
        if seen >= rank:
            return (us + 1) * 1000  # upper edge of the 1 us bin, as seactl's histogram reports
    return max(hist) * 1000
cyc = {"p50": pct(0.5), "p99": pct(0.99), "p999": pct(0.999),
       "max": max(us for us, n in hist.items() if n) * 1000}
print(f"{'':8} {'cyclictest':>12} {'seactl':>12} {'ratio':>7}")
for k in ("p50", "p99", "p999", "max"):
    r = seactl[k] / cyc[k] if cyc[k] else float("nan")
    print(f"{k:8} {cyc[k]/1e3:10.1f}us {seactl[k]/1e3:10.1f}us {r:7.2f}")
print(f"(goal: seactl within 1.25x of cyclictest; {total} cyclictest samples)")
PY
