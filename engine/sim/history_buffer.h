// HistoryBuffer<N>: the stored past of θ̂ for the delay terms of one case, as cubic-Hermite dense
// output: nodes (θ̂_k, dθ̂/dt_k) at t_k = t_origin + k·dt go into a HermiteRing (sim/hermite_ring.h,
// the same ring and Hermite coefficients as the batched kernels use), sized from the largest
// delay, so memory does not grow with the horizon. Three regimes (as in SciML's DDE history):
//   x < 0             the initial function θ̂(s) = θ̂0 (s <= D_M, eq67);
//   inside the ring   Hermite interpolation, 4th-order accurate between nodes;
//   anything else     a bug (before the stored window, or not yet computed): throws, never
//                     extrapolates.
#pragma once

#include <fmt/core.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "sim/hermite_ring.h"
#include "sim/sim_dimension.h"

namespace esv {

template <int N>
class HistoryBuffer {
 public:
  static constexpr int C = kSimCapacity<N>;  // array capacity (sim/sim_dimension.h)
  // n: N itself (a constant for the optimiser), or the LoopSpec's n when N = kDynamicDim.
  [[gnu::always_inline]] int n() const {
    if constexpr (N == kDynamicDim)
      return n_;
    else
      return N;
  }

  // min_nodes: how many of the newest nodes must stay readable (rounded up to a power of two).
  // dim: the dimension when N = kDynamicDim (ignored otherwise).
  HistoryBuffer(std::int64_t min_nodes, double dt, const double* initial, int dim = N)
      : ring_(min_nodes, 0), dt_(dt) {
    if constexpr (N == kDynamicDim)
      n_ = dim;
    else
      static_cast<void>(dim);
    for (int i = 0; i < n(); ++i) initial_[i] = initial[i];
  }

  // Appends node newest()+1: θ̂ and dθ̂/dt there.
  void push(const double* value, const double* slope) {
    double scaled[C];
    for (int i = 0; i < n(); ++i) scaled[i] = dt_ * slope[i];
    if (ring_.newest() < 0)
      ring_.start(value, scaled, n());
    else
      ring_.push(value, scaled, n());
  }

  // θ̂ at x steps after the origin (x = (τ - t_origin)/dt).
  void at(double x, double* out) const {
    if (x < 0.0) {  // initial function
      for (int i = 0; i < n(); ++i) out[i] = initial_[i];
      return;
    }
    const auto m = static_cast<std::int64_t>(x);
    const double s = x - static_cast<double>(m);
    const std::int64_t newest = ring_.newest();
    if (m + 1 > newest || m < newest - ring_.mask()) {
      if (m == newest && s == 0.0 && newest >= 0) {  // exactly on the newest node
        for (int i = 0; i < n(); ++i) out[i] = ring_.newest_value()[i];
        return;
      }
      out_of_window(x);
    }
    const auto& iv = ring_.interval(m);
    for (int i = 0; i < n(); ++i) out[i] = Ring::hermite(iv.c, i, s);
  }

  std::int64_t newest() const { return ring_.newest(); }
  std::int64_t capacity() const { return ring_.capacity(); }
  std::size_t bytes() const { return ring_.bytes(); }

 private:
  [[noreturn]] void out_of_window(double x) const {
    throw std::logic_error(fmt::format(
        "HistoryBuffer: read at step {} outside the stored window [{}, {}] (capacity {})", x,
        std::max<std::int64_t>(0, newest() - ring_.mask()), newest(), capacity()));
  }

  using Ring = HermiteRing<OneCase, C>;
  Ring ring_;
  double dt_;
  double initial_[C];
  int n_ = C;
};

}  // namespace esv
