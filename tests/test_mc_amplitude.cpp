// The asymptotic amplitude A_i (judge/asymptotic_amplitude.h): planted signals of known lim sup,
// and the three ways it must refuse a number.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "judge/asymptotic_amplitude.h"
#include "judge/checks.h"
#include "judge/evaluate_case.h"
#include "sim/loop_spec.h"
#include "test_mc_specs.h"

using namespace esv;

namespace {
// Feeds a 1-D DecayFit |ϑ̃(t)| = f(t) on [t0, t1] and returns its estimate.
template <class F>
AmplitudeEstimate planted(F f, double t0, double t1, double window, double tail_start, double delta,
                          double period, double dt = 0.01) {
  DecayFit fit(1, t0, window);
  double tail_max = 0.0;
  for (std::int64_t k = 0; t0 + k * dt <= t1; ++k) {
    const double t = t0 + k * dt;
    const double v = f(t), zero = 0.0;
    fit(t, &zero, &v, &v, 0.0);
    if (t >= tail_start) tail_max = std::max(tail_max, std::abs(v));
  }
  return estimate_asymptotic_amplitude(fit.window_maxima(0), t0, window, tail_start, tail_max,
                                       delta, period);
}
constexpr double kPi = std::numbers::pi;
}  // namespace

TEST_CASE("asymptotic amplitude: a planted sinusoid after a decaying transient",
          "[mc][amplitude]") {
  // 0.02 sin(2π t / 3) + 0.5 e^(-0.05 t): lim sup 0.02; the window must hold >= 1/δ = 20 s.
  const auto f = [](double t) {
    return 0.02 * std::sin(2 * kPi * t / 3.0) + 0.5 * std::exp(-0.05 * t);
  };
  const AmplitudeEstimate a = planted(f, 0.0, 400.0, 4.0, 10.0, 0.05, 3.0);
  REQUIRE(a.status == AmplitudeStatus::Converged);
  // A sampled maximum: within (2π dt / 3)^2 / 2 relative of 0.02, and the transient is gone.
  CHECK(a.value == Approx(0.02).epsilon(3e-4));
  CHECK(a.window_length >= 20.0);
  CHECK(a.window_length >= 4 * 3.0);
  CHECK(a.transient < 0.01 * a.value);
}

TEST_CASE("asymptotic amplitude: a too short horizon is unconverged, never a number",
          "[mc][amplitude]") {
  const auto f = [](double t) {
    return 0.02 * std::sin(2 * kPi * t / 3.0) + 0.5 * std::exp(-0.05 * t);
  };
  // Two windows of >= 20 s each do not fit after T = 10 s in a 45 s horizon.
  const AmplitudeEstimate a = planted(f, 0.0, 45.0, 4.0, 10.0, 0.05, 3.0);
  CHECK(a.status == AmplitudeStatus::Short);
  CHECK(std::isnan(a.value));
  // 150 s fit the windows, but the transient bound 0.5 e^(-0.05 (t_A - 10)) is not below 1% of A.
  const AmplitudeEstimate b = planted(f, 0.0, 150.0, 4.0, 10.0, 0.05, 3.0);
  CHECK(b.status == AmplitudeStatus::Transient);
  CHECK(std::isnan(b.value));
  // A slow drift (the amplitude still growing, by 27% from one 24 s window to the next) is caught
  // by the previous window.
  const auto g = [](double t) { return 0.02 * std::exp(0.01 * t) * std::sin(2 * kPi * t / 3.0); };
  const AmplitudeEstimate c = planted(g, 0.0, 400.0, 4.0, 10.0, 0.05, 3.0);
  CHECK(c.status == AmplitudeStatus::Drift);
  CHECK(std::isnan(c.value));
  // A slow ΔD period lengthens the window: 4 periods of 60 s no longer fit in 400 s.
  const AmplitudeEstimate d = planted(f, 0.0, 400.0, 4.0, 10.0, 0.05, 60.0);
  CHECK(d.status == AmplitudeStatus::Short);
  CHECK(d.window_length >= 240.0);
}

TEST_CASE("asymptotic amplitude: Ex 3.2 in the loop, converged from the centre only when long",
          "[mc][amplitude]") {
  CampaignSpec spec = test::example_3_2(1);
  spec.simulation.horizon = 1500.0;
  spec.plant.theta_lo = Eigen::Vector2d(-1e-3, -1e-3);  // so that the corner start fits σ̄0
  spec.plant.theta_hi = Eigen::Vector2d(1e-3, 1e-3);
  spec.simulation.theta_hat0 = Eigen::Vector2d(0.0, 0.0);  // |ϑ̃(D_M)| = 0: only the ripple
  const CampaignContext ctx = prepare_campaign(spec);
  const Case c = nominal_case(spec);
  const CaseResult r = evaluate_case(ctx, c);
  for (int i = 0; i < 2; ++i) {
    INFO("coordinate " << i + 1);
    REQUIRE(r.amplitude_status[i] == AmplitudeStatus::Converged);
    CHECK(r.amplitude[i] > 0);
    CHECK(r.amplitude[i] <= r.tail_max[i]);
    CHECK(r.refined_over_amplitude[i] == Approx(r.refined_ub[i] / r.amplitude[i]));
    CHECK(r.omega_over_amplitude[i] == Approx(r.omega[i] / r.amplitude[i]));
  }
  // The corner start (|ϑ̃(D_M)| = 0.499) at the same horizon still carries its transient.
  spec.simulation.theta_hat0 = Eigen::Vector2d(0.499, -0.499);
  const CaseResult corner = evaluate_case(prepare_campaign(spec), nominal_case(spec));
  CHECK(corner.amplitude_status[0] != AmplitudeStatus::Converged);
  CHECK(std::isnan(corner.amplitude[0]));
}
