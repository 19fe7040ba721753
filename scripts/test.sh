#!/usr/bin/env bash
# The README's second command: make sure the dependencies are there, build, run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# The benchmarks too (setup.sh leaves them to first use), so CI compiles them under -Werror.
cmake --build --preset release --target esv_bench
ctest --preset release
# Optional (README "Sanitizers"): the unit tests again under ASan + UBSan.
if [ "${ESV_CI_ASAN:-0}" = "1" ]; then bash scripts/test_asan.sh --unit; fi
# Optional (README "Kernels"): the AArch64 cross build and its lane kernels under qemu-user.
if [ "${ESV_CI_AARCH64:-0}" = "1" ]; then bash scripts/check_aarch64.sh; fi
