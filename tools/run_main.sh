#!/usr/bin/env bash
# The main job: set up, build, and run the SRPAR loop on its default configuration against the
# simulated plant, printing the run summary. Extra arguments go to `seactl run` (e.g. --json).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh >&2
cmake --preset release >/dev/null
cmake --build --preset release --target seactl >&2
exec build/release/apps/seactl run --config config/srpar/run_default.yaml "$@"
