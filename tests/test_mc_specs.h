// CampaignSpec values for the mc tests, built in C++ (the campaign parser is the lead's).
#pragma once

#include "core/campaign_spec.h"

namespace esv::test {

// Example 3.2 (Table 2): 2-D, Theorem 1, κ = 0, Q_M = 0.
inline CampaignSpec example_3_2(std::int64_t cases = 100) {
  CampaignSpec s;
  s.name = "ex3_2_test";
  auto& p = s.plant;
  p.n = 2;
  p.theta_lo = Eigen::Vector2d(-0.5, -0.5);
  p.theta_hi = Eigen::Vector2d(0.5, 0.5);
  p.Q_M = 0.0;
  p.H_bar = Eigen::Matrix2d{{2.0, 0.0}, {0.0, 2.0}};
  p.kappa = 0.0;
  p.output_delay = 1.0;
  p.input_delays = Eigen::Vector2d(0.5, 1.0);
  p.mu = 0.005;
  s.algorithm.gains = Eigen::Vector2d(-0.003, -0.003);
  s.algorithm.amplitudes = Eigen::Vector2d(0.3, 0.3);
  s.algorithm.epsilon = 0.25;
  s.guarantee.sigma0 = Eigen::Vector2d(0.5, 0.5);
  s.guarantee.sigma = Eigen::Vector2d(1.0, 1.0);
  s.simulation.horizon = 1500.0;
  s.simulation.theta_star = Eigen::Vector2d(0.0, 0.0);
  s.simulation.theta_hat0 = Eigen::Vector2d(0.5, -0.5);
  s.sampling.cases = cases;
  s.sampling.seed = 42;
  return s;
}

// Example 3.3 map with uncertainty (Table 3, uncertain row): H̄ negative definite, κ = 0.2.
inline CampaignSpec example_3_3_uncertain(std::int64_t cases = 100) {
  CampaignSpec s = example_3_2(cases);
  s.name = "ex3_3_test";
  s.plant.theta_lo = Eigen::Vector2d(-0.3, 0.7);
  s.plant.theta_hi = Eigen::Vector2d(0.3, 1.3);
  s.plant.Q_M = 1.0;
  s.plant.H_bar = Eigen::Matrix2d{{-2.0, -2.0}, {-2.0, -4.0}};
  s.plant.channel_order = ChannelOrder::Ascending;  // the paper's pairing (channel 1: h̄ = -5.24)
  s.plant.kappa = 0.2;
  s.plant.input_delays = Eigen::Vector2d(0.5, 1.5);
  s.plant.mu = 0.001;
  s.algorithm.gains = Eigen::Vector2d(0.2e-3, 1.35e-3);
  s.simulation.theta_star = Eigen::Vector2d(0.0, 1.0);
  s.simulation.theta_hat0 = Eigen::Vector2d(0.3, 0.7);
  s.sampling.profiles = {DelayProfileKind::None, DelayProfileKind::Constant, DelayProfileKind::Sine,
                         DelayProfileKind::Square, DelayProfileKind::Switching};
  return s;
}

// Example 3.1 under Corollary 2: 1-D, h ∈ [1, 3], Q_M = 0.5.
inline CampaignSpec example_3_1_corollary2(std::int64_t cases = 100) {
  CampaignSpec s;
  s.name = "ex3_1_test";
  auto& p = s.plant;
  p.n = 1;
  p.theta_lo = Eigen::VectorXd::Constant(1, -0.5);
  p.theta_hi = Eigen::VectorXd::Constant(1, 0.5);
  p.Q_M = 0.5;
  p.H_bar = Eigen::MatrixXd::Constant(1, 1, 2.0);
  p.h_m = 1.0;
  p.h_M = 3.0;
  p.output_delay = 1.0;
  p.input_delays = Eigen::VectorXd::Constant(1, 1.0);
  p.mu = 0.01;
  s.algorithm.gains = Eigen::VectorXd::Constant(1, -0.003);
  s.algorithm.amplitudes = Eigen::VectorXd::Constant(1, 0.3);
  s.algorithm.epsilon = 0.74;
  s.guarantee.theorem = Theorem::Corollary2;
  s.guarantee.sigma0 = Eigen::VectorXd::Constant(1, 0.5);
  s.guarantee.sigma = Eigen::VectorXd::Constant(1, 1.0);
  s.simulation.horizon = 3000.0;
  s.simulation.theta_star = Eigen::VectorXd::Constant(1, 0.0);
  s.simulation.theta_hat0 = Eigen::VectorXd::Constant(1, 0.5);
  s.sampling.cases = cases;
  s.sampling.seed = 7;
  return s;
}

}  // namespace esv::test
