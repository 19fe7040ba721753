// run_map: evaluates every grid point of a design (map_grid.h) — the analytic figures, then M
// sampled cases simulated and classified (map_point.h, map_case.h) — and streams one row per
// point to DIR/map.csv as soon as its last case finishes. Parallel over (point, case) pairs
// (OpenMP, dynamic schedule); a case is a pure function of (campaign, point seed, case id), so the
// rows do not depend on the thread count or order. A SIGKILL loses at most the points in flight;
// `resume` recomputes only the points missing from map.csv. At the end map.csv is rewritten in
// point order, DIR/map.json holds the design, the frontiers (map_frontier.h) and, apart, the
// run's clock figures.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/campaign_spec.h"
#include "map/map_csv.h"
#include "map/map_grid.h"
#include "sim/batched_kernel.h"

namespace esv::map {

enum class Progress { Auto, Never, Always };

struct MapOptions {
  std::string out_dir;
  std::int64_t cases = 16;  // M per point
  int threads = 0;          // 0: OpenMP default
  bool resume = false, force = false;
  bool allow_large = false;        // lift the work limits (README "Limits")
  std::int64_t search_budget = 0;  // --search: simulations per objective at certified points
  // The kernel of the sampled cases and of the search (--kernel): scalar, or SIMD lanes (values
  // equal to rounding, so part of the identity); the step-halving rerun runs on the scalar loop.
  KernelChoice kernel;
  Progress progress = Progress::Auto;
  std::string campaign_identity;  // e.g. the campaign file's text hash; part of the identity
  // A distributed map (cli/mpi_map.cpp): run only these points (sorted; the others belong to
  // other ranks) and leave map.json to the root's merge (map_parts.h).
  std::optional<std::vector<std::int64_t>> only_points;
  bool summarise = true;
};

struct MapReport {
  nlohmann::json json;  // what map.json holds
  std::int64_t evaluated = 0, resumed = 0;
  double wall_seconds = 0.0;
  bool interrupted = false;  // stopped by SIGINT (control/sigint_guard.h) before every point
};

// The identity line of map.csv: campaign name, its identity, the design, M and the seed.
std::string map_identity(const CampaignSpec& spec, const MapGrid& grid, const MapOptions& o);

// Throws InputError for an existing map.csv without resume/force, a resume of another design,
// M < 1, or an unwritable folder — before any case runs.
MapReport run_map(const CampaignSpec& spec, const MapGrid& grid, const MapOptions& options);

// map.json of the rows `back` (map.csv read back, every point at most once): the design, the
// identity, the frontiers, the step-halving errors and `run` (the clock figures, kept apart).
// Written atomically to options.out_dir; also returned.
nlohmann::json summarise_map(const CampaignSpec& spec, const MapGrid& grid,
                             const MapOptions& options, const MapCsvFile& back,
                             const nlohmann::json& run);

}  // namespace esv::map
