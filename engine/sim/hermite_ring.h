// The stored past of θ̂ for the delay terms, as cubic-Hermite dense output: a ring of intervals,
// sized from the deepest delay so that memory does not grow with the horizon. Interval k, between
// nodes k and k+1 (t_k = D_M + k·dt), holds the cubic Hermite through (θ̂_k, dt θ̂'_k) and
// (θ̂_(k+1), dt θ̂'_(k+1)) in power form:
//   θ̂(t_k + s·dt) = c0 + s (c1 + s (c2 + s c3)),  s ∈ [0, 1]
// so that a read is three multiply-adds per component. One copy for the scalar loop (T = double,
// HistoryBuffer) and the batched one (T = W doubles in SIMD lanes, one case per lane); what
// differs is only how a read finds its interval (one index, or a masked blend over the few
// intervals the lanes' different ΔD reach).
// Element::type is T: a struct rather than T itself, because GCC drops a vector type's alignment
// attribute from a template argument, and because a batched kernel's Element is its own class
// (of its width), so that each kernel's copy of the ring has a name of its own
// (tests/kernel_objects.sh).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/loop_spec.h"

namespace esv {

// Nodes that must stay readable: the deepest read-back D_j^in + D + ρ in steps, and 4 more.
inline std::int64_t history_nodes(const LoopSpec& loop) {
  const double deepest = loop.input_delays.maxCoeff() + loop.output_delay + loop.rho;
  return static_cast<std::int64_t>(std::ceil(deepest / loop.dt)) + 4;
}

// One case: T = double.
struct OneCase {
  using type = double;
};

template <class Element, int C>
class HermiteRing {
 public:
  using T = typename Element::type;
  struct Interval {
    T c[4][C];
  };

  HermiteRing() = default;
  // min_nodes: how many of the newest nodes must stay readable (the ring holds that many
  // intervals, rounded up to a power of two). pad: how many of the first intervals are repeated
  // past the end (at most the capacity), so that a reader finds pad + 1 consecutive intervals
  // one after the other in memory (from()) without wrapping.
  HermiteRing(std::int64_t min_nodes, std::size_t pad) {
    std::int64_t cap = 2;
    while (cap < min_nodes) cap *= 2;
    pad_ = std::min(pad, static_cast<std::size_t>(cap));
    ring_.assign(static_cast<std::size_t>(cap) + pad_, Interval{});
    mask_ = cap - 1;
  }

  // Node 0: θ̂ and dt·dθ̂/dt (n components).
  [[gnu::always_inline]] void start(const T* value, const T* scaled_slope, int n) {
    for (int i = 0; i < n; ++i) node_value_[i] = value[i], node_slope_[i] = scaled_slope[i];
    newest_ = 0;
  }
  // Node newest() + 1, which closes interval newest().
  [[gnu::always_inline]] void push(const T* value, const T* scaled_slope, int n) {
    const std::size_t at = static_cast<std::size_t>(newest_ & mask_);
    Interval& iv = ring_[at];
    for (int i = 0; i < n; ++i) {
      const T a = node_value_[i], b = value[i];
      const T da = node_slope_[i], db = scaled_slope[i];
      const T d = b - a;
      iv.c[0][i] = a;
      iv.c[1][i] = da;
      iv.c[2][i] = 3.0 * d - (2.0 * da + db);
      iv.c[3][i] = (da + db) - 2.0 * d;
      node_value_[i] = b;
      node_slope_[i] = db;
    }
    if (at < pad_) [[unlikely]]
      ring_[static_cast<std::size_t>(mask_ + 1) + at] = iv;
    ++newest_;
  }

  // Interval m (m <= newest() - 1, and not older than capacity() intervals); the pad intervals
  // after it follow it in memory.
  [[gnu::always_inline]] const Interval* from(std::int64_t m) const {
    return ring_.data() + static_cast<std::size_t>(m & mask_);
  }
  [[gnu::always_inline]] const Interval& interval(std::int64_t m) const { return *from(m); }
  // The newest node's value (the interval it starts is not closed yet).
  [[gnu::always_inline]] const T* newest_value() const { return node_value_; }

  // The interpolant with coefficients c (an interval's, or a blend of several) at fraction
  // s ∈ [0, 1], component i.
  [[gnu::always_inline]] static T hermite(const T (&c)[4][C], int i, T s) {
    return c[0][i] + s * (c[1][i] + s * (c[2][i] + s * c[3][i]));
  }

  std::int64_t newest() const { return newest_; }  // -1 before start
  std::int64_t capacity() const { return mask_ + 1; }
  std::int64_t mask() const { return mask_; }
  std::size_t bytes() const { return ring_.size() * sizeof(Interval); }

 private:
  std::vector<Interval> ring_;
  std::int64_t mask_ = 0;
  std::size_t pad_ = 0;
  std::int64_t newest_ = -1;
  T node_value_[C] = {}, node_slope_[C] = {};
};

}  // namespace esv
