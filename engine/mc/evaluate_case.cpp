#include "mc/evaluate_case.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/input_error.h"
#include "mc/checks.h"
#include "mc/sampler.h"
#include "sim/simulate.h"

namespace esv {

namespace {

// mc observers take (t, θ̂, θ̃, ϑ̃, y); the simulator hands a StepView.
template <class Obs>
struct StepAdapter {
  Obs& obs;
  void operator()(const StepView& s) const {
    obs(s.t, s.theta_hat.data(), s.theta_err.data(), s.vartheta_err.data(), s.y);
  }
};
template <class Obs>
StepAdapter<Obs> adapt(Obs& o) {
  return {o};
}

// Records ϑ̃ at every step of the coarse run, then compares the fine run at the shared times.
struct TrajectoryRecorder {
  int n;
  std::vector<double> t, v;
  void operator()(double time, const double*, const double*, const double* vt, double) {
    t.push_back(time);
    v.insert(v.end(), vt, vt + n);
  }
};
struct TrajectoryComparer {
  const TrajectoryRecorder& coarse;
  double tol;
  std::size_t k = 0;
  double max_diff = 0.0;
  void operator()(double time, const double*, const double*, const double* vt, double) {
    while (k < coarse.t.size() && coarse.t[k] < time - tol) ++k;
    if (k < coarse.t.size() && std::abs(coarse.t[k] - time) <= tol)
      for (int i = 0; i < coarse.n; ++i)
        max_diff = std::max(max_diff, std::abs(vt[i] - coarse.v[k * coarse.n + i]));
  }
};

}  // namespace

CampaignContext prepare_campaign(const CampaignSpec& spec) {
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
    const Eigen::VectorXd need = (g.U * (spec.simulation.theta_hat0 - centre)).cwiseAbs() +
                                 g.U.cwiseAbs() * half;
    for (Eigen::Index i = 0; i < need.size(); ++i)
      if (need(i) > g.sigma0(i) * (1 + 1e-12))
        throw InputError(spec.source_file, "guarantee.sigma0",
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

CaseResult evaluate_case(const CampaignContext& ctx, const Case& c) {
  const Guarantee& g = ctx.guarantee;
  const int n = g.n;
  const Eigen::VectorXd initial = (g.U * (c.theta_hat0 - c.theta_star)).cwiseAbs();
  for (int i = 0; i < n; ++i)
    if (initial(i) > g.sigma0(i)) {
      CaseResult r = blank_case_result(c, n);
      r.status = CaseStatus::OutsideAssumptions;
      r.note = "|vartheta_err(D_M)|_" + std::to_string(i + 1) + " above sigma0";
      return r;
    }
  const auto envelope = [&g, &initial](int i, double t) { return g.envelope(i, t, initial(i)); };
  // Lower bound of B_i(t) over t >= D_M: the first two windows are constant and the third decays
  // to Ω_i (THEORY.md §2), so the least of those three values; shaved to stay below rounding.
  std::vector<double> floor(n);
  for (int i = 0; i < n; ++i)
    floor[i] = (1 - 1e-9) * std::min({envelope(i, g.D_M), envelope(i, g.D_M + 1.000001 * g.epsilon),
                                      g.Omega(i)});
  const double scale = ctx.spec.checks.bound_scale;
  EnvelopeCheck env(n, envelope, g.U, g.D_M, scale, floor);
  TailMax tail(ctx.figures.tail_start);
  DecayFit decay(n, g.D_M, ctx.decay_window);
  auto checks = observe_all(env, tail, decay);
  SimulationOutcome outcome;
  const bool audited = is_audited(ctx.spec, c.id) && ctx.loop.kind == LoopKind::ContinuousSine;
  SimResult sim;
  TrajectoryRecorder coarse{n, {}, {}};
  if (audited) {
    auto with_recorder = observe_all(checks, coarse);
    sim = simulate(ctx.loop, c, adapt(with_recorder));
  } else {
    sim = simulate(ctx.loop, c, adapt(checks));
  }
  outcome.diverged = sim.status == SimStatus::Diverged;
  if (outcome.diverged) outcome.note = "diverged at t = " + std::to_string(sim.time);
  if (audited && !outcome.diverged) {
    TrajectoryComparer cmp{coarse, 1e-9 * ctx.loop.dt};
    const SimResult fine = simulate(ctx.audit_loop, c, adapt(cmp));
    outcome.audit_error = fine.status == SimStatus::Diverged ? INFINITY : cmp.max_diff;
  }
  return judge_case(c, ctx.figures, env.record(), tail, decay, outcome, ctx.spec.checks);
}

}  // namespace esv
