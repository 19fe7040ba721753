// simulate(loop, case, observers...): runs one case of the ES loop and streams every step to the
// observers (callables taking a StepView; see step_view.h), storing no trajectory. Which loop:
// loop.kind (make_loop_spec picks it from guarantee.theorem and algorithm.dither). The state is
// templated on n, so the hot loop has fixed-size arrays, no heap traffic and inlined observers;
// n > kMaxSimDimension runs the same template with N = kDynamicDim (sim/sim_dimension.h), n <= 32.
#pragma once

#include <fmt/core.h>

#include <utility>

#include "core/input_error.h"
#include "sim/continuous_loop.h"
#include "sim/loop_spec.h"
#include "sim/sampled_loop.h"
#include "sim/step_view.h"

namespace esv {

inline constexpr int kMaxSimDimension = 8;

namespace detail {
template <int N, class... Obs>
SimResult simulate_n(const LoopSpec& loop, const Case& c, Obs&... obs) {
  if (loop.kind == LoopKind::SampledSquare) return SampledLoop<N>(loop, c).run(obs...);
  return ContinuousLoop<N>(loop, c).run(obs...);
}

template <int N, class... Obs>
SimResult dispatch(const LoopSpec& loop, const Case& c, Obs&... obs) {
  if constexpr (N > kMaxSimDimension) {
    if (loop.n > kMaxDynamicDim)
      throw InputError(
          loop.file, "algorithm.gains",
          fmt::format("n = {} exceeds the simulator's limit {}", loop.n, kMaxDynamicDim));
    return simulate_n<kDynamicDim>(loop, c, obs...);
  } else {
    if (loop.n == N) return simulate_n<N>(loop, c, obs...);
    return dispatch<N + 1>(loop, c, obs...);
  }
}
}  // namespace detail

template <class... Obs>
SimResult simulate(const LoopSpec& loop, const Case& c, Obs&&... obs) {
  validate(loop, c);
  return detail::dispatch<1>(loop, c, obs...);
}

// The run-time-n variant at any n <= kMaxDynamicDim (what n > kMaxSimDimension gets): for tests
// that compare it with the fixed-size loops, and for timing it.
template <class... Obs>
SimResult simulate_dynamic(const LoopSpec& loop, const Case& c, Obs&&... obs) {
  validate(loop, c);
  if (loop.n > kMaxDynamicDim)
    throw InputError(
        loop.file, "algorithm.gains",
        fmt::format("n = {} exceeds the simulator's limit {}", loop.n, kMaxDynamicDim));
  return detail::simulate_n<kDynamicDim>(loop, c, obs...);
}

}  // namespace esv
