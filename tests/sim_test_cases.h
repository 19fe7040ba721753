// Campaign specs of the paper's examples, built in C++ for the simulator tests (no parser).
#pragma once

#include <Eigen/Dense>

#include "core/campaign_spec.h"

namespace esv::test {

// Example 3.2 (Table 2, Figure 2): n = 2, Theorem 1, ΔD = ρ sin t, ε = 1/4, μ = .005.
inline CampaignSpec example_3_2(double horizon = 200.0) {
  CampaignSpec s;
  s.source_file = "ex3_2(test)";
  s.plant.n = 2;
  s.plant.H_bar = Eigen::Matrix2d{{2.0, 0.0}, {0.0, 2.0}};
  s.plant.output_delay = 1.0;
  s.plant.input_delays = Eigen::Vector2d(0.5, 1.0);
  s.plant.mu = 0.005;
  s.algorithm.dither = Dither::Sine;
  s.algorithm.gains = Eigen::Vector2d(-0.003, -0.003);
  s.algorithm.amplitudes = Eigen::Vector2d(0.3, 0.3);
  s.algorithm.epsilon = 0.25;
  s.guarantee.theorem = Theorem::Theorem1;
  s.simulation.horizon = horizon;
  s.simulation.theta_star = Eigen::Vector2d(0.0, 0.0);
  s.simulation.theta_hat0 = Eigen::Vector2d(0.5, -0.5);
  s.simulation.delay.kind = DelayProfileKind::Sine;
  return s;
}

// Example 3.3 (Figure 3): a maximum, Q* = 1, θ* = (0, 1), H = [[-2,-2],[-2,-4]].
inline CampaignSpec example_3_3(double horizon = 200.0) {
  CampaignSpec s = example_3_2(horizon);
  s.source_file = "ex3_3(test)";
  s.plant.H_bar = Eigen::Matrix2d{{-2.0, -2.0}, {-2.0, -4.0}};
  s.plant.channel_order = ChannelOrder::Ascending;  // the paper's pairing (channel 1: h̄ = -5.24)
  s.plant.input_delays = Eigen::Vector2d(0.5, 1.5);
  s.plant.mu = 0.003;
  s.plant.extremum = Extremum::Maximum;
  s.algorithm.gains = Eigen::Vector2d(0.2e-3, 1.35e-3);
  s.simulation.Q_star = 1.0;
  s.simulation.theta_star = Eigen::Vector2d(0.0, 1.0);
  s.simulation.theta_hat0 = Eigen::Vector2d(0.3, 0.7);
  return s;
}

// Example 3.1 with Corollary 2 (1-D, phase-shifted dither): ε = .74, μ = .01, H = 2.
inline CampaignSpec example_3_1(double horizon = 200.0) {
  CampaignSpec s;
  s.source_file = "ex3_1(test)";
  s.plant.n = 1;
  s.plant.H_bar = Eigen::MatrixXd::Constant(1, 1, 2.0);
  s.plant.output_delay = 1.0;
  s.plant.input_delays = Eigen::VectorXd::Constant(1, 1.0);
  s.plant.mu = 0.01;
  s.algorithm.dither = Dither::Sine;
  s.algorithm.gains = Eigen::VectorXd::Constant(1, -0.003);
  s.algorithm.amplitudes = Eigen::VectorXd::Constant(1, 0.3);
  s.algorithm.epsilon = 0.74;
  s.guarantee.theorem = Theorem::Corollary2;
  s.simulation.horizon = horizon;
  s.simulation.theta_star = Eigen::VectorXd::Zero(1);
  s.simulation.theta_hat0 = Eigen::VectorXd::Constant(1, 0.5);
  s.simulation.delay.kind = DelayProfileKind::Sine;
  return s;
}

// Example 4.2 (Table 5): sampled-data, n = 2, D = 2, a = .2, k = -.01, ε = .1.
inline CampaignSpec example_4_2(double horizon = 200.0) {
  CampaignSpec s;
  s.source_file = "ex4_2(test)";
  s.plant.n = 2;
  s.plant.H_bar = Eigen::Matrix2d{{2.0, 0.0}, {0.0, 2.0}};
  s.plant.input_delays = Eigen::Vector2d(2.0, 2.0);
  s.algorithm.dither = Dither::Square;
  s.algorithm.gains = Eigen::Vector2d(-0.01, -0.01);
  s.algorithm.amplitudes = Eigen::Vector2d(0.2, 0.2);
  s.algorithm.epsilon = 0.1;
  s.guarantee.theorem = Theorem::Theorem2;
  s.simulation.horizon = horizon;
  s.simulation.theta_star = Eigen::Vector2d(0.0, 0.0);
  s.simulation.theta_hat0 = Eigen::Vector2d(1.0, -1.0);
  s.simulation.delay.kind = DelayProfileKind::None;
  return s;
}

}  // namespace esv::test
