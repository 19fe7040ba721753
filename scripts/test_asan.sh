#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer: builds the `asan` preset (esv and esv_tests,
# RelWithDebInfo) and runs the ctest suite under it: everything, or with --unit the Catch2 unit
# tests only. Any report aborts the test that raised it (halt_on_error), so a clean pass means no
# memory error, leak or undefined behaviour was seen. Not part of `.ci/run` by default (README:
# "Sanitizers" gives the measured times); ESV_CI_ASAN=1 bash .ci/run adds the unit tests.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --deps-only
cmake --preset asan > /dev/null
cmake --build --preset asan --target esv esv_tests
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
if [ "${1:-}" = "--unit" ]; then
  ctest --preset asan -R '^(unit|kernel)\.'
else
  ctest --preset asan
fi
