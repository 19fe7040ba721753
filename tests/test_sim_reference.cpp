// Independent cross-check of the continuous loop: a deliberately plain integrator written from
// docs/theory.md §1a (trapezoid rule, linear interpolation of a fully stored history, std::sin,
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
  const Eigen::MatrixXd U = esv::plant_diagonalisation(s.plant).U;
  const Eigen::MatrixXd H = s.simulation.H ? *s.simulation.H : s.plant.H_bar;
  const double DM = din.maxCoeff() + D + rho;
  const double pi = std::acos(-1.0);
  const auto& prof = s.simulation.delay;
  REQUIRE(
      (prof.kind == esv::DelayProfileKind::Sine || prof.kind == esv::DelayProfileKind::Constant));
  auto delta_D = [&](double t) {
    return prof.kind == esv::DelayProfileKind::Constant
               ? rho * prof.amplitude
               : rho * prof.amplitude * std::sin(prof.nu * t + prof.phi);
  };
  // Corollary 2: S(t) = a sin(ω(t + D^in + D)).
  const double shift = s.guarantee.theorem == esv::Theorem::Corollary2 ? din(0) + D : 0.0;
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
    for (int i = 0; i < n; ++i)
      S(i) = s.algorithm.amplitudes(i) * std::sin(2 * pi * (i + 1) * (r + shift) / eps);
    const Eigen::VectorXd e = theta_hat(r) + U.transpose() * S - s.simulation.theta_star;
    return s.simulation.Q_star + 0.5 * e.dot(H * e);
  };
  auto f = [&](double t) {
    Eigen::VectorXd v(n);
    for (int j = 0; j < n; ++j) {
      const double a = s.algorithm.amplitudes(j);
      v(j) =
          s.algorithm.gains(j) * (2 / a) * std::sin(2 * pi * (j + 1) * t / eps) * y_at(t - din(j));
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

namespace {
// Runs the fast integrator at `dt` and the reference (Richardson from h, 2h) and compares θ̃
// every out_dt. The fast error at its step is ~1e-12; the plain scheme's own error ~1e-9.
// abs_tol: the agreement asked for; 1e-10 where the reference resolves that (n = 2).
void compare_with_reference(esv::CampaignSpec spec, double dt, double h, double t_end,
                            double abs_tol = 1e-10) {
  const int n = static_cast<int>(spec.algorithm.gains.size());
  const double eps = *spec.algorithm.epsilon, out_dt = eps / 4;
  spec.simulation.horizon = t_end;
  spec.simulation.dt = dt;
  const esv::LoopSpec loop = esv::make_loop_spec(spec, eps);
  const double DM = esv::estimator_start(loop);
  std::vector<Eigen::VectorXd> fast;
  auto keep = [&](const esv::StepView& v) {
    const double x = (v.t - DM) / out_dt;
    if (v.t >= DM && std::abs(x - std::round(x)) < 1e-9)
      fast.push_back(Eigen::Map<const Eigen::VectorXd>(v.theta_err.data(), n));
  };
  REQUIRE(esv::simulate(loop, esv::nominal_case(spec), keep).status == esv::SimStatus::Completed);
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
  CHECK(moved > 1e-3);    // the comparison is over a trajectory that moves
  CHECK(diff < abs_tol);  // agreement far below any bound
  // ... and well below the plain scheme's own error. (Its Richardson residual is limited by the
  // DDE kinks, which it does not treat: ~1e-11..1e-10 here, while the fast integrator's own
  // step-halving differences are ~1e-13, see test_sim_continuous.)
  CHECK(diff < 0.05 * richardson_gap);
}
}  // namespace

TEST_CASE("continuous loop agrees with an independent plain reference (Example 3.2)", "[sim]") {
  // ΔD = ρ sin t, small ω_1 ρ: the rotation fast paths.
  compare_with_reference(esv::test::example_3_2(), 0.25 / 256, 0.25 / 2048, 20.0);
}

TEST_CASE("continuous loop agrees with the reference on its generic paths", "[sim]") {
  // μ = .05 makes ω_1 ρ > 0.1 (full sine for S(τ)); a constant ΔD takes the generic profile path.
  auto s = esv::test::example_3_2();
  s.plant.mu = 0.05;
  s.simulation.delay.kind = esv::DelayProfileKind::Constant;
  s.simulation.delay.amplitude = -0.7;
  compare_with_reference(s, 0.25 / 256, 0.25 / 2048, 20.0);
}

TEST_CASE("continuous loop agrees with the reference: Corollary 2's phase shift (Ex 3.1)",
          "[sim]") {
  compare_with_reference(esv::test::example_3_1(), 0.74 / 256, 0.74 / 2048, 20.0);
}

TEST_CASE("continuous loop at n = 12 (the dynamic-n variant) agrees with the reference", "[sim]") {
  // Beyond the fixed-size loops (n <= 8): a coupled H̄ (tridiagonal, so U is not I), distinct
  // input delays. Steps scaled so that ω_12 dt matches the n = 2 cases above.
  auto s = esv::test::example_3_2();
  const int n = 12;
  s.plant.n = n;
  Eigen::MatrixXd H = 2.0 * Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i + 1 < n; ++i) H(i, i + 1) = H(i + 1, i) = 0.1;
  s.plant.H_bar = H;
  s.plant.input_delays = Eigen::VectorXd::LinSpaced(n, 0.3, 0.85);
  s.plant.output_delay = 0.5;
  s.algorithm.gains = Eigen::VectorXd::Constant(n, -0.02);
  s.algorithm.amplitudes = Eigen::VectorXd::Constant(n, 0.2);
  s.algorithm.epsilon = 2.0;
  s.simulation.theta_star = Eigen::VectorXd::Zero(n);
  s.simulation.theta_hat0 = Eigen::VectorXd::LinSpaced(n, 0.5, -0.5);
  REQUIRE(n > esv::kMaxSimDimension);
  // The plain reference is far less accurate here (ω_12 = 12 ω_1: its Richardson self-correction
  // is ~2e-8, measured), so the absolute agreement asked for is 2e-9 (measured 6.5e-10 to t = 7);
  // the relative check (fast within 5% of the reference's own correction) is unchanged.
  compare_with_reference(s, 2.0 / 2048, 2.0 / 16384, 5.0, 2e-9);
}
