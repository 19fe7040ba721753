// The AVX-512 implementation of the batched kernels: 8 lanes per zmm register.
#include "sim/simd/kernel_prelude.h"  // first: built for the baseline (see there)
#include "sim/simd/kernels.h"

#if defined(__x86_64__)
#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq,avx512vl,avx512bw,fma")
#define ESV_KERNEL_NAMESPACE isa_avx512
#define ESV_KERNEL_AVX512 1
#include "sim/simd/batched_kernel_body.h"
namespace esv::simd {
void run_avx512(const LoopSpec& loop, std::span<const Case> cases, SimResult* results,
                BatchObserver* obs) {
  run_batched<8>(loop, cases, results, obs);
}
}  // namespace esv::simd
#pragma GCC pop_options

namespace esv::simd {
namespace {
bool avx512_supported() {
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw") &&
         __builtin_cpu_supports("fma");
}
}  // namespace
const BatchedKernel kKernelAvx512{"avx512", "x86-64 AVX-512 F/DQ/VL/BW + FMA", 8, avx512_supported,
                                  run_avx512};
}  // namespace esv::simd
#endif
