#!/usr/bin/env bash
# docs/safety.md names the tests that show each hazard's measure: every name it gives in
# backticks that looks like a test (Suite.Name, or cli./epos. names, * as a wildcard) must be a
# test of this build (ctest -N), so the hazard list cannot point at a test that is gone.
# usage: safety_tests_exist.sh REPO BUILD_DIR
set -u
repo=$1 build=$2
list=$(cd "$build" && ctest -N | sed -n 's/^ *Test *#[0-9]*: \([^ ]*\).*/\1/p')
[[ -n $list ]] || { echo "FAIL: ctest -N listed no tests in $build"; exit 1; }
# The hazard table's last column (between "## Hazards" and the next section).
names=$(awk '/^## Hazards/ { on = 1; next } /^## / { on = 0 } on && /^\| / { n = split($0, c, "|");
          print c[n - 1] }' "$repo/docs/safety.md" |
        grep -oE '`[A-Za-z0-9_]+\.[A-Za-z0-9_*]+`' | tr -d '`' | sort -u)
[[ -n $names ]] || { echo "FAIL: docs/safety.md names no tests"; exit 1; }
fail=0 n=0
for name in $names; do
  n=$((n + 1))
  # The parameterized tests carry a prefix and a suffix (BothRigs/SupervisedRig.X/srpar).
  pattern="^([A-Za-z0-9_]+/)?${name//\*/.*}(/[A-Za-z0-9_]+)?$"
  if ! grep -Eq "$pattern" <<< "$list"; then
    echo "FAIL: docs/safety.md names '$name', which is no test of this build"; fail=1
  fi
done
[[ $fail -eq 0 ]] && echo "ok: the $n test names in docs/safety.md are all tests"
exit $fail
