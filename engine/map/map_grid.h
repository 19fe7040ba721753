// MapGrid: the design of a map — which points — kept apart from what each point computes
// (map_point.h). One or two axes, each `KEY=LO:HI:N` (linear) or `KEY=LO:HI:N:log` (geometric;
// LO and HI of one sign), N >= 2, both ends included exactly. Point p = ix + Nx * iy.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/campaign_spec.h"
#include "map/map_key.h"

namespace esv::map {

inline constexpr int kMaxAxisPoints = 10000;
inline constexpr std::int64_t kMaxGridPoints = 100000;
inline constexpr double kMaxAxisMagnitude = 1e100;  // |LO|, |HI|

struct MapAxis {
  std::string text;  // as given, e.g. "algorithm.epsilon=0.05:2:24"
  MapKey key;
  double lo = 0, hi = 0;
  int count = 0;
  bool log = false;
  std::vector<double> values;  // lo .. hi
  // Grid spacing at entry k: |values[k+1] - values[k]| (the last entry: the one before it).
  double spacing(int k) const;
};

struct MapGrid {
  std::vector<MapAxis> axes;  // 1 or 2
  std::int64_t size() const;
  int nx() const { return axes[0].count; }
  int ny() const { return axes.size() > 1 ? axes[1].count : 1; }
  // The campaign at point p: base with every axis' key set to its value.
  CampaignSpec point_spec(const CampaignSpec& base, std::int64_t p) const;
  double x(std::int64_t p) const { return axes[0].values[static_cast<std::size_t>(p % nx())]; }
  double y(std::int64_t p) const;  // NaN for a 1-D grid
  // One line naming the design (identity of a resumable folder).
  std::string identity() const;
};

// Parses "KEY=LO:HI:N[:log]" against the campaign; `option` ("--x", "--y") names it in errors.
// Throws InputError for a malformed text, an unknown key, N < 2 or N > kMaxAxisPoints, LO == HI,
// |LO| > |HI| (the range runs away from 0: the points are seeded by index), a log axis through
// zero, or an end outside the key's valid values or beyond kMaxAxisMagnitude.
MapAxis parse_axis(const std::string& text, const CampaignSpec& spec, const std::string& option);

// The grid of 1-2 axes; also checks the conditions between keys at every point (h_m <= h_M,
// σ̄ > σ̄0, two axes on one key). Throws InputError.
MapGrid make_grid(std::vector<MapAxis> axes, const CampaignSpec& spec);

// Seed of point p's cases: a SplitMix64 mix of (campaign seed, p), so every point has its own
// independent cases and a map is reproducible from the campaign seed for any thread count.
std::uint64_t point_seed(std::uint64_t campaign_seed, std::int64_t p);

}  // namespace esv::map
