// The results folder of a distributed campaign: DIR/rank-<k>/ holds what rank k streamed (its own
// cases.csv, summary.json and counterexamples/, written by run_campaign), and DIR/cases.csv +
// DIR/summary.json + DIR/counterexamples/ hold the merge of all parts. The merged files have the
// same layout as a single-process run's, so report/replay and a plain `esv run --resume` read them.
// Nothing here uses MPI; the distributed run (engine/cli/mpi_run.cpp, in dist/mpi_driver.h's
// frame) drives it.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "core/campaign_spec.h"
#include "mc/runner.h"

namespace esv {

// DIR/rank-<k> for rank k.
std::string rank_part_dir(const std::string& dir, int rank);

// The folders whose cases.csv count as results of DIR: every DIR/rank-*/ with a cases.csv (sorted
// by name), then DIR itself if DIR/cases.csv exists (an earlier merge or a single-process run).
std::vector<std::string> result_parts(const std::string& dir);

// Before any case runs (root only). Without resume/force, existing results (DIR/cases.csv or a
// DIR/rank-*) are refused with InputError; with force they are removed (the parts, the merged
// files and the counterexamples). With resume nothing is touched.
void prepare_parts_folder(const std::string& dir, bool resume, bool force);

// Ids present in the parts' cases.csv files (a torn last row does not count).
std::set<std::int64_t> done_ids(const CampaignSpec& spec, const std::vector<std::string>& parts);

// Merges all parts of DIR into DIR/cases.csv (rows sorted by id, each id once; written to a
// temporary file and renamed, so a crash leaves the previous file) and DIR/summary.json with
// "statistics" (summarise_cases of the merged rows: identical to a single-process run of the same
// cases), "complete", "range" and the given "run" object; copies the parts' counterexamples into
// DIR/counterexamples/. Returns the summary.
nlohmann::json merge_parts(const CampaignSpec& spec, const std::string& dir, CaseRange range,
                           const nlohmann::json& run, const SummaryOptions& options = {});

}  // namespace esv
