// What the batched simulator hands its observers: views of all lanes of a batch at one step
// (structure of arrays), delivered in blocks of consecutive steps through one virtual call
// (BatchObserver), and an adapter that turns a view into the scalar StepView of each lane's case,
// so the observers written for simulate() (step_view.h) run unchanged.
#pragma once

#include <cstdint>
#include <span>

#include "sim/step_view.h"

namespace esv {

namespace batch {
inline constexpr int kMaxLanes = 8;  // the widest kernel's lanes (AVX-512: 8 doubles)
}

// One step of a batch of up to `lanes` cases (lanes: the kernel's width, 2, 4 or 8). Arrays are
// lane-minor: component i of lane l is field[i * lanes + l]. Valid during the call only.
struct BatchedStepView {
  double t;
  int n;
  std::uint32_t live;       // bit l: lane l holds a case that has not diverged
  std::int64_t first_case;  // lane l simulates cases[first_case + l] of the span
  const double* theta_hat;
  const double* theta_err;
  const double* vartheta_err;
  const double* y;  // [lanes]; NaN unless the observer needs_output (continuous loop)
  int lanes;

  bool is_live(int lane) const { return (live >> lane) & 1u; }
  double at(const double* field, int i, int lane) const { return field[i * lanes + lane]; }
};

// The batched kernels' observer: called with blocks of consecutive steps of one batch, in time
// order (a block never spans two batches). The kernel buffers the views of up to
// kBatchedStepBlock steps and makes one call per block, so that no call interrupts its loop
// (every vector register is caller-saved: a call per step made it spill its state).
inline constexpr int kBatchedStepBlock = 32;
class BatchObserver {
 public:
  virtual ~BatchObserver() = default;
  // Whether the views must carry y (the continuous kernel computes it only then).
  virtual bool needs_output() const { return false; }
  virtual void observe(std::span<const BatchedStepView> steps) = 0;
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
class PerCaseObservers final : public BatchObserver {
 public:
  explicit PerCaseObservers(std::span<Obs> observers) : observers_(observers) {}
  bool needs_output() const override { return esv::needs_output<Obs>(); }
  void observe(std::span<const BatchedStepView> steps) override {
    LaneStepBuffer<N> buf;
    for (const BatchedStepView& b : steps)
      for (int l = 0; l < b.lanes; ++l)
        if (b.is_live(l)) observers_[static_cast<std::size_t>(b.first_case + l)](buf.view(b, l));
  }

 private:
  std::span<Obs> observers_;
};

}  // namespace esv
