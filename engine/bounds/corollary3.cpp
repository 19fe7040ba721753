#include "bounds/corollary3.h"

#include <cmath>
#include <numbers>

namespace esv {

ConditionValues corollary3_conditions(const FormulaInputs& in, double epsilon,
                                      const Eigen::VectorXd& sigma0, const Eigen::VectorXd& sigma) {
  const double k = std::abs(in.k(0)), a = std::abs(in.a(0));
  const double s = sigma(0), s0 = sigma0(0);
  const double D = in.nominal_delay(0);
  const double Delta = 2.0 * k / a * (in.Q_M + in.h_M / 2.0 * (s + a) * (s + a));  // eq109
  const double W_cor = epsilon * Delta / 4.0 * (3.0 + 2.0 * s / a);                // Corollary 3
  const double D_iM = D + epsilon / 2.0;
  const double growth_rate = k * in.h_M;
  const double g = epsilon * Delta / 4.0;
  const double growth = std::exp(growth_rate * D_iM);

  ConditionValues v;
  v.Phi1 = Eigen::VectorXd::Constant(1, growth_rate * D_iM - 1.0 / std::numbers::e);
  v.Phi2 = Eigen::VectorXd::Constant(1, growth * (s0 + 3.0 * g + W_cor) + g - s);
  v.Omega = Eigen::VectorXd::Constant(1, growth * W_cor + g);
  v.D_iM = Eigen::VectorXd::Constant(1, D_iM);
  v.g = Eigen::VectorXd::Constant(1, g);
  v.W = Eigen::VectorXd::Constant(1, W_cor * growth_rate);  // theorem form (formula_inputs.h)
  v.growth_rate = Eigen::VectorXd::Constant(1, growth_rate);
  v.decay_rate = Eigen::VectorXd::Constant(1, k * in.h_m);
  v.D_M = D;  // the estimator switches on at D (eq830)
  return v;
}

}  // namespace esv
