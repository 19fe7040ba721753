// ε* = sup{ε > 0 : Φ1_i(ε) <= 0 and Φ2_i(ε) < 0 for all i} at fixed σ̄0, σ̄ (docs/theory.md §4).
// Φ1 and Φ2 increase with ε (every term of eq24a/eq108 does), so the feasible set is an interval
// (0, ε*) or (0, ε*] and bisection finds its end.
#pragma once

#include <optional>
#include <string>

#include "bounds/formula_inputs.h"

namespace esv {

struct EpsilonStar {
  std::optional<double> value;  // largest ε found feasible; none if infeasible as ε -> 0
  std::string reason;           // why there is none (empty when there is one)
};

// Result to relative width `rel_tol`: `value` is feasible, value * (1 + rel_tol) is not.
EpsilonStar epsilon_star(const FormulaInputs& in, const Eigen::VectorXd& sigma0,
                         const Eigen::VectorXd& sigma, double rel_tol = 1e-13);

// Why the conditions fail at this ε (which condition, which i), or "" when they hold.
std::string condition_failure(const ConditionValues& v);

}  // namespace esv
