// Limits on the work, memory and disk one command may take, checked from estimates before any
// simulation starts (README "Limits"). Each refusal is an InputError naming the key that sets the
// cost, the estimate and the limit; `--allow-large` lifts them all.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/campaign_spec.h"
#include "sim/loop_spec.h"

namespace esv {

struct WorkLimits {
  double steps_per_case = 1e9;                         // ~1 min per case at 60 ns per step
  double history_bytes = 1024.0 * 1024 * 1024;         // one case's delay history ring
  double recording_bytes = 4.0 * 1024 * 1024 * 1024;   // an audited case's coarse trajectory
  double trajectory_bytes = 4.0 * 1024 * 1024 * 1024;  // `esv simulate`'s trajectory.csv
  double cases_per_run = 1e8;                          // ids one run plans and tracks
  double case_steps_per_run = 2e12;                    // ~17 h on 2 cores at 60 ns per step
  double results_bytes = 16.0 * 1024 * 1024 * 1024;    // cases.csv of one run
};

inline constexpr WorkLimits kWorkLimits{};

// The default size of `esv simulate`'s trajectory.csv: a file a person can open.
inline constexpr double kDefaultTrajectoryBytes = 20.0 * 1024 * 1024;

// The stride `esv simulate` records at when neither the file nor the command line sets one: every
// step while trajectory.csv stays within kDefaultTrajectoryBytes, else the smallest stride that
// fits it.
std::int64_t default_trajectory_stride(const LoopSpec& loop);

// `esv simulate`: one case (and its dt/2 rerun with `audit`), its trajectory at `stride`. The
// jumps of `delay` (the case's ΔD; none: not counted) count as steps, and a ΔD too fast to
// evaluate (core/delay_profile.h check_delay_resolution) is refused whatever `allow_large` says;
// enforce_run_limits, enforce_search_limits and enforce_map_limits do the same with their ΔD.
void enforce_simulate_limits(const LoopSpec& loop, std::int64_t stride, bool audit,
                             bool allow_large, const DelayProfileSpec* delay = nullptr);

// `esv run` (one process or all MPI ranks together): `cases` ids of `spec` at `loop`, with the
// nominal ΔD's jumps.
void enforce_run_limits(const CampaignSpec& spec, const LoopSpec& loop, std::int64_t cases,
                        bool allow_large);

// What a search's count of simulations is made of, for its refusal: the option that sets it, the
// product in words ("3 seeds x (2 + 2000 x 5 objectives)") and how to make it smaller.
struct SearchCost {
  std::string key, product, reduce;
};

// `esv falsify`: `simulations` of `spec`'s loop. A double: the count is a product of user numbers,
// which an integer could wrap past the limit.
void enforce_search_limits(const CampaignSpec& spec, const LoopSpec& loop, double simulations,
                           const SearchCost& cost, bool allow_large);

// `esv map`: `cases` sampled cases at every grid point still to run, point k simulated with
// `loops[k]` (the points that are not simulated are left out). `at[k]` names the point in the
// message, e.g. "point 3 (algorithm.epsilon = 0.01)". Each point also reruns one case at dt/2, and
// runs `search_per_point` simulations of the worst-case search (0: none); a refusal of the
// search's cost names --search. `delay`: the campaign's nominal ΔD, whose jumps count as steps.
void enforce_map_limits(const std::string& file, const std::vector<const LoopSpec*>& loops,
                        const std::vector<std::string>& at, std::int64_t cases,
                        std::int64_t search_per_point, bool allow_large,
                        const DelayProfileSpec* delay = nullptr);

}  // namespace esv
