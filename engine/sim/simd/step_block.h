// The views of up to kBatchedStepBlock consecutive steps of one batch, with their storage: the
// kernels write each step here (no call) and the block goes to the observer in one virtual call
// when it is full and after each batch (batched_kernel_body.h).
#pragma once

#include <cstdint>
#include <limits>
#include <span>

#include "sim/batched_step_view.h"
#include "sim/simd/kernel_target.h"

namespace esv::inline ESV_KERNEL_NAMESPACE {

template <int N, int W>
class StepBlock {
 public:
  // Every view's fields but t, live and first_case are fixed (its slot of data_), and y stays NaN
  // unless the kernel writes it (want_y): next() then stores three words, not the whole view.
  // u_identity: the loop's U is the identity, so ϑ̃ = θ̃ bit for bit on every live lane (finite
  // values: 1 e_i + 0 e_j = e_i): each view's vartheta_err is its theta_err, and next() hands out
  // no vartheta_err (null) for the kernel to skip the product.
  explicit StepBlock(BatchObserver& obs, bool u_identity = false)
      : obs_(obs), u_identity_(u_identity) {
    for (int k = 0; k < kBatchedStepBlock; ++k) {
      double* at = data_[k];
      for (int l = 0; l < W; ++l) at[3 * N * W + l] = std::numeric_limits<double>::quiet_NaN();
      double* verr = u_identity ? at + N * W : at + 2 * N * W;
      views_[k] = BatchedStepView{0.0, N, 0u, 0, at, at + N * W, verr, at + 3 * N * W, W};
    }
  }
  StepBlock(const StepBlock&) = delete;  // the views point into this block's data_
  StepBlock& operator=(const StepBlock&) = delete;

  // The next step's view (time t, live lanes, the batch's first case), and where its fields go:
  // theta_hat, theta_err, vartheta_err [N * W] (null when U is the identity) and y [W] (left NaN
  // when not written).
  void next(double t, std::uint32_t live, std::int64_t first_case, double*& theta_hat,
            double*& theta_err, double*& vartheta_err, double*& y) {
    if (count_ == kBatchedStepBlock) [[unlikely]]
      flush();
    double* at = data_[count_];
    theta_hat = at, theta_err = at + N * W, y = at + 3 * N * W;
    vartheta_err = u_identity_ ? nullptr : at + 2 * N * W;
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
  bool u_identity_;
  int count_ = 0;
  BatchedStepView views_[kBatchedStepBlock];
  alignas(64) double data_[kBatchedStepBlock][(3 * N + 1) * W];
};

}  // namespace esv::inline ESV_KERNEL_NAMESPACE
