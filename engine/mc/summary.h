// summary.json's statistics, computed from the case rows sorted by id, so that the same cases give
// the same bytes whatever the thread count, completion order, range split or resume history.
// Nothing here reads a clock: throughput lives beside it (runner.h), not in it.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "core/campaign_spec.h"
#include "judge/case_result.h"

namespace esv {

struct SummaryOptions {
  std::vector<double> quantiles{0.0, 0.05, 0.5, 0.95, 1.0};
  double ci_level = 0.95;    // bootstrap percentile intervals
  double confidence = 0.95;  // Clopper–Pearson one-sided bound
  // Bootstrap replicates: min(max_replicates, max(min_replicates, work / values)), so large
  // campaigns stay fast; depends only on the number of values, never on the run.
  int max_replicates = 1000, min_replicates = 200;
  double bootstrap_work = 2e7;
  int worst_cases = 10;  // how many of the worst envelope ratios to list
};

// Rows sorted by id. A duplicated id whose rows are identical is kept once (a resume that
// overlapped); differing rows for one id throw std::runtime_error (two campaigns mixed up).
std::vector<CaseResult> canonical_rows(std::vector<CaseResult> rows, int n);

// Statistics of the rows (see summary.cpp for the fields). n = dimension.
nlohmann::json summarise_cases(const CampaignSpec& spec, std::vector<CaseResult> rows, int n,
                               const SummaryOptions& options = {});

}  // namespace esv
