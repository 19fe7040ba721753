#include "bounds/guarantee.h"

#include <fmt/core.h>

#include <cmath>
#include <limits>

#include "bounds/assumptions.h"
#include "bounds/conditions.h"
#include "bounds/epsilon_star.h"
#include "core/input_error.h"

namespace esv {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::VectorXd to_theta(const Eigen::MatrixXd& U, const Eigen::VectorXd& v) {
  return U.cwiseAbs().transpose() * v;  // Σ_j |b_ji| v_j
}
}  // namespace

double Guarantee::envelope(int i, double t, double initial_abs) const {
  if (!feasible || i < 0 || i >= n || !(initial_abs >= 0.0) || initial_abs > sigma0(i)) return kInf;
  const double x = initial_abs;
  const double e = epsilon;
  if (t <= D_M + e) return x + 2.0 * g(i);  // first window (and the frozen part before D_M)
  const double Xi = x + 3.0 * g(i);
  if (t <= D_M + D_iM(i) + e)  // second window
    return (1.0 + growth_rate(i) * D_iM(i)) * Xi + D_iM(i) * W(i) + g(i);
  // Third window: e^(-δ (t - D_M - D_iM - ε)) e^(growth D_iM) Ξ + Ω; for the theorems δ = growth
  // and this is eq65a's e^(-δ (t - D_M - 2 D_iM - ε)) Ξ + Ω.
  return std::exp(-delta(i) * (t - D_M - D_iM(i) - e) + growth_rate(i) * D_iM(i)) * Xi + Omega(i);
}

double Guarantee::envelope_theta(int i, double t, const Eigen::VectorXd& initial_abs) const {
  if (!feasible || i < 0 || i >= n || initial_abs.size() != n) return kInf;
  double s = 0.0;
  for (int j = 0; j < n; ++j) s += std::abs(U(j, i)) * envelope(j, t, initial_abs(j));
  return s;
}

double Guarantee::finite_time(int i, double delta_omega) const {
  if (!feasible || i < 0 || i >= n || !(delta_omega > 0.0)) return kInf;
  const double Xi = sigma0(i) + 3.0 * g(i);
  const double start = D_M + D_iM(i) + epsilon;
  // Remark 2, with the corollaries' e^(|k| h_M D_M) factor kept in Ξ.
  const double T = start + (growth_rate(i) * D_iM(i) - std::log(delta_omega / Xi)) / delta(i);
  return std::max(T, start);
}

Guarantee compute_guarantee(const CampaignSpec& spec, std::optional<double> epsilon,
                            std::optional<FormulaVariant> variant) {
  const FormulaVariant var = variant.value_or(spec.guarantee.variant);
  const CheckedInputs chk = check_assumptions(spec, var);
  const FormulaInputs& in = chk.formula;

  Guarantee G;
  G.theorem = in.theorem;
  G.variant = var;
  G.n = in.n;
  G.inputs = in;
  G.U = chk.diag.U;
  G.h_bar = chk.diag.h_bar;
  G.pairing = chk.diag.coordinate;
  G.channel_rule = chk.diag.rule;
  G.pairing_warning = chk.pairing_warning;
  G.multipliers = chk.multipliers;
  G.epsilon_rule = chk.epsilon_rule;
  G.warnings = chk.warnings;
  G.sigma0 = spec.guarantee.sigma0;
  G.sigma = spec.guarantee.sigma;

  const EpsilonStar es = epsilon_star(in, G.sigma0, G.sigma);
  G.eps_star = es.value;
  if (es.value)
    G.eps_star_admissible =
        chk.needs_admissible_epsilon
            ? largest_admissible_epsilon(in.nominal_delay, chk.multipliers, *es.value)
            : es.value;

  // Which ε: argument, then the file's ε, then its q, then ε* (admissible).
  const double tol = spec.guarantee.commensurability_tol;
  std::string key;
  if (epsilon) {
    G.epsilon = *epsilon;
    G.epsilon_source = "argument";
    key = "--epsilon";
  } else if (spec.algorithm.epsilon) {
    G.epsilon = *spec.algorithm.epsilon;
    G.epsilon_source = "algorithm.epsilon";
    key = "algorithm.epsilon";
  } else if (spec.algorithm.q) {
    if (*spec.algorithm.q < 1)
      throw InputError(spec.source_file, "algorithm.q", "q must be a positive integer");
    G.epsilon = epsilon_from_q(in.nominal_delay, chk.multipliers, *spec.algorithm.q);
    G.epsilon_source = "algorithm.q";
    G.q = *spec.algorithm.q;
  } else if (G.eps_star_admissible) {
    G.epsilon = *G.eps_star_admissible;
    G.epsilon_source =
        chk.needs_admissible_epsilon ? "largest admissible epsilon <= epsilon*" : "epsilon*";
  }
  if (!key.empty()) {
    if (!(G.epsilon > 0.0) || !std::isfinite(G.epsilon))
      throw InputError(spec.source_file, key, fmt::format("epsilon = {} must be > 0", G.epsilon));
    if (chk.needs_admissible_epsilon) {
      G.q = admissible_q(in.nominal_delay, chk.multipliers, G.epsilon, tol);
      if (!G.q) {
        const auto below = largest_admissible_epsilon(in.nominal_delay, chk.multipliers, G.epsilon);
        throw InputError(spec.source_file, key,
                         fmt::format("epsilon = {} is not admissible: need {}; the nearest "
                                     "admissible value below is {}",
                                     G.epsilon, chk.epsilon_rule, below.value_or(0.0)));
      }
    }
  } else if (chk.needs_admissible_epsilon && G.epsilon > 0.0 && !G.q) {
    G.q = admissible_q(in.nominal_delay, chk.multipliers, G.epsilon, tol);
  }

  if (!es.value) {
    G.feasible = false;
    G.reason = "no guarantee: " + es.reason;
  }
  if (G.epsilon > 0.0) {
    const ConditionValues v = evaluate_conditions(in, G.epsilon, G.sigma0, G.sigma);
    G.D_M = v.D_M;
    G.delta = v.decay_rate;
    G.growth_rate = v.growth_rate;
    G.D_iM = v.D_iM;
    G.g = v.g;
    G.W = v.W;
    G.Omega = v.Omega;
    G.Phi1 = v.Phi1;
    G.Phi2 = v.Phi2;
    G.Omega_theta = to_theta(G.U, v.Omega);
    G.feasible = v.holds();
    if (!G.feasible)
      G.reason = fmt::format("no guarantee at epsilon = {}: {}", G.epsilon, condition_failure(v));
  } else {
    // No ε to evaluate at: report the rates, which do not depend on ε.
    const ConditionValues v = evaluate_conditions(in, 0.0, G.sigma0, G.sigma);
    G.delta = v.decay_rate;
    G.growth_rate = v.growth_rate;
  }
  if (G.feasible) {
    const double margin =
        spec.guarantee.finite_time_margin > 0.0 ? spec.guarantee.finite_time_margin : 0.1;
    G.finite_time_T.resize(G.n);
    for (int i = 0; i < G.n; ++i) G.finite_time_T(i) = G.finite_time(i, margin * G.Omega(i));
    const RefinedBound r =
        refine_bound(in, G.epsilon, G.sigma0, spec.guarantee.beta, spec.guarantee.gamma);
    G.trace = r.trace;
    G.refinement_stop = r.stop_reason;
    if (r.B) {
      G.refined_B = *r.B;
      G.refined_B_theta = to_theta(G.U, *r.B);
    }
  }
  return G;
}

}  // namespace esv
