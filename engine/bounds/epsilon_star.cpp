#include "bounds/epsilon_star.h"

#include <fmt/core.h>

#include <cmath>

#include "bounds/conditions.h"

namespace esv {

std::string condition_failure(const ConditionValues& v) {
  for (Eigen::Index i = 0; i < v.Phi1.size(); ++i)
    if (!(v.Phi1(i) <= 0.0))
      return fmt::format("Phi1_{} = {:.6g} > 0 (delay too large for the gain)", i + 1, v.Phi1(i));
  for (Eigen::Index i = 0; i < v.Phi2.size(); ++i)
    if (!(v.Phi2(i) < 0.0))
      return fmt::format("Phi2_{} = {:.6g} >= 0 (a priori box sigma_{} too small)", i + 1,
                         v.Phi2(i), i + 1);
  return "";
}

EpsilonStar epsilon_star(const FormulaInputs& in, const Eigen::VectorXd& sigma0,
                         const Eigen::VectorXd& sigma, double rel_tol) {
  EpsilonStar out;
  auto holds = [&](double eps) { return evaluate_conditions(in, eps, sigma0, sigma).holds(); };
  // The formulas are continuous at ε = 0; if they fail there (Φ1 = 0 counts: it then fails for
  // every ε > 0 when μ > 0 or leaves only ε = 0), no ε > 0 works.
  const ConditionValues at_zero = evaluate_conditions(in, 0.0, sigma0, sigma);
  if (!at_zero.holds() || !((at_zero.Phi1.array() < 0.0).all())) {
    std::string why = condition_failure(at_zero);
    if (why.empty()) why = "Phi1 = 0 at epsilon = 0";
    out.reason = "infeasible as epsilon -> 0: " + why;
    return out;
  }
  // Bracket: Φ2 grows at least linearly in ε (g_i does, Δ1 > 0), so doubling ends.
  double lo = 0.0, hi = 1e-3;
  while (holds(hi)) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e12) {
      out.reason = "conditions hold for every epsilon up to 1e12 (check the inputs)";
      return out;
    }
  }
  if (lo == 0.0) {  // shrink until a feasible point is found (it exists by continuity at 0)
    double probe = hi;
    while (!holds(probe)) {
      hi = probe;
      probe /= 2.0;
      if (probe < 1e-300) {
        out.reason = "no feasible epsilon found above 1e-300";
        return out;
      }
    }
    lo = probe;
  }
  while (hi - lo > rel_tol * lo) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (holds(mid) ? lo : hi) = mid;
  }
  out.value = lo;
  return out;
}

}  // namespace esv
