#!/usr/bin/env bash
# The README's second command: make sure the dependencies are there, build, run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
ctest --preset release
# Optional (README "Sanitizers"): the unit tests again under ASan + UBSan.
if [ "${ESV_CI_ASAN:-0}" = "1" ]; then bash scripts/test_asan.sh --unit; fi
