// The CaseEvaluator of a real campaign: simulate one drawn case (sim/simulate.h) with the checks
// of judge/checks.h against the bounds engine's Guarantee (bounds/guarantee.h), optionally rerun at
// half the step (the numerical audit), and judge it. prepare_campaign() does the per-campaign work
// once; evaluate_case() is pure in (context, case) and safe to call from many threads.
#pragma once

#include <optional>

#include "bounds/guarantee.h"
#include "core/campaign_spec.h"
#include "core/case.h"
#include "judge/case_result.h"
#include "judge/step_choice.h"
#include "sim/loop_spec.h"

namespace esv {

struct CampaignContext {
  CampaignSpec spec;
  Guarantee guarantee;
  LoopSpec loop;        // at guarantee.epsilon
  LoopSpec audit_loop;  // the same at dt/2
  GuaranteeFigures figures;
  double decay_window = 0.0;  // DecayFit window (s)
  // steps_per_period = "auto" on the continuous loop: the step chosen (spec.simulation's
  // steps_per_period then holds it) and how.
  std::optional<StepChoice> step_choice;
};

// Throws InputError when the guarantee is infeasible at the campaign's ε, or when the horizon
// ends before a tail start T_i (then no tail could be checked). With simulation.auto_steps, first
// chooses the step (choose_steps, judge/step_choice.h).
CampaignContext prepare_campaign(const CampaignSpec& spec);
// The same at spec.simulation.steps_per_period as given (auto_steps ignored).
CampaignContext prepare_campaign_at_step(const CampaignSpec& spec);

// Simulates `c`, checks it, judges it. A case whose |ϑ̃_i(D_M)| exceeds σ̄0_i (θ̂ is frozen until
// D_M, so ϑ̃(D_M) = U(θ̂0 - θ*)) is outside the theorem's hypothesis (eq65a): outside-assumptions.
CaseResult evaluate_case(const CampaignContext& ctx, const Case& c);
// evaluate_case with the dt/2 audit run whatever checks.audit_fraction says (scalar path).
CaseResult evaluate_case_audited(const CampaignContext& ctx, const Case& c);

}  // namespace esv
