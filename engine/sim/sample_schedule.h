// The event schedule of the sampled-data loop (docs/theory.md §1b), one copy for the scalar
// SampledLoop and the batched lanes (whose cases share the loop, hence the schedule):
//   samples s_p = p·h, h = ε/2^n, p = 0..last;
//   channel i's updates at t_p^i = s_p + D_i, p >= q_i (eq55c), where q_i is the first p with
//   t_p^i >= D_M (the switch-on; 0 before it).
// At sample p channel i's latest update is the one of sample m = p - lag_i, made offset_i before
// s_p; its slope waits in a ring of pending slopes (ring_size, a power of two) until then.
// Always inlined: the batched kernels' copies must not be shared with baseline code
// (tests/kernel_objects.sh).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "sim/loop_spec.h"

namespace esv {

template <int C>
struct SampleSchedule {
  double h = 0.0;  // the sample period
  std::int64_t last = 0;
  std::int64_t lag[C] = {}, first[C] = {};
  double offset[C] = {};
  std::int64_t ring_size = 2;

  [[gnu::always_inline]] SampleSchedule(const LoopSpec& loop, int n) : h(sample_period(loop)) {
    last = static_cast<std::int64_t>(std::floor(loop.horizon / h + 1e-9));
    const double d_max = estimator_start(loop);
    std::int64_t deepest = 0;
    for (int i = 0; i < n && i < C; ++i) {
      const double r = loop.input_delays(i) / h;
      // Tolerance: D_i that is a whole number of sample periods up to rounding counts as one.
      lag[i] = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil(r - 1e-9)));
      offset[i] = std::max(0.0, static_cast<double>(lag[i]) * h - loop.input_delays(i));
      first[i] = std::max<std::int64_t>(
          0, static_cast<std::int64_t>(std::ceil((d_max - loop.input_delays(i)) / h - 1e-9)));
      deepest = std::max(deepest, lag[i]);
    }
    while (ring_size < deepest + 2) ring_size *= 2;
  }
  // The time of sample p.
  [[gnu::always_inline]] double time(std::int64_t p) const { return static_cast<double>(p) * h; }
};

}  // namespace esv
