// What one simulation of a loop will cost, estimated from the LoopSpec before it starts: steps,
// the memory of its history ring, and what a recorder of every step (the dt/2 audit's coarse
// trajectory, `esv simulate`'s CSV) would hold. Used to refuse work beyond the documented limits
// (work_limits.h) instead of running out of memory or disk half-way.
#pragma once

#include <cstdint>

#include "sim/loop_spec.h"

namespace esv {

struct CaseWorkEstimate {
  double steps = 0;            // integration steps (continuous) or samples (sampled-data)
  double history_bytes = 0;    // the delay history ring of one case
  double outputs_bytes = 0;    // the batched kernel's outputs ring, per lane (0: not shared)
  double recording_bytes = 0;  // one double per coordinate and step, plus the time (audit)
  double csv_row_bytes = 0;    // one trajectory.csv row of `esv simulate`
};

CaseWorkEstimate estimate_case_work(const LoopSpec& loop);

}  // namespace esv
