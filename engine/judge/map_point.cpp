#include "judge/map_point.h"

#include <algorithm>
#include <cmath>

#include "bounds/assumptions.h"
#include "bounds/guarantee.h"
#include "core/input_error.h"

namespace esv::map {

namespace {

std::vector<double> to_std(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

// The ε of the point as the campaign fixes it (see map_point.h); 0 if none.
double point_epsilon(const CampaignSpec& spec, const CheckedInputs* chk, std::string& why) {
  if (spec.algorithm.epsilon) return *spec.algorithm.epsilon;
  if (!chk) {
    why = "no epsilon: the file gives q, which needs the assumptions";
    return 0.0;
  }
  if (spec.algorithm.q)
    return epsilon_from_q(chk->formula.nominal_delay, chk->multipliers, *spec.algorithm.q);
  const Guarantee g = compute_guarantee(spec);
  if (g.eps_star_admissible) return *g.eps_star_admissible;
  why = "no epsilon: the file gives none and epsilon* does not exist";
  return 0.0;
}

}  // namespace

PointAnalysis analyse_point(const CampaignSpec& spec) {
  PointAnalysis a;
  std::optional<CheckedInputs> chk;
  try {
    chk = check_assumptions(spec, spec.guarantee.variant);
    a.assumptions_ok = true;
  } catch (const InputError& e) {
    a.reason = "assumption: " + e.key() + ": " + e.reason();
  }
  std::string why;
  try {
    a.epsilon = point_epsilon(spec, chk ? &*chk : nullptr, why);
  } catch (const InputError& e) {
    why = e.key() + ": " + e.reason();
  }
  if (!(a.epsilon > 0)) {
    a.sim_reason = why;
    if (a.reason.empty()) a.reason = why;
    return a;
  }
  if (chk) {
    a.eps_cert = a.epsilon;
    if (chk->needs_admissible_epsilon &&
        !admissible_q(chk->formula.nominal_delay, chk->multipliers, a.epsilon,
                      spec.guarantee.commensurability_tol))
      a.eps_cert =
          largest_admissible_epsilon(chk->formula.nominal_delay, chk->multipliers, a.epsilon)
              .value_or(0.0);
    a.a5_ok = a.eps_cert == a.epsilon;
    try {
      CampaignSpec s = spec;
      s.algorithm.epsilon.reset();
      s.algorithm.q.reset();
      const Guarantee g = compute_guarantee(s, a.eps_cert);
      a.eps_star = g.eps_star;
      a.eps_star_admissible = g.eps_star_admissible;
      a.feasible = g.feasible;
      a.D_M = g.D_M;
      a.delta = to_std(g.delta);
      if (g.D_iM.size() == g.n) {
        a.delay_product = (g.growth_rate.array() * g.D_iM.array()).maxCoeff();
        a.phi1_max = g.Phi1.maxCoeff();
        a.omega = to_std(g.Omega);
      }
      if (g.refined_B) a.refined = to_std(*g.refined_B);
      if (g.finite_time_T.size() == g.n) a.finite_time = to_std(g.finite_time_T);
      if (!g.feasible) a.reason = g.reason;
    } catch (const InputError& e) {
      a.reason = e.key() + ": " + e.reason();
    }
    a.certified = a.feasible && a.a5_ok;
    if (a.feasible && !a.a5_ok)
      a.reason =
          "epsilon not admissible (A5); the figures are at the largest admissible "
          "epsilon below it";
  }
  try {
    a.loop = make_loop_spec(spec, a.epsilon);
  } catch (const InputError& e) {
    a.sim_reason = e.key() + ": " + e.reason();
  }
  return a;
}

void fold_cases(MapRow& row, const std::vector<std::optional<MapCaseResult>>& cases) {
  row.cases = static_cast<std::int64_t>(cases.size());
  double tail = 0, ratio = 0, peak = 0;
  bool any = false, settled = true;
  for (const auto& c : cases) {
    if (!c) {
      ++row.outside_assumptions;
      continue;
    }
    any = true;
    switch (c->outcome) {
      case CaseOutcome::Converged:
        ++row.converged;
        break;
      case CaseOutcome::Diverged:
        ++row.diverged;
        break;
      case CaseOutcome::LeftBox:
        ++row.left_box;
        break;
      case CaseOutcome::Undecided:
        ++row.undecided;
        break;
    }
    row.box_exits += c->box_exit;
    settled &= c->settled;
    row.outside_sigma0 += c->outside_sigma0;
    tail = std::max(tail, c->tail);
    ratio = std::max(ratio, c->tail_ratio);
    peak = std::max(peak, c->peak);
  }
  if (any) {
    row.tail_max = tail;
    row.tail_ratio_max = ratio;
    row.peak_max = peak;
  }
  if (any && settled && row.a.certified && !row.a.refined.empty() && tail > 0 &&
      std::isfinite(tail))
    row.conservatism = *std::max_element(row.a.refined.begin(), row.a.refined.end()) / tail;
}

}  // namespace esv::map
