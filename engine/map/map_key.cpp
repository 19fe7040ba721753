#include "map/map_key.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/edit_distance.h"
#include "core/input_error.h"

namespace esv::map {

namespace {

struct KeyEntry {
  const char* name;
  KeyField field;
  bool vector;
};

constexpr KeyEntry kKeys[] = {
    {"algorithm.epsilon", KeyField::Epsilon, false},
    {"algorithm.gains", KeyField::Gains, true},
    {"algorithm.amplitudes", KeyField::Amplitudes, true},
    {"plant.output_delay", KeyField::OutputDelay, false},
    {"plant.input_delays", KeyField::InputDelays, true},
    {"plant.mu", KeyField::Mu, false},
    {"plant.kappa", KeyField::Kappa, false},
    {"plant.Q_M", KeyField::QM, false},
    {"plant.h_m", KeyField::HLow, false},
    {"plant.h_M", KeyField::HHigh, false},
    {"guarantee.sigma0", KeyField::Sigma0, true},
    {"guarantee.sigma", KeyField::Sigma, true},
};

Eigen::VectorXd* vector_of(CampaignSpec& s, KeyField f) {
  switch (f) {
    case KeyField::Gains:
      return &s.algorithm.gains;
    case KeyField::Amplitudes:
      return &s.algorithm.amplitudes;
    case KeyField::InputDelays:
      return &s.plant.input_delays;
    case KeyField::Sigma0:
      return &s.guarantee.sigma0;
    case KeyField::Sigma:
      return &s.guarantee.sigma;
    default:
      return nullptr;
  }
}

// The corollaries keep H̄ = ±(h_m + h_M)/2 and κ = (h_M - h_m)/2 (io/campaign_file.cpp).
void refresh_curvature(CampaignSpec& s) {
  const double sign = s.plant.extremum == Extremum::Minimum ? 1.0 : -1.0;
  s.plant.H_bar = Eigen::MatrixXd::Constant(1, 1, sign * 0.5 * (s.plant.h_m + s.plant.h_M));
  s.plant.kappa = 0.5 * (s.plant.h_M - s.plant.h_m);
}

}  // namespace

std::vector<std::string> known_key_names() {
  std::vector<std::string> names;
  for (const auto& k : kKeys) names.emplace_back(k.name);
  return names;
}

MapKey resolve_key(const std::string& path, const CampaignSpec& spec, const std::string& option) {
  MapKey key;
  key.path = path;
  std::string base = path;
  if (!base.empty() && base.back() == '*') {
    key.mode = VectorMode::Scale;
    base.pop_back();
  } else if (const auto open = base.find('['); open != std::string::npos) {
    if (base.back() != ']')
      throw InputError(option, path, "malformed index: write name[i] (1-based), name[*] or name*");
    const std::string inside = base.substr(open + 1, base.size() - open - 2);
    base = base.substr(0, open);
    if (inside == "*") {
      key.mode = VectorMode::All;
    } else {
      int i = 0;
      std::size_t used = 0;
      try {
        i = std::stoi(inside, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != inside.size())
        throw InputError(option, path, "malformed index \"" + inside + "\": an integer from 1");
      key.mode = VectorMode::Entry;
      key.index = i - 1;
    }
  }
  const KeyEntry* entry = nullptr;
  for (const auto& k : kKeys)
    if (base == k.name) entry = &k;
  if (!entry) {
    std::string best;
    int best_d = 1 << 30;
    for (const auto& k : kKeys) {
      const int d = static_cast<int>(edit_distance(base, k.name));
      if (d < best_d) best_d = d, best = k.name;
    }
    const std::string hint =
        best_d <= std::max<int>(3, static_cast<int>(base.size()) / 3)
            ? " (did you mean " + best + "?)"
            : " (known: " + fmt::format("{}", fmt::join(known_key_names(), ", ")) + ")";
    throw InputError(option, path, "unknown map key" + hint);
  }
  key.field = entry->field;
  const int n = static_cast<int>(spec.algorithm.gains.size());
  if (!entry->vector) {
    if (key.mode != VectorMode::Scalar)
      throw InputError(option, path, std::string(entry->name) + " is a scalar: no index or *");
  } else {
    if (key.mode == VectorMode::Scalar) key.mode = VectorMode::All;  // bare name: every entry
    if (key.mode == VectorMode::Entry && (key.index < 0 || key.index >= n))
      throw InputError(
          option, path,
          fmt::format("index {} is outside 1..{} (1-based channel index)", key.index + 1, n));
  }
  const Theorem th = spec.guarantee.theorem;
  const bool sampled = is_sampled(th), corollary = is_one_dimensional(th);
  if ((key.field == KeyField::OutputDelay || key.field == KeyField::Mu) && sampled)
    throw InputError(
        option, path,
        fmt::format("{} has no output delay or delay perturbation (sampled data)", to_string(th)));
  if (key.field == KeyField::Kappa && corollary)
    throw InputError(option, path, "the corollaries use plant.h_m and plant.h_M, not kappa");
  if ((key.field == KeyField::HLow || key.field == KeyField::HHigh) && !corollary)
    throw InputError(option, path, "only for the 1-D corollaries: the theorems use plant.kappa");
  return key;
}

std::optional<std::string> MapKey::invalid_value(const CampaignSpec& spec, double v) const {
  if (!std::isfinite(v)) return fmt::format("value {} is not finite", v);
  if (mode == VectorMode::Scale)
    return v > 0 ? std::nullopt
                 : std::optional<std::string>(
                       fmt::format("a scale factor must be > 0 (keeps the signs), got {}", v));
  switch (field) {
    case KeyField::Epsilon:
    case KeyField::OutputDelay:
    case KeyField::InputDelays:
    case KeyField::HLow:
    case KeyField::Sigma0:
    case KeyField::Sigma:
      if (!(v > 0)) return fmt::format("must be > 0, got {}", v);
      break;
    case KeyField::Mu:
    case KeyField::Kappa:
    case KeyField::QM:
    case KeyField::HHigh:
      if (!(v >= 0)) return fmt::format("must be >= 0, got {}", v);
      break;
    case KeyField::Gains:
    case KeyField::Amplitudes:
      if (v == 0) return "must be non-zero";
      break;
  }
  (void)spec;
  return std::nullopt;
}

void MapKey::apply(CampaignSpec& s, double v) const {
  switch (field) {
    case KeyField::Epsilon:
      s.algorithm.epsilon = v;
      s.algorithm.q.reset();
      return;
    case KeyField::OutputDelay:
      s.plant.output_delay = v;
      return;
    case KeyField::Mu:
      s.plant.mu = v;
      return;
    case KeyField::Kappa:
      s.plant.kappa = v;
      return;
    case KeyField::QM:
      s.plant.Q_M = v;
      return;
    case KeyField::HLow:
      s.plant.h_m = v;
      refresh_curvature(s);
      return;
    case KeyField::HHigh:
      s.plant.h_M = v;
      refresh_curvature(s);
      return;
    default:
      break;
  }
  Eigen::VectorXd& x = *vector_of(s, field);
  switch (mode) {
    case VectorMode::Entry:
      x(index) = v;
      break;
    case VectorMode::All:
      x.setConstant(v);
      break;
    case VectorMode::Scale:
      x *= v;
      break;
    case VectorMode::Scalar:
      break;
  }
}

}  // namespace esv::map
