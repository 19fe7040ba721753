// What `esv falsify` reports (falsify.json and the terminal summary): per objective, the best
// case the search found beside the best of random sampling at the same budget and the paper's
// nominal case, and the tightness bracket [worst found, guaranteed] of each bound with their
// ratio: the conservatism no sampling of the assumed set can beat.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "judge/evaluate_case.h"
#include "search/falsify.h"

namespace esv {

// Per coordinate i of evaluation e, for objective o: the worst found (A_i, tail max, envelope
// ratio, fitted rate), the guarantee it is measured against (refined UB_i or Ω_i, Ω_i + ΔΩ_i, 1
// for the envelope ratio, δ_i) and found / guaranteed.
nlohmann::json tightness_bracket(Objective o, const Evaluation& e);

nlohmann::json falsify_json(const CampaignContext& ctx, const FalsifyOutcome& r);
std::vector<std::string> falsify_summary_lines(const FalsifyOutcome& r);

}  // namespace esv
