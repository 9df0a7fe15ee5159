#!/usr/bin/env bash
# The reproduction report of both papers: builds what is missing (release preset), runs every
# experiment with --json, draws report/*.png and writes report/README.md.
# usage: tools/report.sh [--json] [--out DIR]   (any option goes to tools/report/make_report.py)
# A progress line on a terminal (experiment i of n, elapsed, time left); quiet with --json or
# when stderr is not a terminal. Needs the project .venv (tools/setup.sh).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
python=$root/.venv/bin/python
[[ -x $python ]] || { echo "report.sh: $python missing: run tools/setup.sh" >&2; exit 2; }
if [[ ! -d build/release ]]; then
  cmake --preset release >&2
fi
cmake --build --preset release --target seactl >&2
exec "$python" tools/report/make_report.py "$@"
