// The continuous loop for every n, compiled once (sim/simulate.h says why).
#include "sim/continuous_loop.h"
#include "sim/simulate_loops.h"

namespace esv::detail {

SimResult run_continuous_loop(const LoopSpec& loop, const Case& c, StepSink* sink, int n) {
  return run_for_dimension<ContinuousLoop>(loop, c, sink, n);
}

}  // namespace esv::detail
