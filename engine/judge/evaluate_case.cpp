#include "judge/evaluate_case.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/input_error.h"
#include "judge/case_checks.h"
#include "judge/checks.h"
#include "sample/sampler.h"
#include "sim/simulate.h"

namespace esv {

CampaignContext prepare_campaign(const CampaignSpec& spec) {
  CampaignContext ctx = prepare_campaign_at_step(spec);
  if (!spec.simulation.auto_steps || spec.simulation.dt ||
      ctx.loop.kind != LoopKind::ContinuousSine)
    return ctx;  // the sampled loop is exact between events: no step to choose
  StepChoice choice = choose_steps(spec);
  CampaignSpec chosen = spec;
  chosen.simulation.steps_per_period = choice.steps_per_period;
  ctx = prepare_campaign_at_step(chosen);
  ctx.step_choice = std::move(choice);
  return ctx;
}

CampaignContext prepare_campaign_at_step(const CampaignSpec& spec) {
  CampaignContext ctx;
  ctx.spec = spec;
  ctx.guarantee = compute_guarantee(spec);
  const Guarantee& g = ctx.guarantee;
  if (!g.feasible)
    throw InputError(spec.source_file, "guarantee",
                     "no guarantee at epsilon = " + std::to_string(g.epsilon) + ": " + g.reason);
  // eq65a needs |ϑ̃_i(D_M)| = |U_i (θ̂0 - θ*)| <= σ̄0_i for every θ* the sampler can draw: its
  // largest value over the A2 box is |U_i (θ̂0 - c)| + Σ_j |U_ij| w_j / 2 (c centre, w widths).
  {
    const Eigen::VectorXd centre = 0.5 * (spec.plant.theta_lo + spec.plant.theta_hi);
    const Eigen::VectorXd half = 0.5 * (spec.plant.theta_hi - spec.plant.theta_lo);
    const Eigen::VectorXd need =
        (g.U * (spec.simulation.theta_hat0 - centre)).cwiseAbs() + g.U.cwiseAbs() * half;
    for (Eigen::Index i = 0; i < need.size(); ++i)
      if (need(i) > g.sigma0(i) * (1 + 1e-12))
        throw InputError(
            spec.source_file, "guarantee.sigma0",
            fmt::format("entry {} = {} is smaller than the sampled box needs: "
                        "max |U (theta_hat0 - theta*)|_{} over the theta* box is {:.6g}",
                        i + 1, g.sigma0(i), i + 1, need(i)));
  }
  ctx.loop = make_loop_spec(spec, g.epsilon);
  ctx.audit_loop = ctx.loop;
  ctx.audit_loop.dt = ctx.loop.dt / 2;
  const int n = g.n;
  const double margin =
      spec.guarantee.finite_time_margin > 0 ? spec.guarantee.finite_time_margin : 0.1;
  auto& f = ctx.figures;
  f.dither_period = g.epsilon;  // channel j's dither has period ε/j (sine) or ε/2^(j-1) (square)
  for (int i = 0; i < n; ++i) {
    f.delta.push_back(g.delta(i));
    f.omega.push_back(g.Omega(i));
    f.tail_bound.push_back(g.Omega(i) * (1.0 + margin));  // Remark 2: Ω_i + ΔΩ_i
    f.tail_start.push_back(g.finite_time_T(i));
    if (g.refined_B) f.refined_ub.push_back((*g.refined_B)(i));
    if (!(f.tail_start.back() < ctx.loop.horizon))
      throw InputError(spec.source_file, "simulation.horizon",
                       "ends before the tail start T_" + std::to_string(i + 1) + " = " +
                           std::to_string(f.tail_start.back()) + " s of Remark 2");
  }
  ctx.decay_window = std::max(20.0 * g.epsilon, (ctx.loop.horizon - g.D_M) / 100.0);
  return ctx;
}

CaseEnvelope::CaseEnvelope(const Guarantee& g, Eigen::VectorXd initial, double dt)
    : g_(&g), initial_(std::move(initial)), dt_(dt), third_(static_cast<std::size_t>(g.n)) {
  for (int i = 0; i < g.n; ++i) {
    Third& w = third_[static_cast<std::size_t>(i)];
    const double x = initial_(i);
    // The same cases Guarantee::envelope() answers with +inf stay on it.
    w.stepwise = g.feasible && x >= 0.0 && x <= g.sigma0(i) && dt > 0;
    // Third window, as in Guarantee::envelope: e^(-δ (t - D_M - D_iM - ε) + growth D_iM) Ξ + Ω.
    w.start = g.D_M + g.D_iM(i) + g.epsilon;
    w.d_m = g.D_M;
    w.d_im = g.D_iM(i);
    w.eps = g.epsilon;
    w.delta = g.delta(i);
    w.growth = g.growth_rate(i) * g.D_iM(i);
    w.xi = x + 3.0 * g.g(i);
    w.omega = g.Omega(i);
    w.step_factor = std::exp(-w.delta * dt);
  }
}

double CaseEnvelope::lower_bound(int i, double a, double b) const {
  const Guarantee& g = *g_;
  const double x = initial_(i), first_end = g.D_M + g.epsilon;
  const double second_end = g.D_M + g.D_iM(i) + g.epsilon;
  double low = std::numeric_limits<double>::infinity();
  if (a <= first_end) low = std::min(low, g.envelope(i, g.D_M, x));
  if (a <= second_end && b > first_end)
    low = std::min(low, g.envelope(i, std::max(a, g.D_M + 1.000001 * g.epsilon), x));
  if (b > second_end) low = std::min(low, g.envelope(i, b, x));
  return (1 - 1e-9) * low;
}

std::optional<CaseResult> outside_hypothesis(const CampaignContext& ctx, const Case& c) {
  const Guarantee& g = ctx.guarantee;
  const Eigen::VectorXd initial = (g.U * (c.theta_hat0 - c.theta_star)).cwiseAbs();
  for (int i = 0; i < g.n; ++i)
    if (initial(i) > g.sigma0(i)) {
      CaseResult r = blank_case_result(c, g.n);
      r.status = CaseStatus::OutsideAssumptions;
      r.note = "|vartheta_err(D_M)|_" + std::to_string(i + 1) + " above sigma0";
      return r;
    }
  return std::nullopt;
}

CaseChecks make_case_checks(const CampaignContext& ctx, const Case& c, double envelope_start) {
  const Guarantee& g = ctx.guarantee;
  const int n = g.n;
  const CaseEnvelope envelope(g, (g.U * (c.theta_hat0 - c.theta_star)).cwiseAbs(), ctx.loop.dt);
  // Lower bound of B_i(t) over t >= D_M: the first two windows are constant and the third decays
  // to Ω_i (docs/theory.md §2), so the least of those three values; shaved to stay below rounding.
  std::vector<double> floor(n);
  for (int i = 0; i < n; ++i)
    floor[i] = (1 - 1e-9) * std::min({envelope(i, g.D_M), envelope(i, g.D_M + 1.000001 * g.epsilon),
                                      g.Omega(i)});
  // Tighter floors per window of kFloorWindowSteps steps (CaseEnvelope::lower_bound) while B_i
  // decays: during the transient |ϑ̃| is far above the constant floor's reach, and every step
  // took the exact path (one envelope evaluation per window instead).
  constexpr double kFloorWindowSteps = 1024;
  CaseChecks checks{EnvelopeCheck<CaseEnvelope>(
                        n, envelope, g.U, std::isnan(envelope_start) ? g.D_M : envelope_start,
                        ctx.spec.checks.bound_scale, floor, kFloorWindowSteps * ctx.loop.dt),
                    TailMax(ctx.figures.tail_start), DecayFit(n, g.D_M, ctx.decay_window), false,
                    std::nullopt};
  checks.audited = is_audited(ctx.spec, c.id) && ctx.loop.kind == LoopKind::ContinuousSine;
  if (checks.audited) checks.coarse.emplace(AuditRecorder{n, {}, {}});
  return checks;
}

CaseResult judge_checks(const CampaignContext& ctx, const Case& c, const CaseChecks& checks,
                        const SimResult& sim, double audit_error) {
  SimulationOutcome outcome;
  outcome.diverged = sim.status == SimStatus::Diverged;
  if (outcome.diverged) outcome.note = "diverged at t = " + std::to_string(sim.time);
  outcome.audit_error = audit_error;
  return judge_case(c, ctx.figures, checks.env.record(), checks.tail, checks.decay, outcome,
                    ctx.spec.checks);
}

CaseResult finish_case(const CampaignContext& ctx, const Case& c, CaseChecks& checks,
                       const SimResult& sim) {
  double audit_error = NAN;
  if (checks.audited && sim.status != SimStatus::Diverged) {
    TrajectoryComparer cmp{*checks.coarse, 1e-9 * ctx.loop.dt};
    const SimResult fine = simulate(ctx.audit_loop, c, cmp);
    audit_error = fine.status == SimStatus::Diverged ? INFINITY : cmp.max_diff;
  }
  checks.coarse.reset();  // the recorded trajectory is large: free it now
  return judge_checks(ctx, c, checks, sim, audit_error);
}

CaseResult evaluate_case(const CampaignContext& ctx, const Case& c) {
  if (auto r = outside_hypothesis(ctx, c)) return *r;
  CaseChecks checks = make_case_checks(ctx, c);
  const SimResult sim = simulate(ctx.loop, c, checks);
  return finish_case(ctx, c, checks, sim);
}

CaseResult evaluate_case_audited(const CampaignContext& ctx, const Case& c) {
  if (auto r = outside_hypothesis(ctx, c)) return *r;
  CaseChecks checks = make_case_checks(ctx, c);
  if (!checks.audited) {
    checks.audited = true;
    checks.coarse.emplace(AuditRecorder{ctx.guarantee.n, {}, {}});
  }
  const SimResult sim = simulate(ctx.loop, c, checks);
  return finish_case(ctx, c, checks, sim);
}

}  // namespace esv
