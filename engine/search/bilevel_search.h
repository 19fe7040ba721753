// The bilevel worst-case search of the asymptotic amplitude (docs/falsify.md "Bilevel search"):
// CMA-ES over the finite-dimensional part of the assumed set and, for each of its candidates,
// the inner worst ΔD computed from the loop's linear response (search/worst_delay.h) instead of
// searched within a family.
//
// The outer coordinates: Q* and ΔH (or h for the 1-D corollaries), the part of SearchSpace's
// plant box that moves the lim sup. θ* and θ̂0 are left out: the loop in ϑ̃ depends on θ̂ - θ*
// only, and the lim sup not on the start (each candidate starts at θ̂0 = θ*).
// Outer candidates, in order: the campaign's nominal plant, the corners of the outer box (up to
// 3 coordinates), then CMA-ES from the box's centre (step 0.3), each scored by
// max_i (its ΔD*_i's last-period max) / UB_i with a cheap kernel (16 bins, no polish, no
// remainders). At the best: the full bracket (64 bins, polish, remainders).
// Deterministic in (ctx, options): the same for any thread count.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

#include "judge/evaluate_case.h"
#include "search/falsify.h"
#include "search/worst_delay.h"
#include "sim/batched_kernel.h"

namespace esv {

struct BilevelOptions {
  std::int64_t budget = 2000;  // simulations of the outer search (the final bracket's beside)
  std::uint64_t seed = 1;
  int threads = 1;
  int outer_bins = 16, bins = 64, polish = 48;
  KernelChoice kernel = choose_kernel("auto");  // the linear response's pulses (scalar or lanes)
  const std::atomic<bool>* stop = nullptr;
  std::function<void(std::int64_t)> tick;  // after every outer candidate, with its simulations
};

struct BilevelOutcome {
  bool found = false;
  double best_value = NAN;  // max_i lower_i / UB_i of the final bracket (converged lower ends)
  WorstDelayBracket bracket;
  std::int64_t outer_candidates = 0;
  std::int64_t simulations = 0;   // all, the final bracket's included
  std::vector<TracePoint> trace;  // the outer scores' best so far
  bool interrupted = false;
};

// Throws InputError for the sampled-data loop (no ΔD) or a horizon too short for the kernel.
BilevelOutcome bilevel_search(const CampaignContext& ctx, const BilevelOptions& options);

// The value of a bracket: max_i lower_i / UB_i (NaN when no lower end).
double bracket_value(const WorstDelayBracket& b);

}  // namespace esv
