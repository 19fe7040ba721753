// `esv simulate --time-kernel K`: times the simulation kernels on the nominal case alone, without
// the command's start-up (campaign parsing, the guarantee computation, writing the trajectory),
// so that the time per case can be set against a peer solver's time per case (bench/peers/).
#pragma once

#include <nlohmann/json.hpp>

#include "core/case.h"
#include "sim/batched_kernel.h"
#include "sim/loop_spec.h"

namespace esv::cli {

struct KernelTimingOptions {
  int copies = 8;   // lane copies of the case in one simulate_batched() call (8 = one full batch)
  int repeats = 5;  // timed calls of each kernel; the median is reported
  const BatchedKernel* kernel = nullptr;  // the lanes timed (null: default_batched_kernel())
};

// Runs simulate_batched(loop, `copies` copies of c) and the scalar simulate(loop, c), both bare
// (no observer), `repeats` times each after one untimed warm-up call, and returns wall and
// thread-CPU times: per call and per case (batch time / copies), medians, plus the steps taken.
nlohmann::json time_kernels(const LoopSpec& loop, const Case& c, const KernelTimingOptions& o);

}  // namespace esv::cli
