#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "sim/simulate.h"
#include "sim_test_cases.h"

namespace {

// 1-D Corollary 3 loop: H = 2, θ* = 0, Q* = 0, a = .5, k = -.1, ε = 1 (samples every .5 s).
esv::CampaignSpec one_d(double D) {
  esv::CampaignSpec s;
  s.source_file = "hand(test)";
  s.plant.n = 1;
  s.plant.H_bar = Eigen::MatrixXd::Constant(1, 1, 2.0);
  s.plant.input_delays = Eigen::VectorXd::Constant(1, D);
  s.algorithm.dither = esv::Dither::Square;
  s.algorithm.gains = Eigen::VectorXd::Constant(1, -0.1);
  s.algorithm.amplitudes = Eigen::VectorXd::Constant(1, 0.5);
  s.algorithm.epsilon = 1.0;
  s.guarantee.theorem = esv::Theorem::Corollary3;
  s.simulation.horizon = 2.0;
  s.simulation.theta_star = Eigen::VectorXd::Zero(1);
  s.simulation.theta_hat0 = Eigen::VectorXd::Constant(1, 1.0);
  s.simulation.delay.kind = esv::DelayProfileKind::None;
  return s;
}

struct Trace {
  std::vector<double> t, theta_hat, y;
  void operator()(const esv::StepView& v) {
    t.push_back(v.t);
    theta_hat.insert(theta_hat.end(), v.theta_hat.begin(), v.theta_hat.end());
    y.push_back(v.y);
  }
};

Trace run(const esv::CampaignSpec& s) {
  Trace tr;
  const auto r =
      esv::simulate(esv::make_loop_spec(s, *s.algorithm.epsilon), esv::nominal_case(s), tr);
  REQUIRE(r.status == esv::SimStatus::Completed);
  REQUIRE(r.steps == static_cast<std::int64_t>(tr.t.size()));
  return tr;
}

}  // namespace

TEST_CASE("sampled loop: hand-computed 1-D case, D = one sample period", "[sim]") {
  // s_p = p/2, S_p = ±.5 (sq(p/2)), y_p = (θ̂_p + S_p)^2, v_p = (k/a) sq_p y_p on [s_(p+1),
  // s_(p+2)).
  const Trace tr = run(one_d(0.5));
  REQUIRE(tr.t.size() == 5);
  const double v0 = -0.2 * 2.25;       // θ̂ = 1, S = .5
  const double v1 = -0.2 * -1 * 0.25;  // θ̂ = 1, S = -.5
  const double th2 = 1 + 0.5 * v0;     // .775
  const double v2 = -0.2 * (th2 + 0.5) * (th2 + 0.5);
  const double th3 = th2 + 0.5 * v1;  // .8
  const double th4 = th3 + 0.5 * v2;  // .6374375
  const double expect_th[] = {1.0, 1.0, th2, th3, th4};
  const double expect_y[] = {2.25, 0.25, (th2 + 0.5) * (th2 + 0.5), (th3 - 0.5) * (th3 - 0.5),
                             (th4 + 0.5) * (th4 + 0.5)};
  for (int p = 0; p < 5; ++p) {
    CHECK(tr.t[p] == 0.5 * p);
    CHECK(std::abs(tr.theta_hat[p] - expect_th[p]) < 1e-15);
    CHECK(std::abs(tr.y[p] - expect_y[p]) < 1e-15);
  }
  CHECK(expect_th[4] == Approx(0.6374375).epsilon(1e-14));
}

TEST_CASE("sampled loop: delay between samples updates mid-interval (D = .3)", "[sim]") {
  // t_p = s_p + .3: θ̂(s_1) = 1 + v0·.2; θ̂(s_2) = 1 + v0·.5 + v1·.2.
  const Trace tr = run(one_d(0.3));
  const double v0 = -0.2 * 2.25;
  const double th1 = 1 + 0.2 * v0;
  const double v1 = -0.2 * -1 * (th1 - 0.5) * (th1 - 0.5);
  CHECK(std::abs(tr.theta_hat[1] - th1) < 1e-15);
  CHECK(std::abs(tr.theta_hat[2] - (1 + 0.5 * v0 + 0.2 * v1)) < 1e-15);
}

