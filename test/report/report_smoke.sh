#!/usr/bin/env bash
# The reproduction report end to end, twice (tools/report/make_report.py on this build): every
# run completes, every figure is drawn and is a PNG that decodes, at least 800 pixels wide with
# more than a handful of colours; the README names every figure it embeds; the second report is
# byte for byte the first (the simulated plant is seeded, the clock simulated); and the
# progress line shows on a terminal (the second run, under script(1)) and nowhere else; and the
# committed report/ is the one this code gives (its README.md byte for byte, the same figures).
# usage: report_smoke.sh SEACTL REPO
set -u
seactl=$(realpath "$1") repo=$(realpath "$2")
python=$repo/.venv/bin/python
[[ -x $python ]] || { echo "FAIL: $python missing: run tools/setup.sh"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# Run 1: --json, stderr not a terminal: the summary on stdout, nothing on stderr.
env -u PYTHONPATH "$python" "$repo/tools/report/make_report.py" --seactl "$seactl" \
  --out "$work/out1" --work "$work/runs1" --json > "$work/summary1.json" 2> "$work/stderr1" \
  || { echo "FAIL: make_report.py exited $? (run 1)"; cat "$work/summary1.json" "$work/stderr1"; exit 1; }
[[ ! -s $work/stderr1 ]] || { echo "FAIL: output on stderr without a terminal:"; head "$work/stderr1"; exit 1; }
# Run 2: on a pseudo-terminal (script), without --json: the progress line must show.
script -qec "env -u PYTHONPATH '$python' '$repo/tools/report/make_report.py' --seactl '$seactl' \
  --out '$work/out2' --work '$work/runs2'" "$work/typescript" > /dev/null \
  || { echo "FAIL: make_report.py exited $? (run 2, on a terminal)"; tail -c 2000 "$work/typescript"; exit 1; }
tr '\r' '\n' < "$work/typescript" | grep -Eq '\[report\] experiment [0-9]+ of [0-9]+ \(.*\), [0-9]+ s elapsed, (~[0-9]+ s left|estimating)' \
  || { echo "FAIL: no progress line on the terminal"; tail -c 2000 "$work/typescript"; exit 1; }
"$python" - "$work/summary1.json" "$work/out1" <<'PY' || exit 1
import json, os, sys
from PIL import Image
s = json.load(open(sys.argv[1]))
out = sys.argv[2]
assert s["ok"] and not s["failed"], f"runs failed: {s['failed']}"
readme = open(os.path.join(out, "README.md")).read()
for name, png in s["figures"].items():
    assert str(png).endswith(".png"), f"figure {name}: {png}"
    im = Image.open(os.path.join(out, png))
    im.load()
    colours = im.convert("RGB").getcolors(maxcolors=1 << 22)
    assert im.size[0] >= 800 and im.size[1] >= 400, f"{png}: {im.size}"
    assert colours and len(colours) > 16, f"{png}: {len(colours or [])} colours"
    assert f"]({png})" in readme, f"README does not embed {png}"
print(f"report ok: {len(s['figures'])} figures")
PY
diff -r "$work/out1" "$work/out2" > "$work/diff" || { echo "FAIL: two reports differ"; head -20 "$work/diff"; exit 1; }
# The committed report/ is this code's (issue 23, item 4): its text byte for byte, and the same
# figures (the PNGs' pixels may differ with the matplotlib version, not their names).
diff -u "$repo/report/README.md" "$work/out1/README.md" > "$work/stale" ||
  { echo "FAIL: report/README.md is not what this code gives: run tools/report.sh and commit report/"; head -40 "$work/stale"; exit 1; }
committed=$(cd "$repo/report" && ls *.png | sort) generated=$(cd "$work/out1" && ls *.png | sort)
[[ $committed == "$generated" ]] ||
  { echo "FAIL: report/ has other figures than this code draws: run tools/report.sh"; diff <(echo "$committed") <(echo "$generated"); exit 1; }
echo "report_smoke: PASS (two identical reports)"
