#include "judge/batch_evaluate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <memory>

#include "core/delay_profile.h"
#include "judge/batched_case_checks.h"
#include "judge/case_checks.h"
#include "sim/batched_simulate.h"
#include "sim/simulate.h"

namespace esv {

namespace {

// Batching only cases of one kernel class makes each batch take the code paths its case would
// take alone, so a case's bits do not depend on its batch mates (sim/batched_simulate.h).
int kernel_class(const LoopSpec& loop, const Case& c) { return batched_kernel_class(loop, c); }

// Two observers fed the same blocks: the checks and the later envelope check.
class ObserverPair final : public BatchObserver {
 public:
  ObserverPair(BatchObserver& a, BatchObserver& b) : a_(a), b_(b) {}
  bool needs_output() const override { return a_.needs_output() || b_.needs_output(); }
  void observe(std::span<const BatchedStepView> steps) override {
    a_.observe(steps);
    b_.observe(steps);
  }

 private:
  BatchObserver &a_, &b_;
};

// The worst ratio of a fed envelope check, +inf after a nonfinite value.
double late_worst(const CaseChecks& late) {
  return late.env.record().saw_nonfinite ? INFINITY : late.env.record().worst_ratio;
}

// evaluate_case, with the envelope check from late_start as well when `late` is given.
CaseResult evaluate_alone(const CampaignContext& ctx, const Case& c, double late_start,
                          double* late) {
  if (!late) return evaluate_case(ctx, c);
  CaseChecks checks = make_case_checks(ctx, c);
  CaseChecks later = make_case_checks(ctx, c, late_start);
  later.audited = false;
  later.coarse.reset();
  const auto both = [&](const StepView& s) {
    checks(s);
    later(s);
  };
  const SimResult sim = simulate(ctx.loop, c, both);
  *late = late_worst(later);
  return finish_case(ctx, c, checks, sim);
}

std::vector<CaseResult> evaluate_batch_impl(const CampaignContext& ctx, std::span<const Case> cases,
                                            const BatchedKernel* kernel, double late_start,
                                            std::vector<double>* late) {
  std::vector<CaseResult> results(cases.size());
  if (late) late->assign(cases.size(), NAN);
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
  const BatchedKernel& lanes_kernel = kernel ? *kernel : default_batched_kernel();
  // Cases the lanes cannot take (n above the lanes' limit) are evaluated alone, as
  // evaluate_case() does: the scalar kernel, checks and audit.
  const bool lanes = ctx.loop.n <= kMaxBatchedDimension;
  std::array<std::vector<std::size_t>, kBatchedKernelClasses> classes;  // indices into inside
  for (std::size_t k = 0; k < inside.size(); ++k) {
    if (!lanes)
      results[where[k]] =
          evaluate_alone(ctx, inside[k], late_start, late ? &(*late)[where[k]] : nullptr);
    else
      classes[static_cast<std::size_t>(kernel_class(ctx.loop, inside[k]))].push_back(k);
  }

  // Coarse runs, one per class, with the lane-wide checks; the recordings stay for the audit.
  struct Group {
    std::vector<Case> cases;
    std::vector<CaseChecks> checks;
    std::vector<std::size_t> members;  // indices into inside
    std::unique_ptr<BatchedCaseChecks> observer;
    std::vector<CaseChecks> later;  // from late_start (with `late` only)
    std::unique_ptr<BatchedCaseChecks> later_observer;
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
    g.observer = std::make_unique<BatchedCaseChecks>(std::span<CaseChecks>(g.checks),
                                                     lanes_kernel.lanes, expected_steps);
    if (late) {
      for (std::size_t k : members) {
        CaseChecks& l = g.later.emplace_back(make_case_checks(ctx, inside[k], late_start));
        l.audited = false;  // records nothing for the audit
        l.coarse.reset();
      }
      g.later_observer =
          std::make_unique<BatchedCaseChecks>(std::span<CaseChecks>(g.later), lanes_kernel.lanes);
      ObserverPair pair(*g.observer, *g.later_observer);
      g.sims = simulate_batched_view(ctx.loop, std::span<const Case>(g.cases), pair, &lanes_kernel);
      g.later_observer->finish();
      for (std::size_t m = 0; m < members.size(); ++m)
        (*late)[where[members[m]]] = late_worst(g.later[m]);
    } else {
      g.sims = simulate_batched_view(ctx.loop, std::span<const Case>(g.cases), *g.observer,
                                     &lanes_kernel);
    }
    g.observer->finish();
    g.audit_error.assign(members.size(), NAN);
  }

  // The audit: the audited cases that did not diverge, rerun at dt/2 in lanes, batched by their
  // kernel class at dt/2 (so a case's audit bits do not depend on its mates either).
  struct Audited {
    std::size_t group, member;
  };
  std::array<std::vector<Audited>, kBatchedKernelClasses> audit_classes;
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
      coarse.push_back(
          {g.observer->recorded_times(a.member), &g.observer->recorded_values(a.member)});
    }
    BatchedTrajectoryComparer cmp(ctx.loop.n, lanes_kernel.lanes, std::move(coarse),
                                  1e-9 * ctx.loop.dt);
    const std::vector<SimResult> fine = simulate_batched_view(
        ctx.audit_loop, std::span<const Case>(fine_cases), cmp, &lanes_kernel);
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

}  // namespace

int batch_group(const CampaignContext& ctx, const Case& c) {
  if (outside_hypothesis(ctx, c)) return -1;
  return ctx.loop.n <= kMaxBatchedDimension ? kernel_class(ctx.loop, c) : 0;
}

std::vector<CaseResult> evaluate_batch(const CampaignContext& ctx, std::span<const Case> cases,
                                       const BatchedKernel* kernel) {
  return evaluate_batch_impl(ctx, cases, kernel, NAN, nullptr);
}

std::vector<CaseResult> evaluate_batch(const CampaignContext& ctx, std::span<const Case> cases,
                                       const BatchedKernel* kernel, double late_start,
                                       std::vector<double>& late) {
  return evaluate_batch_impl(ctx, cases, kernel, late_start, &late);
}

}  // namespace esv
