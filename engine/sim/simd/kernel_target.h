// What the kernel translation unit that includes the kernel bodies is built for. Each
// sim/simd/kernel_*.cpp defines, before it includes them:
//   ESV_KERNEL_NAMESPACE  the inline namespace (esv::, esv::batch::, esv::simd::) holding every
//                         class, template and helper of the bodies in that unit, so that no two
//                         units ever share a symbol: the linker can never merge the AVX-512
//                         copy of BatchedContinuousLoop<2, 8> with the baseline-ISA copy of the
//                         same width (kernel_generic8.cpp), whatever the inliner leaves out of
//                         line;
//   ESV_KERNEL_AVX512     1 where the unit's #pragma GCC target includes AVX-512 F/DQ/VL/BW (its
//                         8-lane helpers then use the mask registers), else 0. A macro of ours:
//                         GCC 12 does not define __AVX512F__ under #pragma GCC target.
#pragma once

#if !defined(ESV_KERNEL_NAMESPACE) || !defined(ESV_KERNEL_AVX512)
#error \
    "the kernel bodies are included only by sim/simd/kernel_*.cpp, which define ESV_KERNEL_NAMESPACE and ESV_KERNEL_AVX512 first"
#endif
