#include "search/objectives.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "judge/case_checks.h"
#include "sim/simulate.h"

namespace esv {

const char* to_string(Objective o) {
  switch (o) {
    case Objective::Asymptotic:
      return "asymptotic";
    case Objective::Tail:
      return "tail";
    case Objective::Envelope:
      return "envelope";
    case Objective::Decay:
      return "decay";
  }
  return "?";
}

std::optional<Objective> parse_objective(const std::string& s) {
  for (Objective o : all_objectives())
    if (s == to_string(o)) return o;
  return std::nullopt;
}

double Evaluation::score(Objective o) const {
  const double v = value(o);
  if (std::isnan(v)) return -std::numeric_limits<double>::infinity();
  return minimised(o) ? -v : v;
}

namespace {

// EnvelopeCheck (no floor: every step exact) from D_M + ε on, fed StepViews.
struct LateEnvelope {
  EnvelopeCheck<CaseEnvelope> check;
  void operator()(const StepView& s) {
    check(s.t, s.theta_hat.data(), s.theta_err.data(), s.vartheta_err.data(), s.y);
  }
};

// max over i of a[i] / b[i] (NaN entries skipped; NaN when none).
double worst_over(const std::vector<double>& a, const std::vector<double>& b) {
  double w = NAN;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    const double r = a[i] / b[i];
    if (!std::isnan(r) && !(r <= w)) w = r;
  }
  return w;
}

}  // namespace

void fill_objectives(Evaluation& e, double envelope) {
  const CaseResult& r = e.result;
  const bool judged = r.status == CaseStatus::Pass || r.status == CaseStatus::Violation ||
                      r.status == CaseStatus::Inconclusive;
  for (double& v : e.values) v = NAN;
  if (r.status == CaseStatus::Diverged) {
    // Divergence is the worst a case can do to every bound.
    const double inf = std::numeric_limits<double>::infinity();
    e.values[0] = e.values[1] = e.values[2] = inf;
    e.values[3] = -inf;
    return;
  }
  if (!judged) return;
  const int n = static_cast<int>(r.tail_max.size());
  // asymptotic: over the coordinates whose A_i converged (an unconverged A_i is NaN and is
  // skipped): a lower bound on max_i A_i / UB_i, so a reported value is never overstated. A case
  // whose every A_i is unconverged gives none.
  std::vector<double> ub(n);
  for (int i = 0; i < n; ++i) ub[i] = std::isnan(r.refined_ub[i]) ? r.omega[i] : r.refined_ub[i];
  e.values[0] = worst_over(r.amplitude, ub);
  e.values[1] = worst_over(r.tail_max, r.tail_bound);
  e.values[2] = envelope;
  double rate = NAN;
  for (int i = 0; i < n; ++i) {
    const double q = r.decay_rate[i] / r.delta[i];
    if (!std::isnan(q) && !(q >= rate)) rate = q;
  }
  e.values[3] = rate;
}

Evaluation evaluate_candidate(const CampaignContext& ctx, const Case& c) {
  Evaluation e;
  if (auto r = outside_hypothesis(ctx, c)) {
    e.result = std::move(*r);
    return e;
  }
  const Guarantee& g = ctx.guarantee;
  CaseChecks checks = make_case_checks(ctx, c);
  LateEnvelope late{EnvelopeCheck<CaseEnvelope>(
      g.n, CaseEnvelope(g, (g.U * (c.theta_hat0 - c.theta_star)).cwiseAbs(), ctx.loop.dt), g.U,
      g.D_M + g.epsilon, ctx.spec.checks.bound_scale)};
  const auto both = [&](const StepView& s) {
    checks(s);
    late(s);
  };
  const SimResult sim = simulate(ctx.loop, c, both);
  e.result = finish_case(ctx, c, checks, sim);
  e.envelope_after_first_window = late.check.record().saw_nonfinite
                                      ? std::numeric_limits<double>::infinity()
                                      : late.check.record().worst_ratio;
  fill_objectives(e, e.envelope_after_first_window);
  return e;
}

}  // namespace esv
