#include "bounds/theorem1.h"

#include <cmath>
#include <numbers>

#include "bounds/delta_terms.h"

namespace esv {

ConditionValues theorem1_conditions(const FormulaInputs& in, double epsilon,
                                    const Eigen::VectorXd& sigma0, const Eigen::VectorXd& sigma) {
  constexpr double pi = std::numbers::pi;
  const int n = in.n;
  const DeltaTerms t = delta_terms(in, sigma);
  const Eigen::ArrayXd abs_a = in.a.array().abs();
  const Eigen::ArrayXd abs_k = in.k.array().abs();
  const Eigen::ArrayXd j = Eigen::ArrayXd::LinSpaced(n, 1.0, n);
  const double norm_ja = (j * in.a.array()).matrix().norm();
  const double mu = in.mu;
  // eq38, Δ2
  const double Delta2 =
      4.0 * pi *
          ((j * in.h_abs.array() * abs_a).abs() * (abs_a + pi * mu * j * abs_a + sigma.array()))
              .sum() +
      4.0 * pi * in.kappa * norm_ja * (t.norm_a + pi * mu * norm_ja + t.norm_sigma);
  const double prefactor = 2.0 * (1.0 + 4.0 * mu) * t.Delta1;
  const double Delta1_bar = prefactor * t.sum1;
  const double Delta2_bar = prefactor * t.sum2;

  ConditionValues v;
  const Eigen::ArrayXd delta = (in.k.array() * in.h_abs.array()).abs();  // eq23b
  const Eigen::ArrayXd D_iM = in.nominal_delay.array() + mu * epsilon;   // eq21b
  // eq24b
  const Eigen::ArrayXd W = epsilon * abs_k / abs_a * (delta * t.Delta1 + Delta1_bar + Delta2_bar) +
                           mu * abs_k / abs_a * Delta2 + in.kappa * abs_k * t.norm_sigma;
  const Eigen::ArrayXd g = epsilon * abs_k * t.Delta1 / abs_a;
  const Eigen::ArrayXd growth = (delta * D_iM).exp();
  v.Phi1 = (delta * D_iM - 1.0 / std::numbers::e).matrix();  // eq24a
  v.Phi2 = (growth * (sigma0.array() + 3.0 * g + W / delta) + g - sigma.array()).matrix();
  v.Omega = (growth * W / delta + g).matrix();  // eq74
  v.D_iM = D_iM.matrix();
  v.g = g.matrix();
  v.W = W.matrix();
  v.growth_rate = delta.matrix();
  v.decay_rate = delta.matrix();
  v.D_M = D_iM.maxCoeff();  // eq21b
  return v;
}

}  // namespace esv
