// What `esv report DIR` reads: DIR/summary.json, DIR/cases.csv and the campaign file that
// produced them. summary.json does not (yet) name its campaign file, so it is looked for, in order:
//   1. the --campaign FILE argument,
//   2. DIR/campaign.toml (a copy the runner may leave),
//   3. summary.json's "campaign_file" (top level or under "statistics"),
//   4. the "source_file" of any counterexample in DIR/counterexamples/.
// Every missing or inconsistent input is an InputError (one line, exit 2).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/campaign_spec.h"
#include "judge/case_result.h"

namespace esv {

struct ReportInputs {
  std::string dir;
  std::string campaign_file;  // where the campaign was found
  std::string
      campaign_found;  // how: "--campaign", "campaign.toml", "summary.json", "counterexample"
  CampaignSpec spec;
  int n = 0;
  nlohmann::json summary;        // the whole summary.json
  std::vector<CaseResult> rows;  // cases.csv, sorted by id
  bool torn_tail = false;        // cases.csv ended in a torn line (dropped)
};

// campaign_override: the --campaign argument, or empty.
ReportInputs load_report_inputs(const std::string& dir, const std::string& campaign_override);

// The case that the report traces: `requested` (>= 0) if given, else the first of summary.json's
// worst_cases (largest envelope ratio). InputError when there is none, or the id has no row, or
// its row is not a simulated case (outside-assumptions).
const CaseResult& case_to_trace(const ReportInputs& in, long long requested);

}  // namespace esv
