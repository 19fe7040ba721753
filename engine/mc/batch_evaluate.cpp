#include "mc/batch_evaluate.h"

#include <algorithm>
#include <array>
#include <cstddef>

#include "core/delay_profile.h"

#include "mc/batch_case_checks.h"
#include "sim/batched_simulate.h"

namespace esv {

namespace {

// Batching only cases of one kernel class makes each batch take the code paths its case would
// take alone, so a case's bits do not depend on its batch mates (sim/batched_simulate.h).
int kernel_class(const LoopSpec& loop, const Case& c) { return batched_kernel_class(loop, c); }

}  // namespace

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
  std::array<std::vector<std::size_t>, kBatchedKernelClasses> classes;  // indices into inside
  for (std::size_t k = 0; k < inside.size(); ++k)
    classes[static_cast<std::size_t>(kernel_class(ctx.loop, inside[k]))].push_back(k);
  for (const auto& members : classes) {
    if (members.empty()) continue;
    std::vector<Case> group;
    std::vector<CaseChecks> checks;
    group.reserve(members.size());
    checks.reserve(members.size());
    for (std::size_t k : members) {
      group.push_back(inside[k]);
      checks.push_back(make_case_checks(ctx, inside[k]));
    }
    const std::vector<SimResult> sims =
        simulate_batched(ctx.loop, std::span<const Case>(group), std::span<CaseChecks>(checks));
    for (std::size_t m = 0; m < members.size(); ++m)
      results[where[members[m]]] = finish_case(ctx, group[m], checks[m], sims[m]);
  }
  return results;
}

}  // namespace esv
