#!/usr/bin/env bash
# tools/telemetry/live_view.py headless (matplotlib Agg), on both of its sources:
#   file: an experiment's LCM log, copied into a file in 64 KiB pieces every 20 ms (a log being
#         written) while the view tails it; every sample must arrive, in order of cycles.
#   udpm: seactl_telemetry_udpm_publisher sends 3,000 samples at 1 kHz over LCM UDP multicast
#         inside a private network namespace (root; like telemetry.udpm_no_loss) while the view
#         listens there; every sample must arrive (one datagram each; the view polls every 100 ms
#         against a socket buffer that holds seconds of them).
# Then the last frame: a PNG that decodes, 800 x 640 pixels, and more than a handful of colours
# (lines, text, axes: a blank or one-colour image would mean nothing was drawn). The measured
# redraw rate is printed for the record (a wall-clock figure is not asserted in a test).
# usage: live_view.sh file SEACTL REPO | udpm PUBLISHER REPO
set -u
kind=$1 prog=$(realpath "$2") repo=$(realpath "$3")
python=$repo/.venv/bin/python
view=$repo/tools/telemetry/live_view.py
[[ -x $python ]] || { echo "FAIL: $python missing: run tools/setup.sh"; exit 1; }
work=$(mktemp -d)
ns=""
cleanup() { [[ -n $ns ]] && ip netns del "$ns" 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
cd "$work" || exit 1
if [[ $kind == file ]]; then
  "$prog" experiment force-steps --controller rrdmjls --mode passive >/dev/null || { echo "FAIL: experiment"; exit 1; }
  src=build/experiment_force_steps.lcmlog
  want=$(env -u PYTHONPATH "$python" -c '
import sys; sys.path.insert(0, sys.argv[1])
from decode_log import load_types, samples
print(len(samples(sys.argv[2], load_types(None))))' "$repo/tools/telemetry" "$src") || exit 1
  "$python" - "$src" growing.lcmlog <<'PY' &
import sys, time
data = open(sys.argv[1], "rb").read()
with open(sys.argv[2], "wb") as f:
    for i in range(0, len(data), 65536):
        f.write(data[i:i + 65536]); f.flush(); time.sleep(0.02)
PY
  writer=$!
  out=$(env -u PYTHONPATH "$python" "$view" --file growing.lcmlog --headless --out frame.png --idle 1.5) \
    || { echo "FAIL: live_view.py: $out"; exit 1; }
  wait "$writer"
elif [[ $kind == udpm ]]; then
  [[ $(id -u) -eq 0 ]] || { echo "FAIL: must run as root (it creates a network namespace)"; exit 1; }
  want=3000
  ns="seactl_live_$$_$RANDOM"
  ip netns add "$ns" || { echo "FAIL: ip netns add"; exit 1; }
  ip -n "$ns" link set lo up && ip -n "$ns" link set lo multicast on && ip -n "$ns" route add 224.0.0.0/4 dev lo
  url='udpm://239.255.76.67:7667?ttl=0'
  ip netns exec "$ns" env -u PYTHONPATH "$python" "$view" --url "$url" --headless --out frame.png \
    --frames 60 > view.out 2>&1 &
  viewer=$!
  sleep 2  # the view has joined the group (python + matplotlib start-up)
  ip netns exec "$ns" "$prog" --url "$url" --count "$want" --period-us 1000 >/dev/null \
    || { echo "FAIL: publisher"; kill "$viewer"; exit 1; }
  wait "$viewer" || { echo "FAIL: live_view.py: $(cat view.out)"; exit 1; }
  out=$(cat view.out)
else
  echo "usage: live_view.sh file SEACTL REPO | udpm PUBLISHER REPO"; exit 2
fi
echo "$out"
got=$(sed -n 's/.* \([0-9]\+\) samples, .*/\1/p' <<<"$out")
[[ $got == "$want" ]] || { echo "FAIL: the view received $got samples, expected $want"; exit 1; }
"$python" - frame.png <<'PY' || exit 1
import sys
from PIL import Image
im = Image.open(sys.argv[1])
im.load()
assert im.size == (800, 640), f"size {im.size}, expected (800, 640)"
colours = im.convert("RGB").getcolors(maxcolors=1 << 20)
assert colours is not None and len(colours) > 16, f"{len(colours or [])} colours"
print(f"png ok: {im.size[0]} x {im.size[1]}, {len(colours)} colours")
PY
echo "live_view: PASS ($kind)"
