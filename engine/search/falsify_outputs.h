// The files `esv falsify` writes in its results folder (docs/falsify.md "Output"): falsify.json,
// trace.csv, seeds.csv and every best case as a counterexample file; with --outside,
// outside.json and outside.csv. Each is written atomically (results/atomic_file.h); a folder
// that cannot be written is an InputError naming "--out".
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "judge/evaluate_case.h"
#include "search/bilevel_search.h"
#include "search/falsify.h"
#include "search/outside.h"

namespace esv {

// What the command ran with, as falsify.json records it.
struct FalsifyRunInfo {
  std::string campaign_file;
  std::int64_t budget = 0;
  std::uint64_t seed = 0;
  int restarts = 0, seeds = 0, threads = 1;
  std::string kernel;  // "scalar" or a batched implementation's name
};

// Writes DIR/name.json, the counterexample of e's judged case; returns its file name.
std::string save_falsify_case(const std::filesystem::path& dir, const std::string& name,
                              const CampaignSpec& spec, double epsilon, const Evaluation& e);

// falsify.json, trace.csv (the first seed's), seeds.csv (every seed) and the best cases of
// `runs` (seeds[k] is run k's seed); the computed worst ΔD beside the asymptotic objective.
// Cases found on the lanes are saved as the scalar loop judges them (replayed bitwise).
void write_falsify_outputs(const std::filesystem::path& dir, const CampaignContext& ctx,
                           const FalsifyRunInfo& info, const std::vector<FalsifyOutcome>& runs,
                           const std::vector<std::uint64_t>& seeds,
                           const std::optional<BilevelOutcome>& computed);

// What the search beyond the assumptions ran with, as outside.json records it.
struct OutsideRunInfo {
  std::string campaign_file;
  std::int64_t budget = 0;
  int steps = 0, bisections = 0;
  std::uint64_t seed = 0;
};

// outside.json and outside.csv of the sweeps.
void write_outside_outputs(const std::filesystem::path& dir, const CampaignSpec& spec,
                           const OutsideRunInfo& info, const std::vector<OutsideSweep>& sweeps);

}  // namespace esv
