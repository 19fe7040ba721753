#include "bounds/theorem2.h"

#include <cmath>
#include <numbers>

#include "bounds/delta_terms.h"

namespace esv {

ConditionValues theorem2_conditions(const FormulaInputs& in, double epsilon,
                                    const Eigen::VectorXd& sigma0, const Eigen::VectorXd& sigma) {
  const int n = in.n;
  const DeltaTerms t = delta_terms(in, sigma);
  const Eigen::ArrayXd abs_a = in.a.array().abs();
  const Eigen::ArrayXd abs_k = in.k.array().abs();
  const double two_n = std::ldexp(1.0, n);
  const double c = (std::ldexp(1.0, n - 1) + 1.0) * t.Delta1 / two_n;  // Theorem 2: Δ̃ prefactor
  const double Delta1_tilde = c * t.sum1;
  const double Delta2_tilde = c * t.sum2;

  ConditionValues v;
  const Eigen::ArrayXd delta = (in.k.array() * in.h_abs.array()).abs();
  const Eigen::ArrayXd D_iM = in.nominal_delay.array() + epsilon / two_n;
  const Eigen::ArrayXd W =
      epsilon * abs_k / abs_a * (delta * t.Delta1 / 2.0 + Delta1_tilde + Delta2_tilde) +
      in.kappa * abs_k * t.norm_sigma;
  const Eigen::ArrayXd g = epsilon * abs_k * t.Delta1 / (2.0 * abs_a);
  const Eigen::ArrayXd growth = (delta * D_iM).exp();
  v.Phi1 = (delta * D_iM - 1.0 / std::numbers::e).matrix();  // eq108
  v.Phi2 = (growth * (sigma0.array() + 3.0 * g + W / delta) + g - sigma.array()).matrix();
  v.Omega = (growth * W / delta + g).matrix();  // eq74a (Θ_i)
  v.D_iM = D_iM.matrix();
  v.g = g.matrix();
  v.W = W.matrix();
  v.growth_rate = delta.matrix();
  v.decay_rate = delta.matrix();
  v.D_M = in.nominal_delay.maxCoeff();  // eq55c: D_M = max D_i
  return v;
}

}  // namespace esv
