// The AVX2 + FMA implementation of the batched kernels: 4 lanes per ymm register.
#include "sim/simd/kernel_prelude.h"  // first: built for the baseline (see there)
#include "sim/simd/kernels.h"

#if defined(__x86_64__)
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#define ESV_KERNEL_NAMESPACE isa_avx2
#define ESV_KERNEL_AVX512 0
#include "sim/simd/batched_kernel_body.h"
namespace esv::simd {
void run_avx2(const LoopSpec& loop, std::span<const Case> cases, SimResult* results,
              BatchObserver* obs) {
  run_batched<4>(loop, cases, results, obs);
}
}  // namespace esv::simd
#pragma GCC pop_options

namespace esv::simd {
namespace {
bool avx2_supported() { return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"); }
}  // namespace
const BatchedKernel kKernelAvx2{"avx2", "x86-64 AVX2 + FMA", 4, avx2_supported, run_avx2};
}  // namespace esv::simd
#endif
