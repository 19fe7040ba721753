// AVX-512's 8-lane kernels built for the baseline instruction set: the same source at the same
// width, with the two helpers that use AVX-512's mask registers (batched_lanes.h floor, bits)
// in their generic form. GCC splits each 8-double vector over 128-bit registers, so it is ~10x
// slower than the AVX2 lanes; auto and "batched" never pick it. It exists so that every CPU runs
// the 8-lane logic (batch splitting, lane masks, per-lane cuts and jumps) against the scalar
// loops: the AVX-512 kernel itself runs only where the CPU has AVX-512 (tests/CMakeLists.txt).
// Built at -O1 (CMakeLists.txt): its speed does not matter, its build time does.
#include "sim/simd/kernel_prelude.h"
#include "sim/simd/kernels.h"

#define ESV_KERNEL_NAMESPACE isa_generic8
#define ESV_KERNEL_AVX512 0
#include "sim/simd/batched_kernel_body.h"

namespace esv::simd {
namespace {
void run_generic8(const LoopSpec& loop, std::span<const Case> cases, SimResult* results,
                  BatchObserver* obs) {
  run_batched<8>(loop, cases, results, obs);
}
bool always() { return true; }
}  // namespace
const BatchedKernel kKernelGeneric8{
    "generic8",          "baseline, AVX-512's 8 lanes (checks)", 8, always, run_generic8,
    /*checks_only=*/true};
}  // namespace esv::simd
