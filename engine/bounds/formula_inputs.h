// FormulaInputs: what the closed-form conditions of Theorems 1/2 and Corollaries 2/3 read, already
// in ϑ-coordinates (eq32a) and checked (assumptions.h). ConditionValues: what they give at one ε.
// Notation: docs/theory.md §2-3.
#pragma once

#include <Eigen/Dense>

#include "core/campaign_spec.h"

namespace esv {

struct FormulaInputs {
  Theorem theorem = Theorem::Theorem1;
  FormulaVariant variant = FormulaVariant::Proof;
  int n = 0;
  Eigen::VectorXd h_abs;  // |h̄_i| (theorems); unused by the corollaries
  Eigen::VectorXd k;      // k_i, paired with h̄_i
  Eigen::VectorXd a;      // a_i
  double Q_M = 0.0;
  double kappa = 0.0;             // theorems only
  double mu = 0.0;                // continuous results only (ρ = μ ε)
  Eigen::VectorXd nominal_delay;  // D̄_i = D_i^in + D (continuous) or D_i (sampled)
  double h_m = 0.0, h_M = 0.0;    // corollaries only
};

// Values of every quantity of the chosen result at one ε, σ̄0, σ̄. W is always in the theorem's
// form (eq24b): the corollaries' W (eq109, Corollary 3) equals W/growth_rate, so that the three
// windows and Ω = e^(growth D_iM) W/growth + g read the same for all four results.
struct ConditionValues {
  Eigen::VectorXd Phi1, Phi2;
  Eigen::VectorXd D_iM;  // eq21b / Theorem 2's D_i + ε/2^n / Cor 2's D_M / Cor 3's D + ε/2
  Eigen::VectorXd g;     // ε|k|Δ1/|a| (Thm 1), ε|k|Δ1/(2|a|) (Thm 2), εΔ/2, εΔ/4 (Cor 2, 3)
  Eigen::VectorXd W;     // theorem form, see above
  Eigen::VectorXd Omega;        // eq74 / eq74a / the corollaries' UB
  Eigen::VectorXd growth_rate;  // δ_i = |k_i h̄_i| (theorems), |k| h_M (corollaries)
  Eigen::VectorXd decay_rate;   // δ_i (theorems), |k| h_m (corollaries): the decay rate reported
  double D_M = 0.0;             // time the estimator switches on (eq21b, eq55c)

  // Φ1_i <= 0 and Φ2_i < 0 for every i (eq24a, eq76, eq108, Corollary 3).
  bool holds() const { return (Phi1.array() <= 0.0).all() && (Phi2.array() < 0.0).all(); }
};

}  // namespace esv
