// What `esv map` does the same way in one process and under MPI (mpi_map.cpp): its options, the
// campaign and the grid resolved before any point runs, and the closing lines.
#pragma once

#include <optional>
#include <string>

#include "core/campaign_spec.h"
#include "map/map_grid.h"
#include "map/map_runner.h"

namespace esv::cli {

struct MapCommandOptions {
  std::string file, x, y, out, progress = "auto";
  long long cases = 16;
  std::optional<long long> search;  // none: no search
  std::string kernel = "auto";
  int threads = 0;
  bool resume = false, force = false, allow_large = false;
  std::optional<double> horizon;  // none: the file's simulation.horizon
};

struct PreparedMap {
  CampaignSpec spec;
  map::MapGrid grid;
  map::MapOptions options;
  std::string out_key;  // the key the folder came from, for messages: "--out" or "output"
};

// Loads and checks everything (InputError on bad input); runs nothing, writes nothing.
PreparedMap prepare_map(const MapCommandOptions& opt);

// Refuses (InputError, before any point runs) a folder holding another command's or another
// campaign's results unless --force (results/results_folder.h); a map of this campaign is left
// to map.csv's rules (--resume, --force). Call it holding the folder's lock.
void claim_map_folder(const MapCommandOptions& opt, const PreparedMap& p);

// The closing lines (summary, frontiers, step-halving errors, where the files are); returns the
// exit status: 0, or 130 when SIGINT stopped the map.
int report_map(const PreparedMap& p, const map::MapReport& rep);

#ifdef ESV_WITH_MPI
// The distributed map (mpi_map.cpp); returns the exit status, the same on every rank.
int map_distributed(const MapCommandOptions& opt);
#endif

}  // namespace esv::cli
