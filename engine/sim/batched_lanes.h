// Lanes: kLanes doubles processed as one value, one simulated case per lane (structure of
// arrays). GCC vector extensions, so the same source compiles to AVX-512 (8 doubles per zmm
// register) inside a function built for that target and to SSE2 pairs in a portable build; the
// kernels never rely on the auto-vectoriser. Every helper here is always_inline: the kernels
// are inlined into one entry per instruction set (batched_simulate.h), and a vector value must
// never cross a call between code built for different targets.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/dither.h"

// A 64-byte vector returned by value makes GCC warn (-Wpsabi) that the ABI differs without
// AVX-512; no such value crosses a non-inlined call (see above). The warning is reported where
// templates are instantiated, at the end of the including file, so it cannot be pushed/popped
// around these headers: it stays off in files that include them.
#pragma GCC diagnostic ignored "-Wpsabi"
namespace esv::batch {

inline constexpr int kLanes = 8;

// The alignment is explicit: GCC otherwise aligns a 64-byte vector to 16 bytes in code built
// without AVX-512 and to 64 with it, so one class would get two layouts.
using Lanes = double __attribute__((vector_size(kLanes * sizeof(double)), aligned(64)));
using LaneInts =
    std::int64_t __attribute__((vector_size(kLanes * sizeof(std::int64_t)), aligned(64)));
static_assert(alignof(Lanes) == 64 && sizeof(Lanes) == 64);

#define ESV_LANES_INLINE [[gnu::always_inline]] inline

ESV_LANES_INLINE Lanes broadcast(double x) { return Lanes{} + x; }

// kLanes consecutive values as one (p need not be 64-byte aligned).
ESV_LANES_INLINE Lanes load(const double* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
ESV_LANES_INLINE LaneInts load(const std::int64_t* p) {
  LaneInts v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

ESV_LANES_INLINE Lanes select(LaneInts mask, Lanes if_true, Lanes if_false) {
  return mask ? if_true : if_false;
}

// Truncation toward zero (= floor for x >= 0), as integers and back as doubles.
ESV_LANES_INLINE LaneInts truncate_to_int(Lanes x) { return __builtin_convertvector(x, LaneInts); }
ESV_LANES_INLINE Lanes to_double(LaneInts m) { return __builtin_convertvector(m, Lanes); }

// Whether any lane of mask is true (a shuffle-or reduction: cheaper than bits()).
ESV_LANES_INLINE bool any(LaneInts m) {
  LaneInts a = m | __builtin_shufflevector(m, m, 4, 5, 6, 7, 0, 1, 2, 3);
  a |= __builtin_shufflevector(a, a, 2, 3, 0, 1, 6, 7, 4, 5);
  a |= __builtin_shufflevector(a, a, 1, 0, 3, 2, 5, 4, 7, 6);
  return a[0] != 0;
}

// The smallest lane of x (x not NaN), by a shuffle-min reduction.
ESV_LANES_INLINE double min_lane(Lanes x) {
  Lanes m = x, h = __builtin_shufflevector(m, m, 4, 5, 6, 7, 0, 1, 2, 3);
  m = m < h ? m : h;
  h = __builtin_shufflevector(m, m, 2, 3, 0, 1, 6, 7, 4, 5);
  m = m < h ? m : h;
  return std::min(m[0], m[1]);
}

// Bit l set iff lane l of mask is true.
ESV_LANES_INLINE std::uint32_t bits(LaneInts mask) {
  std::uint32_t b = 0;
  for (int l = 0; l < kLanes; ++l) b |= (mask[l] != 0 ? 1u : 0u) << l;
  return b;
}

// sin(2π u), cos(2π u) per lane: the same reduction and fdlibm kernels as sincos_turns
// (core/dither.h, sincos_turns_kernel), so each lane agrees with the scalar path to about one ulp.
ESV_LANES_INLINE void sincos_turns(Lanes u, Lanes& s, Lanes& c) {
  Lanes sx, cx, qd;
  sincos_turns_kernel(u, sx, cx, qd);
  // Quadrant q: (s, c) = (sx, cx), (cx, -sx), (-sx, -cx), (-cx, sx).
  const LaneInts q = truncate_to_int(qd) & 3;
  const LaneInts odd = (q & 1) != 0;
  const Lanes s0 = select(odd, cx, sx), c0 = select(odd, sx, cx);
  s = select((q & 2) != 0, -s0, s0);
  c = select(((q + 1) & 2) != 0, -c0, c0);
}

}  // namespace esv::batch
