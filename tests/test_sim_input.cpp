#include <catch2/catch.hpp>
#include <cmath>

#include "core/input_error.h"
#include "sim/continuous_loop.h"
#include "sim/simulate.h"
#include "sim/work_estimate.h"
#include "sim_test_cases.h"

namespace {
void expect_input_error(const esv::CampaignSpec& s, const std::string& key) {
  try {
    const esv::LoopSpec loop = esv::make_loop_spec(s, *s.algorithm.epsilon);
    esv::simulate(loop, esv::nominal_case(s));
    FAIL("no InputError for " << key);
  } catch (const esv::InputError& e) {
    CHECK(e.key() == key);
    CHECK(std::string(e.what()).find('\n') == std::string::npos);
  }
}
}  // namespace

TEST_CASE("simulate: bad input is an InputError naming the key", "[sim]") {
  auto s = esv::test::example_3_2(10.0);
  s.simulation.dt = 1.0 + 0.5 - s.plant.mu * 0.25;  // = the smallest delay: not below it
  expect_input_error(s, "simulation.dt");
  // Just below the smallest delay is accepted where the dither allows such a step: ε = 12 s
  // (a quarter period 1.5 s for n = 2) and μ = 0 (smallest delay 1.5 s).
  s.plant.mu = 0.0;
  s.simulation.dt = 1.49;
  CHECK_NOTHROW(esv::simulate(esv::make_loop_spec(s, 12.0), esv::nominal_case(s)));
  // A step above a quarter of the fastest dither period (ε/n = 0.125 s) is refused.
  s = esv::test::example_3_2(10.0);
  s.simulation.dt = 0.6;
  CHECK_THROWS_WITH(esv::simulate(esv::make_loop_spec(s, 0.25), esv::nominal_case(s)),
                    Catch::Contains("simulation.dt") && Catch::Contains("quarter"));
  s.simulation.dt = 0.125 / 4;  // exactly 4 steps per period: accepted
  CHECK_NOTHROW(esv::simulate(esv::make_loop_spec(s, 0.25), esv::nominal_case(s)));
  // A horizon that ends before D_M + one step is refused as bad input (simulation.horizon).
  s = esv::test::example_3_2(1e-3);
  expect_input_error(s, "simulation.horizon");

  s = esv::test::example_3_2(10.0);
  s.algorithm.amplitudes(1) = 0.0;
  expect_input_error(s, "algorithm.amplitudes");

  for (double horizon : {0.0, -1.0, std::nan("")}) {
    s = esv::test::example_3_2(horizon);
    expect_input_error(s, "simulation.horizon");
  }

  s = esv::test::example_3_2(10.0);
  s.simulation.delay.kind = static_cast<esv::DelayProfileKind>(17);
  expect_input_error(s, "simulation.delay.kind");

  s = esv::test::example_3_2(10.0);
  s.algorithm.dither = esv::Dither::Square;  // theorem1 needs sine
  expect_input_error(s, "algorithm.dither");

  s = esv::test::example_3_2(10.0);
  s.simulation.theta_hat0 = Eigen::VectorXd::Zero(3);
  expect_input_error(s, "simulation.theta_hat0");

  s = esv::test::example_4_2(10.0);
  s.plant.output_delay = 1.0;
  expect_input_error(s, "plant.output_delay");
}

TEST_CASE("continuous loop: wrong-sign gains diverge, with the time, without crashing", "[sim]") {
  auto s = esv::test::example_3_2(5000.0);
  s.algorithm.gains = Eigen::Vector2d(0.5, 0.5);
  s.simulation.blowup = 100.0;
  const auto r = esv::simulate(esv::make_loop_spec(s, 0.25), esv::nominal_case(s));
  CHECK(r.status == esv::SimStatus::Diverged);
  CHECK(r.time > esv::estimator_start(esv::make_loop_spec(s, 0.25)));
  CHECK(r.time < 5000.0);
}

TEST_CASE("continuous loop: memory does not grow with the horizon", "[sim]") {
  auto s = esv::test::example_3_2(100.0);
  const auto short_run = esv::simulate(esv::make_loop_spec(s, 0.25), esv::nominal_case(s));
  s.simulation.horizon = 1000.0;
  const auto long_run = esv::simulate(esv::make_loop_spec(s, 0.25), esv::nominal_case(s));
  CHECK(long_run.steps > 9 * short_run.steps);
  CHECK(long_run.state_bytes == short_run.state_bytes);
  // The loop itself and its ring of Hermite intervals, the size work_estimate.cpp predicts for
  // the limits (a history growing with the horizon would hold 32 bytes per step: 8 MB here).
  const esv::LoopSpec loop = esv::make_loop_spec(s, 0.25);
  CHECK(static_cast<double>(long_run.state_bytes) ==
        esv::estimate_case_work(loop).history_bytes + sizeof(esv::ContinuousLoop<2>));
}

namespace {
struct Probe {
  static constexpr bool needs_output = true;
  double first = -1, DM = 0, dt = 0, worst_grid = 0;
  long n = 0;
  bool y_finite = true, moved_before_DM = false;
  double theta0 = 0.5;
  void operator()(const esv::StepView& v) {
    if (n++ == 0) first = v.t;
    const double k = (v.t - DM) / dt;
    worst_grid = std::max(worst_grid, std::abs(k - std::round(k)));
    y_finite = y_finite && std::isfinite(v.y);
    if (v.t < DM && v.theta_hat[0] != theta0) moved_before_DM = true;
  }
};
}  // namespace

TEST_CASE("continuous loop: grid t = D_M + k dt, observers from t = 0, y when asked", "[sim]") {
  auto s = esv::test::example_3_2(10.0);
  const auto loop = esv::make_loop_spec(s, 0.25);
  const double DM = esv::estimator_start(loop);
  Probe probe;
  probe.DM = DM;
  probe.dt = loop.dt;
  const auto r = esv::simulate(loop, esv::nominal_case(s), probe);
  CHECK(probe.first >= 0.0);
  CHECK(probe.first < loop.dt);
  CHECK(probe.worst_grid < 1e-9);
  CHECK(probe.y_finite);
  CHECK_FALSE(probe.moved_before_DM);
  CHECK(r.time == Approx(10.0).margin(loop.dt));
}

TEST_CASE("continuous loop: halving dt keeps a switching profile (audit compares like with like)",
          "[sim]") {
  auto s = esv::test::example_3_2(60.0);
  s.simulation.delay.kind = esv::DelayProfileKind::Switching;
  s.simulation.delay.min_dwell = 0.0;  // one step
  s.simulation.delay.max_dwell = 0.05;
  s.simulation.delay.seed = 9;
  const esv::LoopSpec loop = esv::make_loop_spec(s, 0.25);
  esv::LoopSpec half = loop;
  half.dt = 0.5 * loop.dt;
  struct Last {
    double err = 0;
    void operator()(const esv::StepView& v) { err = v.theta_err[0]; }
  } a, b;
  esv::simulate(loop, esv::nominal_case(s), a);
  esv::simulate(half, esv::nominal_case(s), b);
  // Same ΔD(t): the runs differ only by the step error at the switches (first order there).
  CHECK(std::abs(a.err - b.err) < 1e-6);
  CHECK(a.err != b.err);
}
