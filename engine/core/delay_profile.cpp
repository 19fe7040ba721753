#include "core/delay_profile.h"

#include <Random123/philox.h>
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/dither.h"
#include "core/input_error.h"

namespace esv {

namespace {
constexpr double kTwoPi = 6.283185307179586476925;
// Named stream of the switching profile, so other users of the same seed (the case sampler)
// draw from disjoint counters.
constexpr std::uint32_t kSwitchingStream = 0x44656c61u;  // "Dela"
}  // namespace

DelayProfile::DelayProfile(const DelayProfileSpec& spec, double rho, double step,
                           const std::string& file) {
  auto fail = [&](const std::string& key, const std::string& why) {
    throw InputError(file, "simulation.delay." + key, why);
  };
  const int k = static_cast<int>(spec.kind);
  if (k < static_cast<int>(DelayProfileKind::None) ||
      k > static_cast<int>(DelayProfileKind::Pieces))
    fail("kind", "unknown delay profile kind");
  if (!std::isfinite(rho) || rho < 0) fail("kind", "rho = mu*epsilon must be finite and >= 0");
  if (!std::isfinite(spec.amplitude) || std::abs(spec.amplitude) > 1.0)
    fail("amplitude", "must be a finite fraction of rho in [-1, 1]");
  kind_ = spec.kind;
  level_ = rho * spec.amplitude;
  bound_ = kind_ == DelayProfileKind::None ? 0.0 : std::abs(level_);
  switch (kind_) {
    case DelayProfileKind::None:
    case DelayProfileKind::Constant:
      break;
    case DelayProfileKind::Sine:
    case DelayProfileKind::Square:
      if (!std::isfinite(spec.nu) || spec.nu < 0) fail("nu", "must be finite and >= 0");
      if (!std::isfinite(spec.phi)) fail("phi", "must be finite");
      nu_turns_ = spec.nu / kTwoPi;
      phi_turns_ = spec.phi / kTwoPi;
      break;
    case DelayProfileKind::Switching: {
      double lo = spec.min_dwell;
      if (!std::isfinite(lo) || lo < 0) fail("min_dwell", "must be finite and >= 0");
      if (lo == 0) lo = step;
      if (!std::isfinite(lo) || lo <= 0) fail("min_dwell", "0 needs a positive step");
      if (!std::isfinite(spec.max_dwell) || spec.max_dwell < lo)
        fail("max_dwell", "must be finite and >= min_dwell (or the step when min_dwell = 0)");
      cell_length_ = 0.5 * (lo + spec.max_dwell);
      inv_cell_length_ = 1.0 / cell_length_;
      offset_range_ = 0.5 * (spec.max_dwell - lo);
      extremes_ = spec.levels == SwitchingLevels::Extremes;
      seed_ = spec.seed;
      level_ = std::abs(level_);
      break;
    }
    case DelayProfileKind::MultiSine: {
      const std::size_t m = spec.coefficients.size();
      if (spec.frequencies.size() != m || spec.phases.size() != m)
        fail("coefficients", "coefficients, frequencies and phases must have one length");
      if (m > kMaxTerms) fail("coefficients", "at most 16 sines");
      double sum = 0.0;
      for (std::size_t j = 0; j < m; ++j) {
        if (!std::isfinite(spec.coefficients[j])) fail("coefficients", "must be finite");
        if (!std::isfinite(spec.frequencies[j]) || spec.frequencies[j] < 0)
          fail("frequencies", "must be finite and >= 0");
        if (!std::isfinite(spec.phases[j])) fail("phases", "must be finite");
        sum += std::abs(spec.coefficients[j]);
        coef_.push_back(level_ * spec.coefficients[j]);
        nu_k_.push_back(spec.frequencies[j] / kTwoPi);
        phi_k_.push_back(spec.phases[j] / kTwoPi);
      }
      if (sum > 1.0 + 1e-12) fail("coefficients", "sum of |c_k| must be <= 1 (|dD| <= rho)");
      bound_ = std::abs(level_) * std::min(sum, 1.0);
      break;
    }
    case DelayProfileKind::Pieces: {
      if (!std::isfinite(spec.period) || spec.period <= 0) fail("period", "must be finite and > 0");
      if (!std::isfinite(spec.phi)) fail("phi", "must be finite");
      if (spec.breaks.empty() || spec.breaks.size() != spec.piece_levels.size())
        fail("breaks", "breaks and piece_levels must be non-empty and of one length");
      if (spec.breaks.size() > kMaxPieces) fail("breaks", "at most 64 pieces");
      double top = 0.0;
      for (std::size_t j = 0; j < spec.breaks.size(); ++j) {
        const double b = spec.breaks[j];
        if (!(b >= 0.0 && b < 1.0) || (j > 0 && !(b > spec.breaks[j - 1])))
          fail("breaks", "must ascend strictly in [0, 1)");
        const double v = spec.piece_levels[j];
        if (!std::isfinite(v) || std::abs(v) > 1.0) fail("piece_levels", "must lie in [-1, 1]");
        top = std::max(top, std::abs(v));
        piece_level_.push_back(level_ * v);
      }
      inv_period_ = 1.0 / spec.period;
      phi_turns_ = spec.phi / kTwoPi;
      for (double b : spec.breaks) breaks_.push_back(b);
      bound_ = std::abs(level_) * top;
      break;
    }
  }
}

double DelayProfile::multisine(double t) const {
  double s = 0.0;
  for (std::size_t j = 0; j < coef_.size(); ++j)
    s += coef_[j] * sin_turns(nu_k_[j] * t + phi_k_[j]);
  return s;
}

// The level of the piece holding fraction f = frac(t / period + φ_turns) of the period.
double DelayProfile::pieces(double t) const {
  const double u = t * inv_period_ + phi_turns_;
  const double f = u - floor_exact(u);
  // j: the breaks at or before f; none (before breaks_[0]): the last level (wrap-around).
  const auto j = static_cast<std::size_t>(std::upper_bound(breaks_.begin(), breaks_.end(), f) -
                                          breaks_.begin());
  return piece_level_[j == 0 ? breaks_.size() - 1 : j - 1];
}

double slowest_period(const DelayProfileSpec& spec) {
  switch (spec.kind) {
    case DelayProfileKind::Sine:
    case DelayProfileKind::Square:
      return spec.nu > 0 ? kTwoPi / spec.nu : 0.0;
    case DelayProfileKind::Switching:
      return 2.0 * spec.max_dwell;
    case DelayProfileKind::MultiSine: {
      double slowest = 0.0;
      for (std::size_t k = 0; k < spec.frequencies.size(); ++k)
        if (spec.frequencies[k] > 0 && k < spec.coefficients.size() && spec.coefficients[k] != 0)
          slowest = std::max(slowest, kTwoPi / spec.frequencies[k]);
      return slowest;
    }
    case DelayProfileKind::Pieces:
      return spec.period;
    default:
      return 0.0;
  }
}

double delay_jumps(const DelayProfileSpec& spec, double horizon, double step) {
  if (spec.amplitude == 0.0 || !(horizon > 0)) return 0.0;
  switch (spec.kind) {
    case DelayProfileKind::Square:
      return spec.nu > 0 ? spec.nu * horizon / (0.5 * kTwoPi) + 1.0 : 0.0;
    case DelayProfileKind::Switching: {
      const double lo = spec.min_dwell > 0 ? spec.min_dwell : step;
      const double cell = 0.5 * (lo + spec.max_dwell);
      return cell > 0 ? horizon / cell + 1.0 : INFINITY;
    }
    case DelayProfileKind::Pieces:
      return spec.period > 0
                 ? static_cast<double>(spec.breaks.size()) * (horizon / spec.period + 1.0)
                 : INFINITY;
    default:
      return 0.0;
  }
}

const char* delay_rate_key(const DelayProfileSpec& spec) {
  switch (spec.kind) {
    case DelayProfileKind::Switching:
      return "min_dwell";
    case DelayProfileKind::MultiSine:
      return "frequencies";
    case DelayProfileKind::Pieces:
      return "period";
    default:
      return "nu";
  }
}

void check_delay_resolution(const DelayProfileSpec& spec, double horizon, const std::string& file,
                            const std::string& prefix) {
  if (!(horizon > 0) || !std::isfinite(horizon)) return;  // the horizon's own check names it
  const auto turns_ok = [](double turns) { return std::abs(turns) <= kMaxDelayTurns; };
  const auto fail = [&](const char* key, double value, const char* unit, double turns) {
    throw InputError(file, prefix + key,
                     fmt::format("{:g} {} takes {:.3g} turns over the horizon of {:g} s, more "
                                 "than the 2^40 a double resolves: too fast to simulate",
                                 value, unit, turns, horizon));
  };
  switch (spec.kind) {
    case DelayProfileKind::Sine:
    case DelayProfileKind::Square:
      if (!turns_ok(spec.nu / kTwoPi * horizon))
        fail("nu", spec.nu, "rad/s", spec.nu / kTwoPi * horizon);
      if (!turns_ok(spec.phi / kTwoPi)) fail("phi", spec.phi, "rad", spec.phi / kTwoPi);
      break;
    case DelayProfileKind::MultiSine:
      for (const double nu : spec.frequencies)
        if (!turns_ok(nu / kTwoPi * horizon))
          fail("frequencies", nu, "rad/s", nu / kTwoPi * horizon);
      for (const double phi : spec.phases)
        if (!turns_ok(phi / kTwoPi)) fail("phases", phi, "rad", phi / kTwoPi);
      break;
    case DelayProfileKind::Pieces:
      if (!turns_ok(horizon / spec.period)) fail("period", spec.period, "s", horizon / spec.period);
      if (!turns_ok(spec.phi / kTwoPi)) fail("phi", spec.phi, "rad", spec.phi / kTwoPi);
      break;
    case DelayProfileKind::Switching:
      if (spec.max_dwell > 0 && !turns_ok(horizon / spec.max_dwell))
        fail("max_dwell", spec.max_dwell, "s", horizon / spec.max_dwell);
      break;
    default:
      break;
  }
}

double DelayProfile::sine(double t) const {
  return level_ * sin_turns(nu_turns_ * t + phi_turns_);  // ρ A sin(ν t + φ)
}

double DelayProfile::square(double t) const {
  return level_ * square_wave(nu_turns_ * t + phi_turns_);  // ρ A sq((ν t + φ) / 2π)
}

// Switching profile, counter-based so it can be evaluated at any t in O(1): time is cut into
// cells of length L = (min_dwell + max_dwell)/2; cell c holds one switch at c·L + u_c with
// u_c ∈ [0, (max_dwell - min_dwell)/2] and the level that follows it. Consecutive switches are
// then L - u_c + u_(c+1) ∈ [min_dwell, max_dwell] apart. (u_c, level_c) come from Philox4x32-10
// keyed by the seed, counter (c, stream), so the same seed gives the same profile.
DelayProfile::Cell DelayProfile::cell(std::int64_t c) const {
  using Rng = r123::Philox4x32;
  const auto uc = static_cast<std::uint64_t>(c);
  Rng::ctr_type ctr = {
      {static_cast<std::uint32_t>(uc), static_cast<std::uint32_t>(uc >> 32), kSwitchingStream, 0u}};
  Rng::key_type key = {
      {static_cast<std::uint32_t>(seed_), static_cast<std::uint32_t>(seed_ >> 32)}};
  const Rng::ctr_type r = Rng()(ctr, key);
  // 53-bit uniforms in [0, 1).
  const double u0 =
      static_cast<double>((static_cast<std::uint64_t>(r[0]) << 21) ^ (r[1] >> 11)) * 0x1p-53;
  const double u1 =
      static_cast<double>((static_cast<std::uint64_t>(r[2]) << 21) ^ (r[3] >> 11)) * 0x1p-53;
  Cell out;
  out.index = c;
  out.switch_time = static_cast<double>(c) * cell_length_ + u0 * offset_range_;
  out.after = extremes_ ? (u1 < 0.5 ? -level_ : level_) : level_ * (2.0 * u1 - 1.0);
  return out;
}

// Cell c from the cache (slot c mod 4: the cells a reader moving forward in time needs at once,
// c - 1 .. c + 1, never share a slot), computed on a miss.
const DelayProfile::Cell& DelayProfile::cached_cell(std::int64_t c) {
  Cell& slot = cells_[static_cast<std::size_t>(c & 3)];
  if (slot.index != c) slot = cell(c);
  return slot;
}

double DelayProfile::switching(double t) {
  const auto c = static_cast<std::int64_t>(floor_exact(t * inv_cell_length_));
  const Cell& now = cached_cell(c);
  return t >= now.switch_time ? now.after : cached_cell(c - 1).after;
}

double DelayProfile::next_jump_after(double s) {
  switch (kind_) {
    case DelayProfileKind::Square: {
      if (nu_turns_ == 0.0 || level_ == 0.0) break;
      // Jumps where ν_turns t + φ_turns is a multiple of 1/2.
      double h = floor_exact(2.0 * (nu_turns_ * s + phi_turns_)) + 1.0;
      double t = (0.5 * h - phi_turns_) / nu_turns_;
      while (!(t > s)) t = (0.5 * (++h) - phi_turns_) / nu_turns_;
      return t;
    }
    case DelayProfileKind::Switching: {
      if (level_ == 0.0) break;
      const auto c = static_cast<std::int64_t>(floor_exact(s * inv_cell_length_));
      const double t = cached_cell(c).switch_time;
      return t > s ? t : cached_cell(c + 1).switch_time;
    }
    case DelayProfileKind::Pieces: {
      if (level_ == 0.0) break;
      // Breaks at t = (c + b_k - φ_turns) · period for whole c.
      const double period = 1.0 / inv_period_;
      const double u = s * inv_period_ + phi_turns_;
      double c = floor_exact(u) - 1.0;
      for (int round = 0; round < 4; ++round, c += 1.0)
        for (double b : breaks_) {
          const double t = (c + b - phi_turns_) * period;
          if (t > s) return t;
        }
      break;
    }
    default:
      break;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace esv
