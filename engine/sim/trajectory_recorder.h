// Observers that ship with the simulator: a decimating CSV trajectory recorder, and the pair of
// observers behind `--audit` (keep θ̃ on a coarse run, compare a half-step rerun against it).
#pragma once

#include <cmath>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "sim/step_view.h"

namespace esv {

// CSV: t, theta_hat_1..n, theta_err_1..n, vartheta_err_1..n, y; every stride-th step.
class TrajectoryRecorder {
 public:
  static constexpr bool needs_output = true;
  TrajectoryRecorder(std::ostream& out, int n, std::int64_t stride);
  ~TrajectoryRecorder();  // flushes
  TrajectoryRecorder(const TrajectoryRecorder&) = delete;
  TrajectoryRecorder& operator=(const TrajectoryRecorder&) = delete;

  void operator()(const StepView& v) {
    if (count_++ % stride_ == 0) write(v);
  }
  void flush();
  std::int64_t rows() const { return rows_; }

 private:
  void write(const StepView& v);
  std::ostream& out_;
  std::int64_t stride_, count_ = 0, rows_ = 0;
  std::string buffer_;
};

// Keeps θ̃ at the times origin + m·spacing (m integer, to 1e-6 of the spacing): the same instants
// in a run and in its half-step rerun. Memory: horizon/spacing · n doubles.
struct ErrorTrace {
  double origin = 0.0, spacing = 1.0;
  std::vector<double> t, err;
  void operator()(const StepView& v) {
    const double x = (v.t - origin) / spacing;
    if (std::abs(x - std::round(x)) > 1e-6) return;
    t.push_back(v.t);
    err.insert(err.end(), v.theta_err.begin(), v.theta_err.end());
  }
};

struct TraceDifference {
  double max_abs = 0.0;     // largest |θ̃_a - θ̃_b| over the shared times
  std::size_t matched = 0;  // how many times both traces hold
};

// Compares two traces at the times they share (equal to 1e-9 of `tolerance_time`).
TraceDifference compare_traces(const ErrorTrace& a, const ErrorTrace& b, double tolerance_time);

}  // namespace esv
