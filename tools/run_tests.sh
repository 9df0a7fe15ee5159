#!/usr/bin/env bash
# Every test: set up, then
#   1. the release build (warnings are errors) and all its tests,
#   2. the sanitizer build (ASan + UBSan) and all its tests,
#   3. the static check (cppcheck) of the core, the HAL and the apps,
#   4. the offline H-infinity synthesis checks (Python, tools/hinf),
#   5. the benchmarks, once, for the record (a report, not a pass/fail criterion).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh

jobs=$(nproc)
# Each stage's wall time, for the CI budget (45 min on 2 cores).
start=$SECONDS
stage() { echo "== [$(((SECONDS - start) / 60)) min $(((SECONDS - start) % 60)) s] $*"; }

stage "release build and tests"
cmake --preset release
cmake --build --preset release -j "$jobs"
ctest --preset release -j "$jobs"

# The sanitizer suite runs every test; its two fuzzers (10,000 config mutations and 800
# command lines per seed in release) run 3,000 and 250 per seed there: under ASan + UBSan they
# are 3-4x slower, and the full counts alone took 5 of the CI's 45 minutes
# (CMakePresets.json, testPresets.sanitize.environment).
stage "sanitizer build and tests"
cmake --preset sanitize
cmake --build --preset sanitize -j "$jobs"
ctest --preset sanitize -j "$jobs"

stage "static check"
cppcheck --enable=warning,performance,portability --inline-suppr --error-exitcode=1 \
  --std=c++20 --quiet -I include -I hal/include -I hal/sim/include -I hal/backends/include \
  -I hal/can/include -I hal/canopen/include -I hal/epos/include src hal apps

stage "offline H-infinity synthesis checks (tools/hinf)"
.venv/bin/python tools/hinf/test_hinf_synthesis.py

stage "benchmarks (report only)"
build/release/test/seactl_sim_benchmark --benchmark_min_time=0.2
build/release/test/seactl_controller_benchmark
build/release/test/seactl_commissioning_benchmark

stage "all tests passed"
