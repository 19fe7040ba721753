// The implementations of sim/batched_kernel.h, one per translation unit of this folder.
#pragma once

#include "sim/batched_kernel.h"

namespace esv::simd {
#if defined(__x86_64__)
extern const BatchedKernel kKernelAvx512;  // kernel_avx512.cpp
extern const BatchedKernel kKernelAvx2;    // kernel_avx2.cpp
#endif
extern const BatchedKernel kKernelBaseline;  // kernel_baseline.cpp: sse2 or neon
extern const BatchedKernel kKernelGeneric8;  // kernel_generic8.cpp: 8 lanes, baseline ISA
}  // namespace esv::simd
