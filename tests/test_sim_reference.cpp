// Independent cross-check of the continuous loop: a deliberately plain integrator written from
// THEORY.md §1a (trapezoid rule, linear interpolation of a fully stored history, std::sin,
// Eigen dynamic vectors), Richardson-extrapolated from two tiny steps.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "core/diagonalisation.h"
#include "sim/simulate.h"
#include "sim_test_cases.h"

namespace {

// θ̃ at times t_i = D_M + i·out_dt, i = 0..m, by the plain scheme at step dt (out_dt/dt integer).
std::vector<Eigen::VectorXd> reference(const esv::CampaignSpec& s, double dt, double out_dt,
                                       double t_end) {
  const int n = static_cast<int>(s.algorithm.gains.size());
  const double eps = *s.algorithm.epsilon, rho = s.plant.mu * eps, D = s.plant.output_delay;
  const Eigen::VectorXd& din = s.plant.input_delays;
  const Eigen::MatrixXd U = esv::diagonalise(s.plant.H_bar).U;
  const Eigen::MatrixXd& H = s.plant.H_bar;
  const double DM = din.maxCoeff() + D + rho;
  const double pi = std::acos(-1.0);
  auto delta_D = [&](double t) { return rho * std::sin(t); };  // the paper's ΔD = ρ sin t
  std::vector<Eigen::VectorXd> hist;  // θ̂ at D_M + k dt
  hist.push_back(s.simulation.theta_hat0);
  auto theta_hat = [&](double tau) -> Eigen::VectorXd {
    if (tau <= DM) return s.simulation.theta_hat0;
    const double x = (tau - DM) / dt;
    const auto k = static_cast<std::size_t>(x);
    const double w = x - static_cast<double>(k);
    REQUIRE(k + 1 < hist.size());
    return (1 - w) * hist[k] + w * hist[k + 1];
  };
  auto y_at = [&](double tau) {  // y(τ) = Q(θ(τ - D - ΔD(τ)))
    const double r = tau - D - delta_D(tau);
    Eigen::VectorXd S(n);
    for (int i = 0; i < n; ++i) S(i) = s.algorithm.amplitudes(i) * std::sin(2 * pi * (i + 1) * r / eps);
    const Eigen::VectorXd e = theta_hat(r) + U.transpose() * S - s.simulation.theta_star;
    return s.simulation.Q_star + 0.5 * e.dot(H * e);
  };
  auto f = [&](double t) {
    Eigen::VectorXd v(n);
    for (int j = 0; j < n; ++j) {
      const double a = s.algorithm.amplitudes(j);
      v(j) = s.algorithm.gains(j) * (2 / a) * std::sin(2 * pi * (j + 1) * t / eps) *
             y_at(t - din(j));
    }
    return Eigen::VectorXd(U.transpose() * v);
  };
  const auto steps = static_cast<long>(std::llround((t_end - DM) / dt));
  const auto every = static_cast<long>(std::llround(out_dt / dt));
  std::vector<Eigen::VectorXd> out{s.simulation.theta_hat0 - s.simulation.theta_star};
  Eigen::VectorXd fk = f(DM);
  for (long k = 0; k < steps; ++k) {
    const Eigen::VectorXd fk1 = f(DM + (k + 1) * dt);
    hist.push_back(hist.back() + 0.5 * dt * (fk + fk1));
    fk = fk1;
    if ((k + 1) % every == 0) out.push_back(hist.back() - s.simulation.theta_star);
  }
  return out;
}

}  // namespace

TEST_CASE("continuous loop agrees with an independent plain reference (Example 3.2)", "[sim]") {
  const double t_end = 20.0;
  auto spec = esv::test::example_3_2(t_end);
  const double eps = 0.25, out_dt = eps / 4;
  spec.simulation.dt = eps / 256;  // fast integrator at 4x the default step: error ~1e-12
  const esv::LoopSpec loop = esv::make_loop_spec(spec, eps);
  const double DM = esv::estimator_start(loop);
  std::vector<Eigen::VectorXd> fast;
  auto keep = [&](const esv::StepView& v) {
    const double x = (v.t - DM) / out_dt;
    if (v.t >= DM && std::abs(x - std::round(x)) < 1e-9)
      fast.push_back(Eigen::Map<const Eigen::VectorXd>(v.theta_err.data(), 2));
  };
  REQUIRE(esv::simulate(loop, esv::nominal_case(spec), keep).status ==
          esv::SimStatus::Completed);
  const double h = eps / 2048;
  const auto coarse = reference(spec, 2 * h, out_dt, t_end);
  const auto fine = reference(spec, h, out_dt, t_end);
  REQUIRE(fast.size() == fine.size());
  double richardson_gap = 0, diff = 0, moved = 0;
  for (std::size_t i = 0; i < fine.size(); ++i) {
    const Eigen::VectorXd extrapolated = (4 * fine[i] - coarse[i]) / 3;  // order 2 -> higher
    richardson_gap = std::max(richardson_gap, (extrapolated - fine[i]).cwiseAbs().maxCoeff());
    diff = std::max(diff, (extrapolated - fast[i]).cwiseAbs().maxCoeff());
    moved = std::max(moved, (fast[i] - fast[0]).cwiseAbs().maxCoeff());
  }
  INFO("reference self-correction " << richardson_gap << ", |fast - reference| " << diff
                                    << ", largest change of θ̃ " << moved);
  CHECK(moved > 1e-3);                   // the comparison is over a trajectory that moves
  CHECK(diff < 1e-10);                   // agreement far below any bound
  CHECK(diff < 0.01 * richardson_gap);   // and far below the plain scheme's own error
}
