#include "sim/work_estimate.h"

#include <cmath>

namespace esv {

namespace {

double next_power_of_two(double x) {
  double cap = 2;
  while (cap < x && cap < 1e300) cap *= 2;
  return cap;
}

}  // namespace

CaseWorkEstimate estimate_case_work(const LoopSpec& loop) {
  CaseWorkEstimate w;
  const double n = loop.n;
  const double step = loop.kind == LoopKind::SampledSquare ? sample_period(loop) : loop.dt;
  if (!(step > 0) || !std::isfinite(loop.horizon)) {
    w.steps = w.history_bytes = w.recording_bytes = INFINITY;
    return w;
  }
  w.steps = std::ceil(loop.horizon / step);
  // The ring covers the deepest delay (hermite_ring.h history_nodes, sample_schedule.h pending
  // slopes), rounded up to a power of two; an interval holds four Hermite coefficients per
  // coordinate.
  const double deepest = (loop.input_delays.size() ? loop.input_delays.maxCoeff() : 0.0) +
                         loop.output_delay + loop.rho;
  w.history_bytes = next_power_of_two(std::ceil(deepest / step) + 4) * 4.0 * n * sizeof(double);
  // The batched kernel's outputs ring (sim/loop_spec.h shared_output): one y per half step over
  // the spread of the input delays, per lane.
  if (const SharedOutput shared = shared_output(loop); shared.shared)
    w.outputs_bytes = static_cast<double>(shared.slots) * sizeof(double);
  w.recording_bytes = w.steps * (n + 1) * sizeof(double);
  // t, θ̂_i, θ̃_i, ϑ̃_i, y at up to 24 characters each (17 significant digits, sign, exponent).
  w.csv_row_bytes = (2 + 3 * n) * 24.0;
  return w;
}

}  // namespace esv
