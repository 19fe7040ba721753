// The scalar loops' run-time-n variant (N = kDynamicDim, what n > kMaxSimDimension runs): the same
// template as the fixed-size loops, so forced at small n it must give the fixed-size trajectory.
// At n = 12 it is checked against the independent reference in test_sim_reference.cpp.
#include <catch2/catch.hpp>
#include <vector>

#include "sim/simulate.h"
#include "sim_test_cases.h"

namespace {

struct Trace {
  std::vector<double> t, theta_hat, vartheta_err, y;
  void operator()(const esv::StepView& v) {
    t.push_back(v.t);
    theta_hat.insert(theta_hat.end(), v.theta_hat.begin(), v.theta_hat.end());
    vartheta_err.insert(vartheta_err.end(), v.vartheta_err.begin(), v.vartheta_err.end());
    y.push_back(v.y);
  }
  static constexpr bool needs_output = true;
};

double max_gap(const std::vector<double>& a, const std::vector<double>& b) {
  REQUIRE(a.size() == b.size());
  double g = 0;
  for (std::size_t i = 0; i < a.size(); ++i) g = std::max(g, std::abs(a[i] - b[i]));
  return g;
}

// Runs `spec` through the fixed-size loop and the forced dynamic one; their trajectories agree to
// rounding (the loops are the same code; only the compiler's freedom with constant bounds differs).
void compare_fixed_dynamic(const esv::CampaignSpec& spec) {
  const esv::LoopSpec loop = esv::make_loop_spec(spec, *spec.algorithm.epsilon);
  const esv::Case c = esv::nominal_case(spec);
  Trace fixed, dynamic;
  const auto rf = esv::simulate(loop, c, fixed);
  const auto rd = esv::simulate_dynamic(loop, c, dynamic);
  CHECK(rf.status == rd.status);
  CHECK(rf.steps == rd.steps);
  REQUIRE(fixed.t == dynamic.t);
  REQUIRE(fixed.t.size() > 100);
  double moved = 0;
  for (std::size_t i = 0; i < fixed.theta_hat.size(); ++i)
    moved = std::max(moved, std::abs(fixed.theta_hat[i] - fixed.theta_hat[i % loop.n]));
  INFO("theta_hat gap " << max_gap(fixed.theta_hat, dynamic.theta_hat) << ", moved " << moved);
  CHECK(moved > 1e-3);
  CHECK(max_gap(fixed.theta_hat, dynamic.theta_hat) <= 1e-13);
  CHECK(max_gap(fixed.vartheta_err, dynamic.vartheta_err) <= 1e-13);
  CHECK(max_gap(fixed.y, dynamic.y) <= 1e-13);
}

}  // namespace

TEST_CASE("dynamic-n loop equals the fixed-size loop: continuous, non-diagonal H (Ex 3.3)",
          "[sim]") {
  auto s = esv::test::example_3_3(40.0);
  s.algorithm.gains *= 20.0;  // move within the short horizon
  compare_fixed_dynamic(s);
}

TEST_CASE("dynamic-n loop equals the fixed-size loop: continuous, square ΔD (cut steps)", "[sim]") {
  auto s = esv::test::example_3_2(30.0);
  s.algorithm.gains *= 20.0;
  s.plant.mu = 0.05;
  s.simulation.delay.kind = esv::DelayProfileKind::Square;
  compare_fixed_dynamic(s);
}

TEST_CASE("dynamic-n loop equals the fixed-size loop: sampled, n = 3", "[sim]") {
  auto s = esv::test::example_4_2(60.0);
  s.plant.n = 3;
  s.plant.H_bar = Eigen::Matrix3d{{3.0, 0.5, 0.2}, {0.5, 2.0, 0.1}, {0.2, 0.1, 1.5}};
  s.plant.input_delays = Eigen::Vector3d(0.53, 1.0, 1.5);
  s.algorithm.gains = Eigen::Vector3d(-0.05, -0.08, -0.1);
  s.algorithm.amplitudes = Eigen::Vector3d(0.2, 0.2, 0.25);
  s.simulation.theta_star = Eigen::Vector3d(0.2, -0.1, 0.0);
  s.simulation.theta_hat0 = Eigen::Vector3d(0.5, -0.5, 0.3);
  compare_fixed_dynamic(s);
}

TEST_CASE("simulate runs n > 8 on the dynamic loop and rejects n above its limit", "[sim]") {
  auto s = esv::test::example_4_2(5.0);
  const int n = 12;
  s.plant.n = n;
  s.plant.H_bar = 2.0 * Eigen::MatrixXd::Identity(n, n);
  s.plant.input_delays = Eigen::VectorXd::Constant(n, 1.0);
  s.algorithm.gains = Eigen::VectorXd::Constant(n, -0.01);
  s.algorithm.amplitudes = Eigen::VectorXd::Constant(n, 0.2);
  s.simulation.theta_star = Eigen::VectorXd::Zero(n);
  s.simulation.theta_hat0 = Eigen::VectorXd::Constant(n, 0.5);
  const esv::LoopSpec loop = esv::make_loop_spec(s, 1.0);
  Trace tr;
  CHECK(esv::simulate(loop, esv::nominal_case(s), tr).status == esv::SimStatus::Completed);
  CHECK(tr.theta_hat.size() == tr.t.size() * n);
  CHECK(tr.theta_hat.back() != 0.5);
  // n = 33 (continuous: the sampled loop stops at n = 30 by itself) passes validate() and is
  // refused by the dimension limit, with a message that says so.
  auto b = esv::test::example_3_2(3.0);  // a horizon past D_M + one step (validate)
  const int m = esv::kMaxDynamicDim + 1;
  b.plant.n = m;
  b.plant.H_bar = 2.0 * Eigen::MatrixXd::Identity(m, m);
  b.plant.input_delays = Eigen::VectorXd::Constant(m, 0.5);
  b.algorithm.gains = Eigen::VectorXd::Constant(m, -0.003);
  b.algorithm.amplitudes = Eigen::VectorXd::Constant(m, 0.3);
  b.simulation.theta_star = Eigen::VectorXd::Zero(m);
  b.simulation.theta_hat0 = Eigen::VectorXd::Zero(m);
  const esv::LoopSpec big = esv::make_loop_spec(b, 0.25);
  CHECK_THROWS_WITH(esv::simulate(big, esv::nominal_case(b)),
                    Catch::Contains("exceeds the simulator's limit 32"));
}
