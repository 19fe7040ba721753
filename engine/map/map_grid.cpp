#include "map/map_grid.h"

#include <fmt/core.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "core/input_error.h"

namespace esv::map {

namespace {

double parse_number(const std::string& s, const std::string& option, const std::string& text,
                    const char* what) {
  if (s.empty())
    throw InputError(option, text, fmt::format("{} is empty (KEY=LO:HI:N[:log])", what));
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v))
    throw InputError(option, text, fmt::format("{} \"{}\" is not a finite number", what, s));
  return v;
}

std::vector<std::string> split(const std::string& s, char c) {
  std::vector<std::string> parts;
  std::size_t from = 0;
  for (;;) {
    const auto at = s.find(c, from);
    parts.push_back(s.substr(from, at == std::string::npos ? std::string::npos : at - from));
    if (at == std::string::npos) return parts;
    from = at + 1;
  }
}

bool same_target(const MapKey& a, const MapKey& b) {
  if (a.field != b.field) return false;
  if (a.mode == VectorMode::Entry && b.mode == VectorMode::Entry) return a.index == b.index;
  return true;
}

}  // namespace

double MapAxis::spacing(int k) const {
  if (count < 2) return 0.0;
  const int j = k + 1 < count ? k : k - 1;
  return std::abs(values[static_cast<std::size_t>(j + 1)] - values[static_cast<std::size_t>(j)]);
}

MapAxis parse_axis(const std::string& text, const CampaignSpec& spec, const std::string& option) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(option, text, "malformed: expected KEY=LO:HI:N or KEY=LO:HI:N:log");
  MapAxis a;
  a.text = text;
  a.key = resolve_key(text.substr(0, eq), spec, option);
  const auto parts = split(text.substr(eq + 1), ':');
  if (parts.size() != 3 && parts.size() != 4)
    throw InputError(option, text, "malformed range: expected LO:HI:N or LO:HI:N:log");
  a.lo = parse_number(parts[0], option, text, "LO");
  a.hi = parse_number(parts[1], option, text, "HI");
  {
    char* end = nullptr;
    errno = 0;
    const long n = std::strtol(parts[2].c_str(), &end, 10);
    if (parts[2].empty() || end != parts[2].c_str() + parts[2].size() || errno == ERANGE)
      throw InputError(option, text, fmt::format("N \"{}\" is not an integer", parts[2]));
    if (n < 2) throw InputError(option, text, fmt::format("N = {} must be >= 2", n));
    if (n > kMaxAxisPoints)
      throw InputError(option, text, fmt::format("N = {} exceeds {}", n, kMaxAxisPoints));
    a.count = static_cast<int>(n);
  }
  if (parts.size() == 4) {
    if (parts[3] != "log" && parts[3] != "lin")
      throw InputError(option, text, fmt::format("spacing \"{}\" must be log or lin", parts[3]));
    a.log = parts[3] == "log";
  }
  if (a.lo == a.hi) throw InputError(option, text, "LO and HI are equal");
  // Point k's cases are seeded by k (map_grid.h point_seed): the same values in the other order
  // would get other cases, hence another map. One order: away from 0 (ascending for the positive
  // keys; -0.001 to -0.1 for negative gains).
  if (std::abs(a.lo) > std::abs(a.hi))
    throw InputError(option, text,
                     fmt::format("LO = {:g} is farther from 0 than HI = {:g}: give the range "
                                 "ascending (away from 0)",
                                 a.lo, a.hi));
  // By sign, not by the product: 1e-300 * 1e-299 underflows to 0.
  const bool one_sign = (a.lo > 0 && a.hi > 0) || (a.lo < 0 && a.hi < 0);
  if (a.log && !one_sign)
    throw InputError(option, text, "a log axis needs LO and HI of one sign, neither 0");
  for (const double end : {a.lo, a.hi}) {
    if (const auto why = a.key.invalid_value(spec, end))
      throw InputError(option, text, fmt::format("{} = {}: {}", a.key.path, end, *why));
    // The analysis multiplies keys together (rho = mu eps, squared gains, ...): beyond 1e100 a
    // product overflows and the failure would surface far from the value that caused it.
    if (!(std::abs(end) <= kMaxAxisMagnitude))
      throw InputError(option, text,
                       fmt::format("{} = {:g}: beyond the largest magnitude a map sweeps ({:g})",
                                   a.key.path, end, kMaxAxisMagnitude));
  }
  // Non-zero keys (gains, amplitudes): a linear axis must not pass through 0.
  if (!one_sign && a.key.invalid_value(spec, 0.0))
    throw InputError(option, text,
                     fmt::format("{}: the range passes through 0: {}", a.key.path,
                                 *a.key.invalid_value(spec, 0.0)));
  a.values.resize(static_cast<std::size_t>(a.count));
  const double last = a.count - 1;
  for (int k = 0; k < a.count; ++k) {
    const double f = k / last;
    double v;
    if (a.log) {
      const double s = a.lo > 0 ? 1.0 : -1.0;
      v = s * std::exp(std::log(s * a.lo) + f * (std::log(s * a.hi) - std::log(s * a.lo)));
    } else {
      v = a.lo + f * (a.hi - a.lo);
    }
    a.values[static_cast<std::size_t>(k)] = k == 0 ? a.lo : k == a.count - 1 ? a.hi : v;
  }
  return a;
}

