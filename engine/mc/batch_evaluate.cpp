#include "mc/batch_evaluate.h"

#include <cstddef>

#include "mc/batch_case_checks.h"
#include "sim/batched_simulate.h"

namespace esv {

std::vector<CaseResult> evaluate_batch(const CampaignContext& ctx, std::span<const Case> cases) {
  std::vector<CaseResult> results(cases.size());
  std::vector<Case> inside;
  std::vector<std::size_t> where;  // inside[k] is cases[where[k]]
  inside.reserve(cases.size());
  for (std::size_t k = 0; k < cases.size(); ++k) {
    if (auto r = outside_hypothesis(ctx, cases[k])) {
      results[k] = std::move(*r);
    } else {
      inside.push_back(cases[k]);
      where.push_back(k);
    }
  }
  if (inside.empty()) return results;
  std::vector<CaseChecks> checks;
  checks.reserve(inside.size());
  for (const Case& c : inside) checks.push_back(make_case_checks(ctx, c));
  const std::vector<SimResult> sims =
      simulate_batched(ctx.loop, std::span<const Case>(inside), std::span<CaseChecks>(checks));
  for (std::size_t k = 0; k < inside.size(); ++k)
    results[where[k]] = finish_case(ctx, inside[k], checks[k], sims[k]);
  return results;
}

}  // namespace esv
