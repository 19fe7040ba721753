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
# Open MPI never frees what MPI_Init and its plugins allocate (tests/asan/lsan.supp): the MPI
# tests run with the plugins kept loaded and full malloc stacks, so that those leaks can be told
# from esv's by the libraries in their stacks.
export LSAN_OPTIONS="suppressions=$PWD/tests/asan/lsan.supp:print_suppressions=0"
if [ "${1:-}" = "--unit" ]; then
  ctest --preset asan -R '^(unit|kernel)\.'
else
  status=0
  ctest --preset asan -E 'mpi_' || status=1
  OMPI_MCA_mca_base_component_disable_dlclose=1 LSAN_OPTIONS="$LSAN_OPTIONS:fast_unwind_on_malloc=0" \
    ctest --preset asan -R 'mpi_' || status=1
  exit $status
fi
