// The refined ultimate bound of Remark 3, made precise for n-D in docs/theory.md §4:
//   1. σ̄ := least fixed point of F(σ̄)_i = σ̄_i + Φ2_i(σ̄), iterated from σ̄0 (F is increasing);
//   2. B_i := Ω_i(σ̄) (Θ_i for Theorem 2, UB for the corollaries);
//   3. if every B_i < σ̄0_i - β: σ̄0_i := B_i + β and repeat, until every B_i fell by < γ.
// B is an infimum: for σ̄ a hair above the fixed point (Φ2 < 0 strictly) Ω is a hair above B.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "bounds/formula_inputs.h"

namespace esv {

struct RefinementStep {
  Eigen::VectorXd sigma0;  // σ̄0 of this round
  Eigen::VectorXd sigma;   // least solution of Φ2 = 0
  Eigen::VectorXd bound;   // B of this round
  int fixed_point_iterations = 0;
};

struct RefinedBound {
  std::optional<Eigen::VectorXd> B;  // none when step 1 diverges in the first round
  std::vector<RefinementStep> trace;
  std::string stop_reason;
};

// Least σ̄ >= σ̄0 with Φ2(σ̄) = 0 at this ε (step 1), or none when the iteration diverges.
std::optional<Eigen::VectorXd> least_sigma(const FormulaInputs& in, double epsilon,
                                           const Eigen::VectorXd& sigma0,
                                           int* iterations = nullptr);

RefinedBound refine_bound(const FormulaInputs& in, double epsilon, const Eigen::VectorXd& sigma0,
                          double beta, double gamma);

}  // namespace esv
