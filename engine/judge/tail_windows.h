// TailWindows: the simulation observer of a map case. Per channel i it keeps, from D_M on,
//   m1_i = max |ϑ̃_i| over the previous window [T - 2w, T - w),
//   m2_i = max |ϑ̃_i| over the last window     [T - w, T],
//   peak_i = max |ϑ̃_i| over [D_M, T],
// with w = (T - D_M) / kTailWindows. classify_case() turns them into an outcome (map_case.h).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "control/interruption.h"
#include "sim/step_view.h"

namespace esv::map {

inline constexpr double kTailWindows = 5.0;  // the last fifth of [D_M, T] is the tail

class TailWindows {
 public:
  TailWindows(int n, double d_m, double horizon)
      : d_m_(d_m),
        w_((horizon - d_m) / kTailWindows),
        t1_(horizon - 2 * w_),
        t2_(horizon - w_),
        m1_(n, 0.0),
        m2_(n, 0.0),
        peak_(n, 0.0) {}

  void operator()(const StepView& s) {
    throw_if_cases_aborted();  // a second SIGINT (control/interruption.h)
    if (s.t < d_m_) return;
    const int n = static_cast<int>(m1_.size());
    for (int i = 0; i < n; ++i) {
      double a = std::abs(s.vartheta_err[static_cast<std::size_t>(i)]);
      if (std::isnan(a)) a = INFINITY, nonfinite_ = true;
      peak_[i] = std::max(peak_[i], a);
      if (s.t >= t2_)
        m2_[i] = std::max(m2_[i], a);
      else if (s.t >= t1_)
        m1_[i] = std::max(m1_[i], a);
    }
  }

  double window() const { return w_; }
  const std::vector<double>& previous() const { return m1_; }
  const std::vector<double>& last() const { return m2_; }
  const std::vector<double>& peak() const { return peak_; }
  bool saw_nonfinite() const { return nonfinite_; }

 private:
  double d_m_, w_, t1_, t2_;
  std::vector<double> m1_, m2_, peak_;
  bool nonfinite_ = false;
};

}  // namespace esv::map
