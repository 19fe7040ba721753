#include "bounds/corollary2.h"

#include <cmath>
#include <numbers>

namespace esv {

ConditionValues corollary2_conditions(const FormulaInputs& in, double epsilon,
                                      const Eigen::VectorXd& sigma0, const Eigen::VectorXd& sigma) {
  constexpr double pi = std::numbers::pi;
  const double k = std::abs(in.k(0)), a = std::abs(in.a(0)), mu = in.mu;
  const double s = sigma(0), s0 = sigma0(0);
  const double Delta = 2.0 * k / a * (in.Q_M + in.h_M / 2.0 * (s + a) * (s + a));  // eq109
  const double W_cor = epsilon * (a + (2.0 + 8.0 * mu) * (s + a)) * Delta / (2.0 * a) +
                       mu * 4.0 * pi * (a + mu * pi * a + s);  // eq109
  const double D_M = in.nominal_delay(0) + mu * epsilon;       // eq75a
  const double growth_rate = k * in.h_M;
  const double g = epsilon * Delta / 2.0;
  const double growth = std::exp(growth_rate * D_M);

  ConditionValues v;
  v.Phi1 = Eigen::VectorXd::Constant(1, growth_rate * D_M - 1.0 / std::numbers::e);  // eq76
  v.Phi2 = Eigen::VectorXd::Constant(1, growth * (s0 + 3.0 * g + W_cor) + g - s);    // eq76
  v.Omega = Eigen::VectorXd::Constant(1, growth * W_cor + g);
  v.D_iM = Eigen::VectorXd::Constant(1, D_M);
  v.g = Eigen::VectorXd::Constant(1, g);
  v.W = Eigen::VectorXd::Constant(1, W_cor * growth_rate);  // theorem form (formula_inputs.h)
  v.growth_rate = Eigen::VectorXd::Constant(1, growth_rate);
  v.decay_rate = Eigen::VectorXd::Constant(1, k * in.h_m);  // eq81: decay at |k| h_m
  v.D_M = D_M;
  return v;
}

}  // namespace esv
