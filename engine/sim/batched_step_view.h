// What the batched simulator hands its observers at every step: one view of all lanes
// (structure of arrays), and an adapter that turns it into the scalar StepView of each lane's
// case, so the observers written for simulate() (step_view.h) run unchanged on the fly.
#pragma once

#include <cstdint>
#include <span>

#include "sim/batched_lanes.h"
#include "sim/step_view.h"

namespace esv {

// One step of a batch of up to batch::kLanes cases. Arrays are lane-minor: component i of
// lane l is field[i * batch::kLanes + l]. Valid during the call only.
struct BatchedStepView {
  double t;
  int n;
  std::uint32_t live;       // bit l: lane l holds a case that has not diverged
  std::int64_t first_case;  // lane l simulates cases[first_case + l] of the span
  const double* theta_hat;
  const double* theta_err;
  const double* vartheta_err;
  const double* y;  // [kLanes]; NaN unless some observer needs_output (continuous loop)

  bool is_live(int lane) const { return (live >> lane) & 1u; }
  double at(const double* field, int i, int lane) const { return field[i * batch::kLanes + lane]; }
};

// Scratch for one lane's StepView (the scalar view wants contiguous spans).
template <int N>
struct LaneStepBuffer {
  double theta_hat[N], theta_err[N], vartheta_err[N];

  StepView view(const BatchedStepView& b, int lane) {
    for (int i = 0; i < N; ++i) {
      theta_hat[i] = b.at(b.theta_hat, i, lane);
      theta_err[i] = b.at(b.theta_err, i, lane);
      vartheta_err[i] = b.at(b.vartheta_err, i, lane);
    }
    return StepView{b.t, std::span<const double>(theta_hat, N),
                    std::span<const double>(theta_err, N), std::span<const double>(vartheta_err, N),
                    b.y[lane]};
  }
};

// observers[c] sees case c's StepView at every step, as simulate(loop, cases[c], observers[c])
// would show it (same times; values equal to rounding).
template <int N, class Obs>
struct PerCaseObservers {
  static constexpr bool needs_output = esv::needs_output<Obs>();
  std::span<Obs> observers;

  void operator()(const BatchedStepView& b) {
    LaneStepBuffer<N> buf;
    for (int l = 0; l < batch::kLanes; ++l)
      if (b.is_live(l)) observers[static_cast<std::size_t>(b.first_case + l)](buf.view(b, l));
  }
};

}  // namespace esv
