// The continuous loop for every n, compiled once (sim/simulate.h says why).
#include <utility>

#include "sim/continuous_loop.h"
#include "sim/sim_dimension.h"
#include "sim/simulate_loops.h"

namespace esv::detail {

namespace {
template <int N>
SimResult run_n(const LoopSpec& loop, const Case& c, StepSink* sink) {
  if (sink) return ContinuousLoop<N>(loop, c).run(*sink);
  return ContinuousLoop<N>(loop, c).run();
}
template <int... Ns>
SimResult run_fixed(const LoopSpec& loop, const Case& c, StepSink* sink, int n,
                    std::integer_sequence<int, Ns...>) {
  SimResult r;
  const bool found = ((n == Ns + 1 ? (r = run_n<Ns + 1>(loop, c, sink), true) : false) || ...);
  return found ? r : run_n<kDynamicDim>(loop, c, sink);
}
}  // namespace

SimResult run_continuous_loop(const LoopSpec& loop, const Case& c, StepSink* sink, int n) {
  return run_fixed(loop, c, sink, n, std::make_integer_sequence<int, kMaxSimDimension>{});
}

}  // namespace esv::detail
