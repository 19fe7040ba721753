#!/usr/bin/env bash
# Runs one test command with ESV_KERNEL=<kernel> (every batched path then takes that
# implementation), or reports the test skipped when this CPU cannot run it.
# usage: kernel_forced.sh KERNEL ESV COMMAND...
set -euo pipefail
kernel="$1"; esv="$2"; shift 2
if ! env -u ESV_KERNEL "$esv" kernels | grep -Eq "^$kernel +[0-9]+ .* yes( |\$)"; then
  echo "ESV_KERNEL=$kernel: not supported by this CPU"
  exit 0
fi
ESV_KERNEL="$kernel" exec "$@"
