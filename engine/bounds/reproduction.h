// The paper reproduction: every printed number of paper_reference(), recomputed from the row's
// campaign, compared at the printed precision, and — where it differs — the cause established by
// computation (truncation, a factor 10, the ε the UB was evaluated at, an earlier Remark 3 round,
// the printed arithmetic of θ-bounds, ...). Never bends a formula: causes are tested hypotheses.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "bounds/paper_reference.h"
#include "core/campaign_spec.h"

namespace esv {

enum class ReproductionStatus { Matches, Differs, Input, OtherWork };
const char* to_string(ReproductionStatus s);

struct ReproductionRow {
  PrintedValue ref;
  std::string computed;  // the computed value, with more digits than printed
  ReproductionStatus status = ReproductionStatus::Differs;
  std::string cause;  // for Differs: the established cause, or "not established (...)"
};

using CampaignLoader = std::function<CampaignSpec(const std::string& example_name)>;

std::vector<ReproductionRow> reproduce_paper(const CampaignLoader& load);

// REPRODUCTION.md text; `source` says where the campaigns came from.
std::string reproduction_markdown(const std::vector<ReproductionRow>& rows,
                                  const std::string& source);

// Helpers (exposed for tests): the printed quantum ("0.74" -> 0.01, "2.7e-4" -> 1e-5), and
// whether x rounds / truncates to the printed value.
double printed_quantum(const std::string& printed);
bool rounds_to(double x, const std::string& printed);
bool truncates_to(double x, const std::string& printed);

}  // namespace esv
