#include "sim/simulate.h"

#include <fmt/core.h>

#include "core/input_error.h"
#include "sim/sim_dimension.h"
#include "sim/simulate_loops.h"

namespace esv {

namespace {
SimResult run_loop(const LoopSpec& loop, const Case& c, StepSink* sink, int n) {
  if (loop.kind == LoopKind::SampledSquare) return detail::run_sampled_loop(loop, c, sink, n);
  return detail::run_continuous_loop(loop, c, sink, n);
}
void check_dimension(const LoopSpec& loop) {
  if (loop.n > kMaxDynamicDim)
    throw InputError(
        loop.file, "algorithm.gains",
        fmt::format("n = {} exceeds the simulator's limit {}", loop.n, kMaxDynamicDim));
}
}  // namespace

SimResult simulate_with(const LoopSpec& loop, const Case& c, StepSink* sink) {
  validate(loop, c);
  if (loop.n > kMaxSimDimension) {
    check_dimension(loop);
    return run_loop(loop, c, sink, kDynamicDim);
  }
  return run_loop(loop, c, sink, loop.n);
}

SimResult simulate_dynamic_with(const LoopSpec& loop, const Case& c, StepSink* sink) {
  validate(loop, c);
  check_dimension(loop);
  return run_loop(loop, c, sink, kDynamicDim);
}

}  // namespace esv
