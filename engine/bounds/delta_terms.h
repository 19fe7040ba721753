// Terms shared by Theorems 1 and 2: Δ1 (eq38) and the two sums inside Δ̄1/Δ̄2 (eq38) and
// Δ̃1/Δ̃2 (Theorem 2), before their prefactors 2(1+4μ)Δ1 resp. (2^(n-1)+1)Δ1/2^n.
#pragma once

#include <Eigen/Dense>

#include "bounds/formula_inputs.h"

namespace esv {

struct DeltaTerms {
  double norm_sigma = 0.0;  // ||σ̄||
  double norm_a = 0.0;      // ||a||
  double norm_k_over_a = 0.0;
  double Delta1 = 0.0;  // eq38
  double sum1 = 0.0;    // Σ |h̄_j k_j| σ̄_j/|a_j| + κ ||σ̄|| ||k/a||
  double sum2 = 0.0;    // Σ |h̄_j k_j| + κ X ||k/a||, X = ||σ̄|| (printed) or ||a|| (proof)
};

inline DeltaTerms delta_terms(const FormulaInputs& in, const Eigen::VectorXd& sigma) {
  DeltaTerms t;
  const Eigen::ArrayXd abs_a = in.a.array().abs();
  const Eigen::ArrayXd hk = (in.h_abs.array() * in.k.array()).abs();
  t.norm_sigma = sigma.norm();
  t.norm_a = in.a.norm();
  t.norm_k_over_a = (in.k.array() / in.a.array()).matrix().norm();
  // eq38, first line (|h̄_j|: H̄ may be negative definite, docs/theory.md §1).
  t.Delta1 = in.Q_M + (in.h_abs.array() / 2.0 * (sigma.array() + abs_a).square()).sum() +
             in.kappa / 2.0 * (t.norm_sigma + t.norm_a) * (t.norm_sigma + t.norm_a);
  t.sum1 = (hk * sigma.array() / abs_a).sum() + in.kappa * t.norm_sigma * t.norm_k_over_a;
  // docs/theory.md §2 "printed vs proof": the proof's bound on Y_2i gives X = ||a||.
  const double X = in.variant == FormulaVariant::Printed ? t.norm_sigma : t.norm_a;
  t.sum2 = hk.sum() + in.kappa * X * t.norm_k_over_a;
  return t;
}

}  // namespace esv
