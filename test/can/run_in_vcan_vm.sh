#!/usr/bin/env bash
# Runs a test binary inside the vcan VM (the host kernel has no PF_CAN). Never a silent pass:
# when the VM cannot run, it prints SKIPPED and the reason and exits 77, which ctest reports
# as "Skipped" (SKIP_RETURN_CODE); any test failure inside fails here.
set -uo pipefail
# The workplace's tool: beside the checkout (../shared), or at its usual place for a clone made
# elsewhere (CI clones main into a fresh folder).
VM=${VCAN_VM:-}
if [ -z "$VM" ]; then
  for candidate in "$(dirname "$0")/../../../shared/tools/vcan-vm" /work/shared/tools/vcan-vm; do
    if [ -x "$candidate" ]; then VM=$candidate; break; fi
  done
fi
if [ -z "$VM" ] || [ ! -x "$VM" ]; then
  echo "SKIPPED: vcan-vm not found at $VM (set VCAN_VM); the SocketCAN backend was NOT tested"
  exit 77
fi
out=$(mktemp); trap 'rm -f "$out"' EXIT
# usage: run_in_vcan_vm.sh [--with PATH]... -- PROGRAM [ARGS...]
vm_args=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do vm_args+=("$1"); shift; done
[ "${1:-}" = "--" ] && shift
# 1.5 GiB: the guest unpacks PROGRAM and its libraries into RAM, and the sanitizer build's test
# binary (ASan, debug info) is ~170 MB: at the tool's automatic 536 MB the initramfs did not fit.
"$VM" --timeout 240 --mem 1536 "${vm_args[@]}" -- "$@" 2>&1 | tee "$out"
rc=${PIPESTATUS[0]}
if [ "$rc" -eq 125 ] || [ "$rc" -eq 124 ]; then
  echo "SKIPPED: the vcan VM could not run (exit $rc: $(grep -m1 'vcan-vm:' "$out"));" \
       "the SocketCAN backend was NOT tested"
  exit 77
fi
exit "$rc"
