// The views of up to kBatchedStepBlock consecutive steps of one batch, with their storage: the
// kernels write each step here (no call) and the block goes to the observer in one virtual call
// when it is full and after each batch (batched_kernel_body.h).
#pragma once

#include <cstdint>
#include <limits>
#include <span>

#include "sim/batched_step_view.h"

namespace esv {

template <int N, int W>
class StepBlock {
 public:
  // Every view's fields but t, live and first_case are fixed (its slot of data_), and y stays NaN
  // unless the kernel writes it (want_y): next() then stores three words, not the whole view.
  explicit StepBlock(BatchObserver& obs) : obs_(obs) {
    for (int k = 0; k < kBatchedStepBlock; ++k) {
      double* at = data_[k];
      for (int l = 0; l < W; ++l) at[3 * N * W + l] = std::numeric_limits<double>::quiet_NaN();
      views_[k] = BatchedStepView{0.0, N, 0u, 0, at, at + N * W, at + 2 * N * W, at + 3 * N * W, W};
    }
  }
  StepBlock(const StepBlock&) = delete;  // the views point into this block's data_
  StepBlock& operator=(const StepBlock&) = delete;

  // The next step's view (time t, live lanes, the batch's first case), and where its fields go:
  // theta_hat, theta_err, vartheta_err [N * W] and y [W] (left NaN when not written).
  void next(double t, std::uint32_t live, std::int64_t first_case, double*& theta_hat,
            double*& theta_err, double*& vartheta_err, double*& y) {
    if (count_ == kBatchedStepBlock) [[unlikely]]
      flush();
    double* at = data_[count_];
    theta_hat = at, theta_err = at + N * W, vartheta_err = at + 2 * N * W, y = at + 3 * N * W;
    BatchedStepView& v = views_[count_++];
    v.t = t, v.live = live, v.first_case = first_case;
  }
  void flush() {
    if (count_ == 0) return;
    obs_.observe(std::span<const BatchedStepView>(views_, static_cast<std::size_t>(count_)));
    count_ = 0;
  }

 private:
  BatchObserver& obs_;
  int count_ = 0;
  BatchedStepView views_[kBatchedStepBlock];
  alignas(64) double data_[kBatchedStepBlock][(3 * N + 1) * W];
};

}  // namespace esv
