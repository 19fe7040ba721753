#include "bounds/paper_examples.h"

#include <cmath>
#include <stdexcept>

namespace esv {

namespace {

Eigen::VectorXd vec(std::initializer_list<double> x) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(x.size()));
  Eigen::Index i = 0;
  for (double e : x) v(i++) = e;
  return v;
}

CampaignSpec base(const std::string& name, Theorem th, Dither d) {
  CampaignSpec s;
  s.name = name;
  s.source_file = "paper:" + name;
  s.guarantee.theorem = th;
  s.algorithm.dither = d;
  s.guarantee.variant = FormulaVariant::Printed;  // the tables use the printed Δ̄2 / Δ̃2
  s.guarantee.beta = 1e-3;
  s.guarantee.gamma = 1e-3;
  return s;
}

// Example 3.1 (eq22): 1-D, Q_M = .5, a = .3, k = -.003, D = D^in = 1, μ = .01, σ0 = .5, σ = 1.
CampaignSpec ex3_1(bool theorem1) {
  CampaignSpec s = base(theorem1 ? "ex3_1_theorem1" : "ex3_1_corollary2",
                        theorem1 ? Theorem::Theorem1 : Theorem::Corollary2, Dither::Sine);
  auto& p = s.plant;
  p.n = 1;
  p.theta_lo = vec({-0.5});
  p.theta_hi = vec({0.5});
  p.Q_M = 0.5;
  p.H_bar = Eigen::MatrixXd::Constant(1, 1, 2.0);
  p.kappa = theorem1 ? 0.47 : 1.0;  // Table 1's κ column; Corollary 2: h ∈ [1, 3]
  p.h_m = 1.0;
  p.h_M = 3.0;
  p.output_delay = 1.0;
  p.input_delays = vec({1.0});
  p.mu = 0.01;
  s.algorithm.gains = vec({-0.003});
  s.algorithm.amplitudes = vec({0.3});
  s.algorithm.epsilon = theorem1 ? 0.1 : 0.74;  // printed ε* (Table 1), the figure's ε = .74
  s.guarantee.sigma0 = vec({0.5});
  s.guarantee.sigma = vec({1.0});
  return s;
}

// Example 3.2 (eq59), Table 2.
CampaignSpec ex3_2() {
  CampaignSpec s = base("ex3_2_theorem1", Theorem::Theorem1, Dither::Sine);
  auto& p = s.plant;
  p.n = 2;
  p.theta_lo = vec({-0.5, -0.5});
  p.theta_hi = vec({0.5, 0.5});
  p.Q_M = 0.0;
  p.H_bar = 2.0 * Eigen::MatrixXd::Identity(2, 2);
  p.kappa = 0.0;
  p.output_delay = 1.0;
  p.input_delays = vec({0.5, 1.0});
  p.mu = 0.005;
  s.algorithm.gains = vec({-0.003, -0.003});
  s.algorithm.amplitudes = vec({0.3, 0.3});
  s.algorithm.epsilon = 0.25;
  s.guarantee.sigma0 = vec({0.5, 0.5});
  s.guarantee.sigma = vec({1.0, 1.0});
  return s;
}

Eigen::MatrixXd ex3_3_H_bar() {
  Eigen::MatrixXd H(2, 2);
  H << -2.0, -2.0, -2.0, -4.0;  // eq82b
  return H;
}

}  // namespace

Eigen::MatrixXd paper_ex3_3_U() {
  Eigen::MatrixXd U(2, 2);
  U << 0.5257, 0.8507, -0.8507, 0.5257;  // as printed after eq82b (four digits)
  return U;
}

