// Objectives of the worst-case search (docs/falsify.md): the robustness of one case, a figure over
// its bound, from the same checks `esv run` applies (judge/checks.h, judge/asymptotic_amplitude.h).
// Every objective is stated so that LARGER is worse for the theorem ("value"); decay is
// minimised, so its value is min rate/δ and the search maximises -value.
//
//   asymptotic  max_i A_i / refined UB_i (Ω_i when no refined bound): how close the lim sup gets
//               to the ultimate bound, over the coordinates whose A_i converged (a lower bound
//               of the max over all i); no value when none did (the case ranks last).
//   tail        max_i max_(t >= T_i) |ϑ̃_i| / (Ω_i + ΔΩ_i): Remark 2's checked statement.
//   envelope    max_i max_(t >= D_M + ε) |ϑ̃_i(t)| / B_i(t): the transient envelope outside its
//               first window [D_M, D_M + ε], where it is tight by construction (B_i(D_M) =
//               |ϑ̃_i(D_M)| + 2 g_i).
//   decay       min_i fitted rate_i / δ_i (judge/checks.h DecayFit), minimised.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/case.h"
#include "judge/case_result.h"
#include "judge/evaluate_case.h"

namespace esv {

enum class Objective { Asymptotic, Tail, Envelope, Decay };
const char* to_string(Objective o);
std::optional<Objective> parse_objective(const std::string& s);
inline const std::vector<Objective>& all_objectives() {
  static const std::vector<Objective> all{Objective::Asymptotic, Objective::Tail,
                                          Objective::Envelope, Objective::Decay};
  return all;
}
// Whether the objective is minimised (decay) rather than maximised.
inline bool minimised(Objective o) { return o == Objective::Decay; }

// One simulated candidate: its judged row (as `esv run` judges it) and every objective's value
// (NaN where the case gives none: unconverged A_i, diverged, no fitted rate).
struct Evaluation {
  CaseResult result;
  double envelope_after_first_window = NAN;  // max over t >= D_M + ε of |ϑ̃_i| / B_i(t)
  double values[4] = {NAN, NAN, NAN, NAN};   // indexed by Objective
  double value(Objective o) const { return values[static_cast<int>(o)]; }
  // The value as the search ranks it (larger worse for the theorem; NaN -> -inf).
  double score(Objective o) const;
};

// Simulates c on the scalar path with the campaign's checks (and the envelope from D_M + ε):
// pure in (ctx, c), thread-safe. A case outside the hypothesis gives NaN values.
Evaluation evaluate_candidate(const CampaignContext& ctx, const Case& c);

// The objective values of a judged row (asymptotic, tail, decay; envelope: the row's own worst
// ratio unless `envelope` is given).
void fill_objectives(Evaluation& e, double envelope);

}  // namespace esv
