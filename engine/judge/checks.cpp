#include "judge/checks.h"

#include <stdexcept>
#include <vector>

#include "sample/stats.h"

namespace esv {

DecayFit::DecayFit(int n, double t_start, double window)
    : n_(n), t_start_(t_start), window_(window), max_(n) {
  if (!(window > 0)) throw std::invalid_argument("DecayFit: window must be > 0");
}

void DecayFit::locate(double d) {
  const auto k = static_cast<std::size_t>(std::floor(d / window_));
  while (mid_.size() <= k) {
    mid_.push_back(t_start_ + (static_cast<double>(mid_.size()) + 0.5) * window_);
    for (auto& m : max_) m.push_back(0.0);
  }
  k_ = k;
  k_from_ = d;
  k_until_ = (static_cast<double>(k) + 1.0) * window_ * (1.0 - 1e-12);
}

double DecayFit::rate(int i, double floor, double plateau_factor) const {
  const auto& m = max_[i];
  if (m.size() < 3) return std::numeric_limits<double>::quiet_NaN();
  // The last window may be partial; the one before it is the settled level.
  const double plateau = m[m.size() - 2];
  const double threshold = std::max(floor, plateau_factor * plateau);
  std::size_t end = 0;
  while (end < m.size() && m[end] >= threshold) ++end;
  std::vector<double> excess(end);
  for (std::size_t k = 0; k < end; ++k) excess[k] = m[k] - plateau;
  return fit_decay_rate(std::span(mid_.data(), end), excess);
}

}  // namespace esv
