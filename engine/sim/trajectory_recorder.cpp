#include "sim/trajectory_recorder.h"

#include <fmt/format.h>

#include <cmath>
#include <iterator>

namespace esv {

TrajectoryRecorder::TrajectoryRecorder(std::ostream& out, int n, std::int64_t stride)
    : out_(out), stride_(stride < 1 ? 1 : stride) {
  buffer_ += "t";
  for (const char* name : {"theta_hat", "theta_err", "vartheta_err"})
    for (int i = 1; i <= n; ++i) fmt::format_to(std::back_inserter(buffer_), ",{}_{}", name, i);
  buffer_ += ",y\n";
}

TrajectoryRecorder::~TrajectoryRecorder() { flush(); }

void TrajectoryRecorder::write(const StepView& v) {
  auto it = std::back_inserter(buffer_);
  fmt::format_to(it, "{:.12g}", v.t);
  for (auto span : {v.theta_hat, v.theta_err, v.vartheta_err})
    for (double x : span) fmt::format_to(it, ",{:.12g}", x);
  fmt::format_to(it, ",{:.12g}\n", v.y);
  ++rows_;
  if (buffer_.size() > (1u << 16)) flush();
}

void TrajectoryRecorder::flush() {
  out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  out_.flush();
  buffer_.clear();
}

TraceDifference compare_traces(const ErrorTrace& a, const ErrorTrace& b, double tolerance_time) {
  TraceDifference d;
  const std::size_t n = a.t.empty() ? 0 : a.err.size() / a.t.size();
  const double tol = 1e-9 * tolerance_time;
  std::size_t j = 0;
  for (std::size_t i = 0; i < a.t.size(); ++i) {
    while (j < b.t.size() && b.t[j] < a.t[i] - tol) ++j;
    if (j == b.t.size()) break;
    if (std::abs(b.t[j] - a.t[i]) > tol) continue;
    ++d.matched;
    for (std::size_t k = 0; k < n; ++k)
      d.max_abs = std::max(d.max_abs, std::abs(b.err[j * n + k] - a.err[i * n + k]));
  }
  return d;
}

}  // namespace esv
