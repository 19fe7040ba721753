// The scalar loops behind simulate() (sim/simulate.h), one function per loop kind, each compiled
// in its own file for every n (1..kMaxSimDimension and kDynamicDim): the two files build in
// parallel.
#pragma once

#include "sim/loop_spec.h"
#include "sim/simulate.h"
#include "sim/step_view.h"

namespace esv::detail {

// n: 1..kMaxSimDimension, or kDynamicDim (0 < loop.n <= kMaxDynamicDim, checked by the caller).
SimResult run_continuous_loop(const LoopSpec& loop, const Case& c, StepSink* sink, int n);
SimResult run_sampled_loop(const LoopSpec& loop, const Case& c, StepSink* sink, int n);

}  // namespace esv::detail
