#!/usr/bin/env bash
# The AArch64 build and its lane kernels (neon, generic8), checked on an x86-64 machine: the
# engine and the unit tests cross-compiled with Debian's g++-aarch64-linux-gnu (-Werror, as CI),
# then the kernel tests run under qemu-user. A check, not a build of esv for ARM: the arm64
# libraries are not installed, so fmt and toml++ are used header-only here and only esv_tests
# is linked (no esv, no benchmarks). Installs the two packages when missing (apt-get, sudo
# when not root). Not part of `.ci/run` by default: ESV_CI_AARCH64=1 bash .ci/run adds it
# (README "Kernels": the measured times).
#
#   bash scripts/check_aarch64.sh [--all]   (--all: every unit test, ~25 min under qemu)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_packages.sh check_aarch64 g++-aarch64-linux-gnu qemu-user
cmake --preset release > /dev/null  # the generated headers (build/release/generated)
out=build/aarch64
rm -rf "$out"; mkdir -p "$out/obj"
# Each source once, two at a time (or as many as the cores); a source's object file name is its
# path with / turned into _. The per-file levels are CMakeLists.txt's (generic8 -O1, Catch's
# main -O0), the rest -O2.
compile() {  # source
  local src="$1" level=-O2 obj
  case "$src" in
    */kernel_generic8.cpp) level=-O1 ;;
    tests/main.cpp) level=-O0 ;;
  esac
  obj="$out/obj/${src//\//_}.o"
  aarch64-linux-gnu-g++ -std=c++20 "$level" -DNDEBUG -fopenmp -DFMT_HEADER_ONLY \
    -DTOML_HEADER_ONLY=1 -Wall -Wextra -Wpedantic -Wshadow -Wno-psabi -Werror -Iengine \
    -Ibuild/release/generated -isystem /usr/include/eigen3 -c "$src" -o "$obj" 2> "$obj.err" ||
    { echo "check_aarch64: $src does not compile:"; head -20 "$obj.err"; return 1; }
}
export -f compile; export out
start=$SECONDS
{ find engine -name '*.cpp' ! -path 'engine/cli/*'; ls tests/*.cpp; } | sort |
  xargs -P "$(nproc)" -I{} bash -c 'compile "$1"' _ {}
aarch64-linux-gnu-g++ -fopenmp "$out"/obj/*.o -o "$out/esv_tests"
echo "check_aarch64: engine and tests compiled for AArch64 in $((SECONDS - start)) s"
export QEMU_LD_PREFIX=/usr/aarch64-linux-gnu
run() { echo "== ${ESV_KERNEL:+ESV_KERNEL=$ESV_KERNEL }qemu-aarch64 esv_tests $*"; qemu-aarch64 "$out/esv_tests" "$@"; }
if [ "${1:-}" = "--all" ]; then
  run
else
  # The tests that loop over every implementation the CPU runs (here neon and generic8), then
  # the lane-vs-scalar tests with each forced.
  for stem in test_sim_batched test_mc_kernel_agreement test_sim_step_cuts test_mc_batched_checks; do
    run "-#" "[#$stem]" -w NoTests
  done
  for kernel in neon generic8; do
    ESV_KERNEL=$kernel run "-#" "[#test_sim_batched]" -w NoTests
  done
fi
echo "check_aarch64: ok ($((SECONDS - start)) s)"