std::int64_t MapGrid::size() const {
  return static_cast<std::int64_t>(nx()) * static_cast<std::int64_t>(ny());
}

double MapGrid::y(std::int64_t p) const {
  if (axes.size() < 2) return NAN;
  return axes[1].values[static_cast<std::size_t>(p / nx())];
}

CampaignSpec MapGrid::point_spec(const CampaignSpec& base, std::int64_t p) const {
  CampaignSpec s = base;
  axes[0].key.apply(s, x(p));
  if (axes.size() > 1) axes[1].key.apply(s, y(p));
  return s;
}

std::string MapGrid::identity() const {
  std::string s;
  for (const auto& a : axes) {
    if (!s.empty()) s += " ";
    s += a.text;
  }
  return s;
}

MapGrid make_grid(std::vector<MapAxis> axes, const CampaignSpec& spec) {
  MapGrid g;
  g.axes = std::move(axes);
  if (g.axes.empty() || g.axes.size() > 2)
    throw InputError("--x", "", "a map has one or two axes (--x, --y)");
  if (g.axes.size() == 2 && same_target(g.axes[0].key, g.axes[1].key))
    throw InputError("--y", g.axes[1].key.path,
                     "sets the same campaign value as --x " + g.axes[0].key.path);
  if (g.size() > kMaxGridPoints)
    throw InputError("--y", g.identity(),
                     fmt::format("{} grid points exceed {}", g.size(), kMaxGridPoints));
  // Conditions between keys, checked at every point (they are linear, but a point is cheap).
  for (std::int64_t p = 0; p < g.size(); ++p) {
    const CampaignSpec s = g.point_spec(spec, p);
    const std::string where = g.axes.size() > 1 ? "--y" : "--x";
    const std::string at = g.axes.size() > 1 ? fmt::format("at ({}, {})", g.x(p), g.y(p))
                                             : fmt::format("at {}", g.x(p));
    if (is_one_dimensional(s.guarantee.theorem) && s.plant.h_M < s.plant.h_m)
      throw InputError(
          where, g.identity(),
          fmt::format("{}: plant.h_M = {} is below plant.h_m = {}", at, s.plant.h_M, s.plant.h_m));
    for (Eigen::Index i = 0; i < s.guarantee.sigma.size(); ++i)
      if (!(s.guarantee.sigma(i) > s.guarantee.sigma0(i)))
        throw InputError(where, g.identity(),
                         fmt::format("{}: guarantee.sigma[{}] = {} must exceed sigma0 = {}", at,
                                     i + 1, s.guarantee.sigma(i), s.guarantee.sigma0(i)));
    for (Eigen::Index i = 0; i < s.algorithm.gains.size(); ++i)
      if (s.algorithm.gains(i) == 0 || s.algorithm.amplitudes(i) == 0 ||
          !(s.plant.input_delays(i) > 0))
        throw InputError(where, g.identity(), at + ": a gain, amplitude or delay became 0");
  }
  return g;
}

std::uint64_t point_seed(std::uint64_t campaign_seed, std::int64_t p) {
  // SplitMix64 (Steele, Lea, Flood 2014) of seed + golden-ratio multiple of (p + 1).
  std::uint64_t z = campaign_seed + 0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(p) + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace esv::map
