#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "core/delay_profile.h"
#include "core/input_error.h"

using esv::DelayProfile;
using esv::DelayProfileKind;
using esv::DelayProfileSpec;

namespace {
DelayProfileSpec spec_of(DelayProfileKind kind) {
  DelayProfileSpec s;
  s.kind = kind;
  s.nu = 25.1327;  // near ω_1 of Example 3.2: resonant profiles must be reachable
  s.phi = 1.5707963;
  s.min_dwell = 0.0;
  s.max_dwell = 0.05;
  s.seed = 42;
  return s;
}
}  // namespace

TEST_CASE("delay profiles stay within ±ρ and reach it", "[delay]") {
  const double rho = 1.25e-3, step = 1e-3;
  for (auto kind : {DelayProfileKind::None, DelayProfileKind::Constant, DelayProfileKind::Sine,
                    DelayProfileKind::Square, DelayProfileKind::Switching}) {
    for (auto levels : {esv::SwitchingLevels::Interval, esv::SwitchingLevels::Extremes}) {
      auto s = spec_of(kind);
      s.levels = levels;
      DelayProfile p(s, rho, step);
      double lo = 0, hi = 0;
      for (int i = -2000; i < 200000; ++i) {
        const double v = p(i * 7.3e-4);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      INFO(esv::to_string(kind));
      CHECK(hi <= rho);
      CHECK(lo >= -rho);
      CHECK(p.bound() <= rho);
      if (kind == DelayProfileKind::Constant) CHECK(hi == rho);
      if (kind == DelayProfileKind::Sine || kind == DelayProfileKind::Square ||
          kind == DelayProfileKind::Switching) {
        CHECK(hi > 0.95 * rho);
        CHECK(lo < -0.95 * rho);
      }
      if (kind == DelayProfileKind::None) CHECK((lo == 0 && hi == 0));
    }
  }
}

TEST_CASE("switching profile: same seed same profile, any evaluation order", "[delay]") {
  const double rho = 1e-3, step = 2e-3;
  auto s = spec_of(DelayProfileKind::Switching);
  DelayProfile a(s, rho, step), b(s, rho, step);
  std::vector<double> ts;
  for (int i = 0; i < 5000; ++i) ts.push_back(i * 1.1e-3);
  std::vector<double> forward;
  for (double t : ts) forward.push_back(a(t));
  for (int i = static_cast<int>(ts.size()) - 1; i >= 0; --i) CHECK(b(ts[i]) == forward[i]);
  for (int i = 0; i < 5000; i += 97) CHECK(DelayProfile(s, rho, step)(ts[i]) == forward[i]);
  s.seed = 43;
  DelayProfile c(s, rho, step);
  int same = 0;
  for (std::size_t i = 0; i < ts.size(); ++i) same += c(ts[i]) == forward[i];
  CHECK(same < static_cast<int>(ts.size()) / 10);
}

TEST_CASE("switching profile: dwell times within [min_dwell (or one step), max_dwell]", "[delay]") {
  const double rho = 1e-3, step = 1e-3, probe = 1e-5;
  for (double min_dwell : {0.0, 0.02}) {
    auto s = spec_of(DelayProfileKind::Switching);
    s.min_dwell = min_dwell;
    s.max_dwell = 0.1;
    DelayProfile p(s, rho, step);
    const double lo = min_dwell > 0 ? min_dwell : step;
    double last_switch = 0, prev = p(0.0), shortest = 1e9, longest = 0;
    int switches = 0;
    for (int i = 1; i < 2000000; ++i) {
      const double t = i * probe, v = p(t);
      if (v != prev) {
        if (switches > 0) {
          shortest = std::min(shortest, t - last_switch);
          longest = std::max(longest, t - last_switch);
        }
        last_switch = t;
        ++switches;
        prev = v;
      }
    }
    CHECK(switches > 100);
    CHECK(shortest >= lo - 2 * probe);
    CHECK(longest <= s.max_dwell + 2 * probe);
    CHECK(shortest < lo + 0.2 * (s.max_dwell - lo));  // short dwells do occur
  }
}

TEST_CASE("delay profile: bad specs are InputErrors", "[delay]") {
  auto s = spec_of(DelayProfileKind::Sine);
  s.amplitude = 1.5;
  CHECK_THROWS_AS(DelayProfile(s, 1e-3, 1e-3), esv::InputError);
  s = spec_of(DelayProfileKind::Switching);
  s.max_dwell = 0.0;
  CHECK_THROWS_AS(DelayProfile(s, 1e-3, 1e-3), esv::InputError);
  s = spec_of(DelayProfileKind::Sine);
  s.kind = static_cast<DelayProfileKind>(99);
  CHECK_THROWS_AS(DelayProfile(s, 1e-3, 1e-3), esv::InputError);
  s = spec_of(DelayProfileKind::Sine);
  s.nu = std::nan("");
  CHECK_THROWS_AS(DelayProfile(s, 1e-3, 1e-3), esv::InputError);
}
