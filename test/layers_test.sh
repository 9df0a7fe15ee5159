#!/usr/bin/env bash
# The layers of the layout table in docs/architecture.md, checked on the includes of the tree:
#   - the HAL interfaces (hal/include) include nothing of the core;
#   - no file under control/, estimation/ or model/ includes a configuration header;
#   - the core (include/, src/) includes no backend: neither hal/sim nor the backend registry,
#     except src/experiments, which runs experiments on the registry's backends;
#   - apps/ includes no HAL backend (it calls the registry's run_rig, which is not HAL code;
#     the hub and the virtual drive it runs as commands are not backends);
#   - the CAN transport and the CANopen layer (hal/can, hal/canopen) include nothing of the core.
set -u
root=$1
cd "$root" || exit 2
fail=0
violations() {  # description, grep pattern, paths...
  local what=$1 pattern=$2; shift 2
  local hits
  hits=$(grep -rnE "$pattern" "$@" 2>/dev/null)
  if [[ -n "$hits" ]]; then
    echo "layer violation: $what"; echo "$hits"; fail=1
  else
    echo "ok: $what"
  fi
}
violations "HAL interfaces include the core" '#include "seactl/(config|control|model|estimation|loop|run|telemetry|experiments)/' hal/include
violations "control/estimation/model include a configuration header" '#include "seactl/config/' \
  include/seactl/control include/seactl/estimation include/seactl/model src/control src/estimation src/model
violations "the CAN transport and CANopen include the core" \
  '#include "seactl/(config|control|model|estimation|loop|run|telemetry|experiments)/' hal/can hal/canopen
violations "the core includes a backend" '#include "seactl/hal/(sim/|backends\.h|can/|canopen/|epos/)' \
  include/seactl/config include/seactl/control include/seactl/estimation include/seactl/model \
  include/seactl/loop include/seactl/run include/seactl/telemetry \
  src/config src/control src/estimation src/model src/loop src/run src/telemetry
violations "apps include a HAL backend" '#include "seactl/hal/(sim/|epos/epos_backend)' apps
# And the loop is one: one cycle function in the tree.
cycles=$(grep -rnE '^[A-Za-z:]*CycleVerdict [A-Za-z]+::cycle\(' include src hal apps | wc -l)
if [[ $cycles -ne 1 ]]; then
  echo "expected one rig-loop cycle function, found $cycles:"; grep -rnE 'CycleVerdict [A-Za-z]+::cycle\(' include src hal apps; fail=1
else
  echo "ok: one cycle function ($(grep -rlE 'CycleVerdict [A-Za-z]+::cycle\(' src))"
fi
exit $fail
