// The baseline implementation of the batched kernels, 2 lanes per 128-bit register: SSE2 on
// x86-64, NEON on AArch64 (both are part of the architecture: every CPU of it runs this).
#include "sim/simd/kernel_prelude.h"
#include "sim/simd/kernels.h"

#define ESV_KERNEL_NAMESPACE isa_baseline
#define ESV_KERNEL_AVX512 0
#include "sim/simd/batched_kernel_body.h"

namespace esv::simd {
namespace {
void run_baseline(const LoopSpec& loop, std::span<const Case> cases, SimResult* results,
                  BatchObserver* obs) {
  run_batched<2>(loop, cases, results, obs);
}
bool always() { return true; }
}  // namespace
#if defined(__aarch64__)
const BatchedKernel kKernelBaseline{"neon", "AArch64 NEON", 2, always, run_baseline};
#else
const BatchedKernel kKernelBaseline{"sse2", "x86-64 SSE2 (baseline)", 2, always, run_baseline};
#endif
}  // namespace esv::simd
