// HistoryBuffer<N>: the stored past of θ̂ for the delay terms, as cubic-Hermite dense output.
// Nodes (θ̂_k, dθ̂/dt_k) at t_k = t_origin + k·dt sit in a ring sized from the largest delay, so
// memory does not grow with the horizon. Three regimes (as in SciML's DDE history):
//   x < 0             the initial function θ̂(s) = θ̂0 (s <= D_M, eq67);
//   inside the ring   Hermite interpolation, 4th-order accurate between nodes;
//   anything else     a bug (before the stored window, or not yet computed): throws, never
//                     extrapolates.
#pragma once

#include <fmt/core.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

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
  struct Node {
    double value[C];
    double slope[C];
  };

  // min_nodes: how many of the newest nodes must stay readable (rounded up to a power of two).
  // dim: the dimension when N = kDynamicDim (ignored otherwise).
  HistoryBuffer(std::int64_t min_nodes, double dt, const double* initial, int dim = N) : dt_(dt) {
    if constexpr (N == kDynamicDim)
      n_ = dim;
    else
      static_cast<void>(dim);
    std::int64_t cap = 2;
    while (cap < min_nodes) cap *= 2;
    nodes_.resize(static_cast<std::size_t>(cap));
    mask_ = cap - 1;
    for (int i = 0; i < n(); ++i) initial_[i] = initial[i];
  }

  // Appends node newest()+1.
  void push(const double* value, const double* slope) {
    Node& node = nodes_[static_cast<std::size_t>((++newest_) & mask_)];
    for (int i = 0; i < n(); ++i) {
      node.value[i] = value[i];
      node.slope[i] = slope[i];
    }
  }

  // θ̂ at x steps after the origin (x = (τ - t_origin)/dt).
  void at(double x, double* out) const {
    if (x < 0.0) {  // initial function
      for (int i = 0; i < n(); ++i) out[i] = initial_[i];
      return;
    }
    const auto m = static_cast<std::int64_t>(x);
    const double s = x - static_cast<double>(m);
    if (m + 1 > newest_ || m < newest_ - mask_) {
      if (m == newest_ && s == 0.0 && newest_ >= 0) {  // exactly on the newest node
        const Node& last = nodes_[static_cast<std::size_t>(m & mask_)];
        for (int i = 0; i < n(); ++i) out[i] = last.value[i];
        return;
      }
      out_of_window(x);
    }
    const Node& a = nodes_[static_cast<std::size_t>(m & mask_)];
    const Node& b = nodes_[static_cast<std::size_t>((m + 1) & mask_)];
    // Cubic Hermite basis on [0, 1].
    const double s2 = s * s, r = 1.0 - s;
    const double h00 = (1.0 + 2.0 * s) * r * r;
    const double h10 = s * r * r * dt_;
    const double h01 = s2 * (3.0 - 2.0 * s);
    const double h11 = -s2 * r * dt_;
    for (int i = 0; i < n(); ++i)
      out[i] = h00 * a.value[i] + h10 * a.slope[i] + h01 * b.value[i] + h11 * b.slope[i];
  }

  std::int64_t newest() const { return newest_; }
  std::int64_t capacity() const { return mask_ + 1; }
  std::size_t bytes() const { return nodes_.size() * sizeof(Node); }

 private:
  [[noreturn]] void out_of_window(double x) const {
    throw std::logic_error(fmt::format(
        "HistoryBuffer: read at step {} outside the stored window [{}, {}] (capacity {})", x,
        std::max<std::int64_t>(0, newest_ - mask_), newest_, mask_ + 1));
  }

  std::vector<Node> nodes_;
  std::int64_t mask_ = 0;
  std::int64_t newest_ = -1;
  double dt_;
  double initial_[C];
  int n_ = C;
};

}  // namespace esv
