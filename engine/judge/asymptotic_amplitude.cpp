#include "judge/asymptotic_amplitude.h"

#include <algorithm>

namespace esv {

const char* to_string(AmplitudeStatus s) {
  switch (s) {
    case AmplitudeStatus::None:
      return "none";
    case AmplitudeStatus::Converged:
      return "converged";
    case AmplitudeStatus::Short:
      return "unconverged-short";
    case AmplitudeStatus::Transient:
      return "unconverged-transient";
    case AmplitudeStatus::Drift:
      return "unconverged-drift";
  }
  return "?";
}

bool parse_amplitude_status(const std::string& s, AmplitudeStatus& out) {
  for (auto st : {AmplitudeStatus::None, AmplitudeStatus::Converged, AmplitudeStatus::Short,
                  AmplitudeStatus::Transient, AmplitudeStatus::Drift})
    if (s == to_string(st)) {
      out = st;
      return true;
    }
  return false;
}

AmplitudeEstimate estimate_asymptotic_amplitude(std::span<const double> maxima, double t_start,
                                                double window, double tail_start, double tail_max,
                                                double delta, double slowest_period,
                                                const AmplitudeSettings& o) {
  AmplitudeEstimate e;
  if (!(window > 0) || !(delta > 0) || std::isnan(tail_max) || maxima.empty()) return e;
  const double length = std::max(1.0 / delta, o.periods * std::max(0.0, slowest_period));
  const auto j = static_cast<std::size_t>(std::ceil(length / window)) + 1;
  e.window_length = static_cast<double>(j - 1) * window;
  const std::size_t k = maxima.size();
  e.status = AmplitudeStatus::Short;
  if (k < 2 * j) return e;
  const std::size_t first = k - j, previous = k - 2 * j;
  e.window_start = t_start + static_cast<double>(first) * window;
  e.window_max = *std::max_element(maxima.begin() + static_cast<long>(first), maxima.end());
  e.previous_max = *std::max_element(maxima.begin() + static_cast<long>(previous),
                                     maxima.begin() + static_cast<long>(first));
  if (t_start + static_cast<double>(previous) * window < tail_start) return e;  // (a)
  e.transient = tail_max * std::exp(-delta * (e.window_start - tail_start));
  if (!std::isfinite(e.window_max) || !(e.transient < o.transient_fraction * e.window_max)) {
    e.status = AmplitudeStatus::Transient;  // (b)
    return e;
  }
  if (!(std::abs(e.previous_max - e.window_max) <= o.agreement * e.window_max)) {
    e.status = AmplitudeStatus::Drift;  // (c)
    return e;
  }
  e.status = AmplitudeStatus::Converged;
  e.value = e.window_max;
  return e;
}

}  // namespace esv
