// Lanes<W>: W doubles processed as one value, one simulated case per lane (structure of arrays),
// for W = 2 (SSE2, NEON), 4 (AVX2) or 8 (AVX-512): GCC vector extensions of the target's native
// width, so the kernels never rely on the auto-vectoriser and never split a vector wider than
// the registers over the stack (but for kernel_generic8.cpp: AVX-512's 8 lanes in baseline code,
// slow, which runs that width's logic on any CPU). Included only by the per-instruction-set
// kernel translation units (sim/simd/), after their `#pragma GCC target`, so that every helper
// here is lowered for that target; every helper is always_inline (a vector value never crosses a
// call), and each unit's copy lives in its own inline namespace (sim/simd/kernel_target.h).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/dither.h"
#include "sim/batched_step_view.h"
#include "sim/simd/kernel_target.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

// A 32- or 64-byte vector returned by value makes GCC warn (-Wpsabi) that the ABI differs
// without AVX/AVX-512; no such value crosses a non-inlined call (see above). The warning is
// reported where templates are instantiated, at the end of the including file, so it cannot be
// pushed/popped around these headers: it stays off in files that include them.
#pragma GCC diagnostic ignored "-Wpsabi"
namespace esv::batch::inline ESV_KERNEL_NAMESPACE {

// The alignment is explicit: GCC otherwise aligns a wide vector to 16 bytes in code built
// without the wide registers, so one class would get two layouts.
template <int W>
struct LaneTypes {
  static_assert(W == 2 || W == 4 || W == 8, "lanes: 2, 4 or 8 doubles");
  static_assert(W <= kMaxLanes);
  typedef double Lanes __attribute__((vector_size(W * sizeof(double)), aligned(W * 8)));
  typedef std::int64_t LaneInts
      __attribute__((vector_size(W * sizeof(std::int64_t)), aligned(W * 8)));
};

template <class V>
inline constexpr int lanes_of = static_cast<int>(sizeof(V) / sizeof(double));

#define ESV_LANES_INLINE [[gnu::always_inline]] inline

template <class V>
ESV_LANES_INLINE V broadcast(double x) {
  return V{} + x;
}

// W consecutive values as one (p need not be aligned).
template <class V, class T>
ESV_LANES_INLINE V load(const T* p) {
  static_assert(sizeof(T) == 8);
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class V, class T>
ESV_LANES_INLINE void store(T* p, V v) {
  static_assert(sizeof(T) == 8);
  std::memcpy(p, &v, sizeof v);
}

template <class M, class V>
ESV_LANES_INLINE V select(M mask, V if_true, V if_false) {
  return mask ? if_true : if_false;
}

// Truncation toward zero (= floor for x >= 0), as integers and back as doubles.
template <class V>
ESV_LANES_INLINE auto truncate_to_int(V x) {
  return __builtin_convertvector(x, typename LaneTypes<lanes_of<V>>::LaneInts);
}
template <class M>
ESV_LANES_INLINE auto to_double(M m) {
  return __builtin_convertvector(m, typename LaneTypes<lanes_of<M>>::Lanes);
}

// floor(x) per lane, as doubles. AVX-512 (W = 8 where ESV_KERNEL_AVX512) and AVX (W = 4, built
// only for AVX2) round in one instruction; elsewhere (SSE2 has no roundpd) it truncates through
// integers and steps down where that rounded up (|x| < 2^63; beyond, x is an integer already and
// comes back unchanged).
template <class V>
ESV_LANES_INLINE V floor(V x) {
#if defined(__x86_64__)
  constexpr int W = lanes_of<V>;
  // AVX-512: the masked form, all lanes on (the unmasked one starts from an undefined vector,
  // which GCC 12 reports as maybe-uninitialized).
#if ESV_KERNEL_AVX512
  if constexpr (W == 8)
    return (V)_mm512_mask_roundscale_pd((__m512d)x, 0xff, (__m512d)x,
                                        _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
#endif
  if constexpr (W == 4)
    return (V)_mm256_round_pd((__m256d)x, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
#endif
  const V big = V{} + 9.2e18;  // below 2^63
  const auto inside = x < big && x > -big;
  const V t = to_double(truncate_to_int(select(inside, x, V{})));
  return select(inside, select(t > x, t - 1.0, t), x);
}

// The smallest lane of x (x not NaN), by a shuffle-min reduction.
template <class V>
ESV_LANES_INLINE double min_lane(V x) {
  constexpr int W = lanes_of<V>;
  V m = x;
  if constexpr (W == 8) {
    const V h = __builtin_shufflevector(m, m, 4, 5, 6, 7, 0, 1, 2, 3);
    m = m < h ? m : h;
  }
  if constexpr (W >= 4) {
    V h;
    if constexpr (W == 8)
      h = __builtin_shufflevector(m, m, 2, 3, 0, 1, 6, 7, 4, 5);
    else
      h = __builtin_shufflevector(m, m, 2, 3, 0, 1);
    m = m < h ? m : h;
  }
  return std::min(m[0], m[1]);
}

// Bit l set iff lane l of mask is true. mask: each lane all ones or zero (a comparison, as every
// caller's): x86 reads the lanes' sign bits in one instruction (AVX-512: its mask register; AVX
// and SSE2: movmskpd), other targets and generic8 lane by lane.
template <class M>
ESV_LANES_INLINE std::uint32_t bits(M mask) {
  constexpr int W = lanes_of<M>;
#if defined(__x86_64__)
#if ESV_KERNEL_AVX512
  if constexpr (W == 8) return _mm512_movepi64_mask((__m512i)mask);
#endif
  if constexpr (W == 4)
    return static_cast<std::uint32_t>(_mm256_movemask_pd((__m256d)mask));
  else if constexpr (W == 2)
    return static_cast<std::uint32_t>(_mm_movemask_pd((__m128d)mask));
#endif
  std::uint32_t b = 0;
  for (int l = 0; l < W; ++l) b |= (mask[l] != 0 ? 1u : 0u) << l;
  return b;
}

// Whether any lane of mask (as for bits) is true.
template <class M>
ESV_LANES_INLINE bool any(M m) {
#if defined(__x86_64__)
  return bits(m) != 0;
#else
  constexpr int W = lanes_of<M>;
  M a = m;
  if constexpr (W == 8) a |= __builtin_shufflevector(a, a, 4, 5, 6, 7, 0, 1, 2, 3);
  if constexpr (W >= 4) {
    if constexpr (W == 8)
      a |= __builtin_shufflevector(a, a, 2, 3, 0, 1, 6, 7, 4, 5);
    else
      a |= __builtin_shufflevector(a, a, 2, 3, 0, 1);
  }
  return (a[0] | a[1]) != 0;
#endif
}

// sin(2π u), cos(2π u) per lane: the same reduction and fdlibm kernels as sincos_turns
// (core/dither.h, sincos_turns_kernel), so each lane agrees with the scalar path to about one ulp.
template <class V>
ESV_LANES_INLINE void sincos_turns(V u, V& s, V& c) {
  V sx, cx, qd;
  sincos_turns_kernel(u, sx, cx, qd);
  // Quadrant q: (s, c) = (sx, cx), (cx, -sx), (-sx, -cx), (-cx, sx).
  const auto q = truncate_to_int(qd) & 3;
  const auto odd = (q & 1) != 0;
  const V s0 = select(odd, cx, sx), c0 = select(odd, sx, cx);
  s = select((q & 2) != 0, -s0, s0);
  c = select(((q + 1) & 2) != 0, -c0, c0);
}

}  // namespace esv::batch::inline ESV_KERNEL_NAMESPACE
