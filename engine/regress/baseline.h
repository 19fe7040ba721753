// Conservatism-regression baselines (campaigns/ci/README.md): what one CI campaign
// is expected to produce, and the comparison of a fresh run against it. Pure functions on JSON, so
// the verdict logic is unit-tested without running a campaign.
//
// A baseline (results/baselines/<campaign>.json) holds
//   "analytic":   ε, ε*, D_M, δ_i, Ω_i, Ω^θ_i, refined UB B_i and B^θ_i, T_i (Remark 2)
//                 -> compared at Tolerances::analytic_rel (1e-9 relative): they are closed-form
//                    figures and bisections of the bounds engine, so any larger change is a change
//                    of a formula or of the campaign, never rounding.
//   "counts":     cases per status -> compared exactly (the sample is fixed by the seed).
//   "statistics": worst envelope ratio (median, max) and, per coordinate, the conservatism
//                 Ω_i / max tail |ϑ̃_i| and its refined-UB form (min, 5%, median, 95%, max)
//                 -> compared at Tolerances::statistic_rel (see campaigns/ci/README.md for why).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bounds/guarantee.h"

namespace esv::regress {

struct Tolerances {
  double analytic_rel = 1e-9;
  double statistic_rel = 1e-6;
};

// The baseline of one campaign from its guarantee and its run's summary.json "statistics".
nlohmann::json make_baseline(const std::string& campaign, const Guarantee& guarantee,
                             const nlohmann::json& statistics);

enum class Verdict { Same, Within, Fail };

// One figure that is not bitwise the same (or a failure that is not a figure, e.g. a violation).
struct Difference {
  std::string figure;    // path in the baseline, e.g. "analytic.Omega[2]"
  std::string baseline;  // printed value ("-" when absent)
  std::string current;
  double relative = 0;   // |current - baseline| / max(|baseline|, |current|); NaN if not numbers
  double tolerance = 0;  // relative tolerance applied (0: exact)
  Verdict verdict = Verdict::Same;
  std::string why;  // for failures: "beyond tolerance", "missing", "violation", ...
};

// A failure that is not a comparison of two figures (baseline shown as "-").
Difference failure(std::string figure, std::string current, std::string why);

// Every figure of `current` against `baseline` (both from make_baseline), plus a failure per
// violating or diverged case in `current`. Same figures are left out of the list.
std::vector<Difference> compare_baseline(const nlohmann::json& baseline,
                                         const nlohmann::json& current,
                                         const Tolerances& tolerances = {});

// Failures only from the run itself (violations, divergences): used when there is no baseline.
std::vector<Difference> run_failures(const nlohmann::json& current);

bool any_failure(const std::vector<Difference>& diffs);

// Table "campaign | figure | baseline | current | rel. change | tolerance | verdict", one line per
// difference; empty string when there is none.
std::string format_differences(const std::string& campaign, const std::vector<Difference>& diffs);

}  // namespace esv::regress
