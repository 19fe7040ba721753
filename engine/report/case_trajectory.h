// One case of a campaign re-simulated for the report: its |ϑ̃_i(t)| against the envelope B_i(t)
// it was checked with (eq65a / eq81 / Theorem 2 forms, times checks.bound_scale), digested into
// time buckets small enough to plot, and the same case rerun at half the step so that every
// plotted figure comes with its numerical error (step halving).
//
// Bucket k covers [k w, (k+1) w) with w = horizon / buckets. Per bucket and coordinate it keeps
// the largest and smallest |ϑ̃_i|, the smallest B_i(t) and the smallest margin B_i(t) - |ϑ̃_i(t)|
// over the steps in it (from D_M on, where the check starts; NaN before), and the largest
// |ϑ̃_i(dt) - ϑ̃_i(dt/2)| at the times both runs share. Extremes, not samples: a plot of the
// buckets cannot hide a step where the margin was smaller.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/case.h"
#include "judge/evaluate_case.h"

namespace esv {

struct TrajectoryBucket {
  double t_begin = 0.0, t_end = 0.0;
  std::int64_t steps = 0;
  std::vector<double> max_abs, min_abs;  // |ϑ̃_i| over the bucket
  std::vector<double> min_bound;         // min B_i(t) (scaled), t >= D_M
  std::vector<double> min_margin;        // min B_i(t) - |ϑ̃_i(t)|, t >= D_M
  std::vector<double> halving_diff;      // max |ϑ̃_i(dt) - ϑ̃_i(dt/2)|; NaN: no half-step run
};

struct CaseTrajectory {
  std::int64_t id = -1;
  int n = 0;
  double dt = 0.0, D_M = 0.0, horizon = 0.0, bound_scale = 1.0;
  std::vector<double> omega;       // Ω_i (scaled), the ultimate bound
  std::vector<double> tail_start;  // T_i (Remark 2)
  std::vector<TrajectoryBucket> buckets;
  bool diverged = false;
  // Worst |ϑ̃_i|/B_i(t) over t >= D_M, and when, from this re-simulation (it must equal the
  // cases.csv row: the simulation is deterministic) and from the half-step run.
  double worst_ratio = 0.0, worst_time = 0.0;
  int worst_coordinate = -1;
  double worst_ratio_half_step = 0.0;
  double min_margin = 0.0, min_margin_half_step = 0.0;
  // Step halving over the whole run and over each tail [T_i, T_end], per coordinate.
  bool half_step_run = false;  // false for the sampled-data loop (exact between samples)
  std::vector<double> halving_max, halving_tail_max;
  // Every step in [zoom_begin, zoom_end] (around the worst time): t, then |ϑ̃_i| and B_i(t)
  // (NaN before D_M) for each i, so the plot can show where the envelope is nearest unbucketed.
  double zoom_begin = 0.0, zoom_end = 0.0;
  std::vector<double> zoom_t, zoom_abs, zoom_bound;  // n values per step in the last two
};

// Re-simulates `c` with the campaign's loop and envelope, then (continuous loop) at dt/2.
// zoom_center (s): the zoom window is zoom_center ± zoom_half_width, clipped to [0, horizon];
// NaN: no zoom.
CaseTrajectory trace_case(const CampaignContext& ctx, const Case& c, int buckets = 3000,
                          double zoom_center = std::numeric_limits<double>::quiet_NaN(),
                          double zoom_half_width = 0.0);

// CSV: a comment line per non-obvious fact, then one row per bucket: t_begin, t_end, steps, and
// per coordinate i: abs_max_i, abs_min_i, bound_min_i, omega_i, margin_min_i, halving_diff_i.
void write_trajectory_csv(const std::string& path, const CaseTrajectory& tr);
// CSV of the zoom window: t, then abs_i, bound_i per coordinate.
void write_zoom_csv(const std::string& path, const CaseTrajectory& tr);

}  // namespace esv
