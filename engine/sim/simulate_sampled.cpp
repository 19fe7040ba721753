// The sampled loop for every n, compiled once (sim/simulate.h says why).
#include "sim/sampled_loop.h"
#include "sim/simulate_loops.h"

namespace esv::detail {

SimResult run_sampled_loop(const LoopSpec& loop, const Case& c, StepSink* sink, int n) {
  return run_for_dimension<SampledLoop>(loop, c, sink, n);
}

}  // namespace esv::detail