namespace {

// Example 3.3 (eq82b, eq60), Table 3.
CampaignSpec ex3_3(bool uncertain) {
  CampaignSpec s =
      base(uncertain ? "ex3_3_uncertain" : "ex3_3_known", Theorem::Theorem1, Dither::Sine);
  auto& p = s.plant;
  p.n = 2;
  p.theta_lo = vec({-0.3633, 1.0 - 0.3633});  // θ* = (0, 1) ± σ0 (eq16a)
  p.theta_hi = vec({0.3633, 1.0 + 0.3633});
  p.Q_M = 1.0;
  p.H_bar = ex3_3_H_bar();
  p.U = paper_ex3_3_U();
  p.extremum = Extremum::Maximum;
  p.kappa = uncertain ? 0.2 : 0.0;
  p.output_delay = 1.0;
  p.input_delays = vec({0.5, 1.5});
  p.mu = uncertain ? 0.001 : 0.003;
  s.algorithm.gains = vec({0.2e-3, 0.135e-2});
  s.algorithm.amplitudes = vec({0.3, 0.3});
  s.algorithm.epsilon = uncertain ? 0.125 : 0.25;
  s.guarantee.sigma0 = vec({0.5, 0.5});
  s.guarantee.sigma = vec({0.6, 1.0});
  return s;
}

// Example 4.1 (eq113-eq115, eq114a), Table 4. `map`: 113, 114 or 115.
CampaignSpec ex4_1(int map, bool theorem2) {
  const std::string name =
      "ex4_1_" + std::to_string(map) + (theorem2 ? "_theorem2" : "_corollary3");
  CampaignSpec s = base(name, theorem2 ? Theorem::Theorem2 : Theorem::Corollary3, Dither::Square);
  auto& p = s.plant;
  p.n = 1;
  p.theta_lo = vec({-1.0});
  p.theta_hi = vec({1.0});
  const double Q_M = map == 113 ? 0.0 : map == 114 ? 0.1 : 1.0;
  const double h_m = map == 113 ? 2.0 : map == 114 ? 1.9 : 1.0;
  const double h_M = map == 113 ? 2.0 : map == 114 ? 2.1 : 3.0;
  p.Q_M = Q_M;
  p.h_m = h_m;
  p.h_M = h_M;
  p.H_bar = Eigen::MatrixXd::Constant(1, 1, 0.5 * (h_m + h_M));
  p.kappa = map == 113 ? 0.0 : map == 114 ? 0.1 : 1.0;  // half the width of the h interval
  p.output_delay = 0.0;
  // Table 4's D column: 1.0, except Theorem 2 with (114): 0.5.
  p.input_delays = vec({(theorem2 && map == 114) ? 0.5 : 1.0});
  p.mu = 0.0;
  s.algorithm.gains = vec({-0.013});
  s.algorithm.amplitudes = vec({0.1});
  // The printed ε* of each row (none for the "-" row).
  if (map == 113) s.algorithm.epsilon = 0.071;
  if (map == 114) s.algorithm.epsilon = theorem2 ? 0.052 : 0.065;
  if (map == 115 && !theorem2) s.algorithm.epsilon = 0.035;
  s.guarantee.sigma0 = vec({1.0});
  s.guarantee.sigma = vec({std::sqrt(2.0)});
  return s;
}

// Example 4.2 (eq2aa), Table 5.
CampaignSpec ex4_2() {
  CampaignSpec s = base("ex4_2_theorem2", Theorem::Theorem2, Dither::Square);
  auto& p = s.plant;
  p.n = 2;
  p.theta_lo = vec({-1.0, -1.0});
  p.theta_hi = vec({1.0, 1.0});
  p.Q_M = 0.0;
  p.H_bar = 2.0 * Eigen::MatrixXd::Identity(2, 2);
  p.kappa = 0.0;
  p.output_delay = 0.0;
  p.input_delays = vec({2.0, 2.0});
  p.mu = 0.0;
  s.algorithm.gains = vec({-0.01, -0.01});
  s.algorithm.amplitudes = vec({0.2, 0.2});
  s.algorithm.epsilon = 0.1;
  s.guarantee.sigma0 = vec({1.0, 1.0});
  s.guarantee.sigma = vec({2.0, 2.0});
  return s;
}

// Example 4.3 (eq27), Table 6.
CampaignSpec ex4_3(bool uncertain) {
  CampaignSpec s =
      base(uncertain ? "ex4_3_uncertain" : "ex4_3_known", Theorem::Theorem2, Dither::Square);
  auto& p = s.plant;
  p.n = 2;
  p.theta_lo = vec({-0.3633, 1.0 - 0.3633});
  p.theta_hi = vec({0.3633, 1.0 + 0.3633});
  p.Q_M = 1.0;
  p.H_bar = ex3_3_H_bar();
  p.U = paper_ex3_3_U();
  p.extremum = Extremum::Maximum;
  p.kappa = uncertain ? 0.2 : 0.0;
  p.output_delay = 0.0;
  p.input_delays = vec({1.5, 2.5});
  p.mu = 0.0;
  s.algorithm.gains = vec({0.6e-3, 0.4e-2});
  s.algorithm.amplitudes = vec({0.3, 0.3});
  s.algorithm.epsilon = uncertain ? 0.25 : 0.5;
  s.guarantee.sigma0 = vec({0.5, 0.5});
  s.guarantee.sigma = vec({0.6, 1.0});
  return s;
}

}  // namespace

const std::vector<std::string>& paper_example_names() {
  static const std::vector<std::string> names = {
      "ex3_1_corollary2",   "ex3_1_theorem1",       "ex3_2_theorem1",     "ex3_3_known",
      "ex3_3_uncertain",    "ex4_1_113_corollary3", "ex4_1_113_theorem2", "ex4_1_114_corollary3",
      "ex4_1_114_theorem2", "ex4_1_115_corollary3", "ex4_1_115_theorem2", "ex4_2_theorem2",
      "ex4_3_known",        "ex4_3_uncertain"};
  return names;
}

CampaignSpec paper_example(const std::string& name) {
  if (name == "ex3_1_corollary2") return ex3_1(false);
  if (name == "ex3_1_theorem1") return ex3_1(true);
  if (name == "ex3_2_theorem1") return ex3_2();
  if (name == "ex3_3_known") return ex3_3(false);
  if (name == "ex3_3_uncertain") return ex3_3(true);
  if (name == "ex4_1_113_corollary3") return ex4_1(113, false);
  if (name == "ex4_1_113_theorem2") return ex4_1(113, true);
  if (name == "ex4_1_114_corollary3") return ex4_1(114, false);
  if (name == "ex4_1_114_theorem2") return ex4_1(114, true);
  if (name == "ex4_1_115_corollary3") return ex4_1(115, false);
  if (name == "ex4_1_115_theorem2") return ex4_1(115, true);
  if (name == "ex4_2_theorem2") return ex4_2();
  if (name == "ex4_3_known") return ex4_3(false);
  if (name == "ex4_3_uncertain") return ex4_3(true);
  throw std::out_of_range("unknown paper example: " + name);
}

}  // namespace esv
