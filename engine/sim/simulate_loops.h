// The scalar loops behind simulate() (sim/simulate.h), one function per loop kind, each compiled
// in its own file for every n (1..kMaxSimDimension and kDynamicDim): the two files build in
// parallel.
#pragma once

#include <utility>

#include "sim/loop_spec.h"
#include "sim/sim_dimension.h"
#include "sim/simulate.h"
#include "sim/step_view.h"

namespace esv::detail {

// n: 1..kMaxSimDimension, or kDynamicDim (0 < loop.n <= kMaxDynamicDim, checked by the caller).
SimResult run_continuous_loop(const LoopSpec& loop, const Case& c, StepSink* sink, int n);
SimResult run_sampled_loop(const LoopSpec& loop, const Case& c, StepSink* sink, int n);

// Loop<N> for N = n (1..kMaxSimDimension), else Loop<kDynamicDim>: what each of the two files
// instantiates for its loop.
template <template <int> class Loop>
SimResult run_for_dimension(const LoopSpec& loop, const Case& c, StepSink* sink, int n) {
  const auto run = [&]<int N>() {
    return sink ? Loop<N>(loop, c).run(*sink) : Loop<N>(loop, c).run();
  };
  return [&]<int... Ns>(std::integer_sequence<int, Ns...>) {
    SimResult r;
    const bool fixed =
        ((n == Ns + 1 ? (r = run.template operator()<Ns + 1>(), true) : false) || ...);
    return fixed ? r : run.template operator()<kDynamicDim>();
  }
  (std::make_integer_sequence<int, kMaxSimDimension>{});
}

}  // namespace esv::detail
