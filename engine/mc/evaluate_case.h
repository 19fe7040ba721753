// The CaseEvaluator of a real campaign: simulate one drawn case (sim/simulate.h) with the checks
// of mc/checks.h against the bounds engine's Guarantee (bounds/guarantee.h), optionally rerun at
// half the step (the numerical audit), and judge it. prepare_campaign() does the per-campaign work
// once; evaluate_case() is pure in (context, case) and safe to call from many threads.
#pragma once

#include "bounds/guarantee.h"
#include "core/campaign_spec.h"
#include "core/case.h"
#include "mc/case_result.h"
#include "sim/loop_spec.h"

namespace esv {

struct CampaignContext {
  CampaignSpec spec;
  Guarantee guarantee;
  LoopSpec loop;        // at guarantee.epsilon
  LoopSpec audit_loop;  // the same at dt/2
  GuaranteeFigures figures;
  double decay_window = 0.0;  // DecayFit window (s)
};

// Throws InputError when the guarantee is infeasible at the campaign's ε, or when the horizon
// ends before a tail start T_i (then no tail could be checked).
CampaignContext prepare_campaign(const CampaignSpec& spec);

// Simulates `c`, checks it, judges it. A case whose |ϑ̃_i(D_M)| exceeds σ̄0_i (θ̂ is frozen until
// D_M, so ϑ̃(D_M) = U(θ̂0 - θ*)) is outside the theorem's hypothesis (eq65a): outside-assumptions.
CaseResult evaluate_case(const CampaignContext& ctx, const Case& c);

}  // namespace esv
