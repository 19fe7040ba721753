#include "mc/batch_evaluate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <memory>

#include "core/delay_profile.h"

#include "mc/batch_case_checks.h"
#include "mc/batched_case_checks.h"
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
  // Cases the lanes cannot take (n above the lanes' limit, ΔD with jumps while the lanes skip
  // them) are evaluated alone, as evaluate_case() does: the scalar kernel, checks and audit.
  const bool lanes = ctx.loop.n <= kMaxBatchedDimension;
  std::array<std::vector<std::size_t>, 4> classes;  // indices into inside
  for (std::size_t k = 0; k < inside.size(); ++k) {
    if (!lanes || detail::needs_scalar_path(ctx.loop, inside[k]))
      results[where[k]] = evaluate_case(ctx, inside[k]);
    else
      classes[static_cast<std::size_t>(kernel_class(ctx.loop, inside[k]))].push_back(k);
  }

  // Coarse runs, one per class, with the lane-wide checks; the recordings stay for the audit.
  struct Group {
    std::vector<Case> cases;
    std::vector<CaseChecks> checks;
    std::vector<std::size_t> members;  // indices into inside
    std::unique_ptr<BatchedCaseChecks> observer;
    std::vector<SimResult> sims;
    std::vector<double> audit_error;
  };
  const auto expected_steps = static_cast<std::int64_t>(ctx.loop.horizon / ctx.loop.dt) + 2;
  std::vector<Group> groups;
  groups.reserve(classes.size());
  for (const auto& members : classes) {
    if (members.empty()) continue;
    Group& g = groups.emplace_back();
    g.members = members;
    for (std::size_t k : members) {
      g.cases.push_back(inside[k]);
      g.checks.push_back(make_case_checks(ctx, inside[k]));
    }
    g.observer = std::make_unique<BatchedCaseChecks>(std::span<CaseChecks>(g.checks), expected_steps);
    g.sims = simulate_batched_view(ctx.loop, std::span<const Case>(g.cases), *g.observer);
    g.observer->finish();
    g.audit_error.assign(members.size(), NAN);
  }

  // The audit: the audited cases that did not diverge, rerun at dt/2 in lanes, batched by their
  // kernel class at dt/2 (so a case's audit bits do not depend on its mates either).
  struct Audited {
    std::size_t group, member;
  };
  std::array<std::vector<Audited>, 4> audit_classes;
  for (std::size_t gi = 0; gi < groups.size(); ++gi)
    for (std::size_t m = 0; m < groups[gi].cases.size(); ++m)
      if (groups[gi].checks[m].audited && groups[gi].sims[m].status != SimStatus::Diverged)
        audit_classes[static_cast<std::size_t>(kernel_class(ctx.audit_loop, groups[gi].cases[m]))]
            .push_back({gi, m});
  for (const auto& members : audit_classes) {
    if (members.empty()) continue;
    std::vector<Case> fine_cases;
    std::vector<BatchedTrajectoryComparer::Coarse> coarse;
    for (const Audited& a : members) {
      const Group& g = groups[a.group];
      fine_cases.push_back(g.cases[a.member]);
      coarse.push_back({g.observer->recorded_times(a.member), &g.observer->recorded_values(a.member)});
    }
    BatchedTrajectoryComparer cmp(ctx.loop.n, std::move(coarse), 1e-9 * ctx.loop.dt);
    const std::vector<SimResult> fine =
        simulate_batched_view(ctx.audit_loop, std::span<const Case>(fine_cases), cmp);
    for (std::size_t j = 0; j < members.size(); ++j)
      groups[members[j].group].audit_error[members[j].member] =
          fine[j].status == SimStatus::Diverged ? INFINITY : cmp.max_diff(j);
  }

  for (Group& g : groups) {
    g.observer.reset();  // the recordings are large: free them before judging
    for (std::size_t m = 0; m < g.cases.size(); ++m)
      results[where[g.members[m]]] =
          judge_checks(ctx, g.cases[m], g.checks[m], g.sims[m], g.audit_error[m]);
  }
  return results;
}

}  // namespace esv
