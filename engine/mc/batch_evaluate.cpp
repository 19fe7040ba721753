#include "mc/batch_evaluate.h"

#include <algorithm>
#include <array>
#include <cstddef>

#include "core/delay_profile.h"

#include "mc/batch_case_checks.h"
#include "sim/batched_simulate.h"

namespace esv {

namespace {

// The batched continuous kernel picks two code paths per batch, not per lane: the rotated sine
// ΔD only when every lane's profile is none/constant/sine, and the Taylor lag rotation only when
// every lane's 2π ρ_l / ε <= kSmallLag (batched_continuous_loop.h). The two paths agree to
// rounding, not bitwise, so a case's bits would depend on its mates. Batching only cases of the
// same class makes each batch take the path the case would take alone.
int kernel_class(const LoopSpec& loop, const Case& c) {
  if (loop.kind == LoopKind::SampledSquare) return 0;
  const bool sine_like = c.delay.kind == DelayProfileKind::None ||
                         c.delay.kind == DelayProfileKind::Constant ||
                         c.delay.kind == DelayProfileKind::Sine;
  // Same expression as the kernel's small_lag_ for a batch of this one lane.
  constexpr double kTwoPi = 6.283185307179586476925;
  constexpr double kSmallLag = 0.1;  // BatchedContinuousLoop's (private) kSmallLag
  const double rho = std::max(0.0, DelayProfile(c.delay, loop.rho, loop.dt, loop.file).bound());
  const bool small_lag =
      kTwoPi * rho * (1.0 / loop.epsilon) <= kSmallLag;
  return (sine_like ? 1 : 0) + (small_lag ? 2 : 0);
}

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
  std::array<std::vector<std::size_t>, 4> classes;  // indices into inside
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