TEST_CASE("sampled loop: D = 0 applies each sample's update at once", "[sim]") {
  const Trace tr = run(one_d(0.0));
  const double v0 = -0.2 * 2.25;
  CHECK(std::abs(tr.theta_hat[1] - (1 + 0.5 * v0)) < 1e-15);
}

TEST_CASE("sampled loop: n = 2, distinct delays, matches a brute-force event sum", "[sim]") {
  auto s = esv::test::example_4_2(30.0);
  s.plant.H_bar = Eigen::Matrix2d{{3.0, 1.0}, {1.0, 2.0}};  // non-trivial U
  s.plant.input_delays = Eigen::Vector2d(0.53, 1.0);        // D_1 off the sample grid
  s.simulation.theta_star = Eigen::Vector2d(0.2, -0.1);
  s.simulation.Q_star = 0.3;
  const esv::LoopSpec loop = esv::make_loop_spec(s, 0.1);
  const Trace tr = run(s);
  // Reference: ϑ̂_i(s) = ϑ̂0_i + Σ_(m >= q_i) v_i^(m) |[t_m^i, t_(m+1)^i) ∩ (-inf, s]|.
  const double h = 0.1 / 4, DM = 1.0;
  const Eigen::Matrix2d U = loop.U, H = s.plant.H_bar;
  const Eigen::Vector2d D = s.plant.input_delays, k = s.algorithm.gains, a = s.algorithm.amplitudes;
  const Eigen::Vector2d vth0 = U * s.simulation.theta_hat0;
  std::vector<Eigen::Vector2d> v;
  double worst = 0;
  for (std::size_t p = 0; p < tr.t.size(); ++p) {
    const double sp = static_cast<double>(p) * h;
    Eigen::Vector2d vth = vth0;
    for (int i = 0; i < 2; ++i)
      for (std::size_t m = 0; m < v.size(); ++m) {
        const double t0 = static_cast<double>(m) * h + D(i), t1 = t0 + h;
        if (t0 < DM - 1e-12) continue;  // before D_M: no update
        vth(i) += v[m](i) * std::max(0.0, std::min(sp, t1) - t0);
      }
    Eigen::Vector2d sq;
    for (int i = 0; i < 2; ++i) {  // sq(2^i p / 4) by floating point, not by bits
      const double u = std::ldexp(1.0, i) * static_cast<double>(p) / 4.0;
      sq(i) = (u - std::floor(u)) < 0.5 ? 1 : -1;
    }
    const Eigen::Vector2d th_hat = U.transpose() * vth;
    const Eigen::Vector2d e = th_hat + U.transpose() * a.cwiseProduct(sq) - s.simulation.theta_star;
    const double y = s.simulation.Q_star + 0.5 * e.dot(H * e);
    v.push_back(k.cwiseQuotient(a).cwiseProduct(sq) * y);
    worst = std::max({worst, std::abs(th_hat(0) - tr.theta_hat[2 * p]),
                      std::abs(th_hat(1) - tr.theta_hat[2 * p + 1]), std::abs(y - tr.y[p])});
  }
  CHECK(tr.theta_hat[2 * (tr.t.size() - 1)] != Approx(s.simulation.theta_hat0(0)));
  CHECK(worst < 1e-13);
}

TEST_CASE("sampled loop: a gain of the wrong sign diverges, reported with its time", "[sim]") {
  auto s = one_d(0.5);
  s.algorithm.gains(0) = 2.0;
  s.simulation.horizon = 1000.0;
  s.simulation.blowup = 10.0;
  const auto r = esv::simulate(esv::make_loop_spec(s, 1.0), esv::nominal_case(s));
  CHECK(r.status == esv::SimStatus::Diverged);
  CHECK(r.time > 0.0);
  CHECK(r.time < 1000.0);
}
