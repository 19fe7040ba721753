#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "sim/simulate.h"
#include "sim/trajectory_recorder.h"
#include "sim_test_cases.h"

namespace {

// θ̃ at the times D_M + m·spacing, from a run at the given steps per period.
esv::ErrorTrace run_at(const esv::CampaignSpec& spec, int steps_per_period, double spacing) {
  esv::CampaignSpec s = spec;
  s.simulation.steps_per_period = steps_per_period;
  const esv::LoopSpec loop = esv::make_loop_spec(s, *s.algorithm.epsilon);
  esv::ErrorTrace g;
  g.origin = esv::estimator_start(loop);
  g.spacing = spacing;
  const auto r = esv::simulate(loop, esv::nominal_case(s), g);
  REQUIRE(r.status == esv::SimStatus::Completed);
  return g;
}

double max_diff(const esv::ErrorTrace& a, const esv::ErrorTrace& b) {
  REQUIRE(a.t.size() == b.t.size());
  REQUIRE(a.t.size() > 100);
  const auto d = esv::compare_traces(a, b, a.spacing);
  REQUIRE(d.matched == a.t.size());
  return d.max_abs;
}

}  // namespace

TEST_CASE("continuous loop: observed order >= 3.5 on Example 3.2 by step halving", "[sim]") {
  const auto spec = esv::test::example_3_2(200.0);
  const double coarse_dt = 0.25 / (2 * 8);  // n = 2, 8 steps per fastest period
  const auto g8 = run_at(spec, 8, coarse_dt);
  const auto g16 = run_at(spec, 16, coarse_dt);
  const auto g32 = run_at(spec, 32, coarse_dt);
  const auto g64 = run_at(spec, 64, coarse_dt);
  const double e1 = max_diff(g8, g16), e2 = max_diff(g16, g32), e3 = max_diff(g32, g64);
  const double p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e3);
  INFO("errors " << e1 << " " << e2 << " " << e3 << " orders " << p1 << " " << p2);
  CHECK(p1 >= 3.5);
  CHECK(p2 >= 3.5);
  CHECK(e3 < 1e-9);
}

TEST_CASE("continuous loop: order >= 3.5 with a strong gain (kinks at the first breakpoints)",
          "[sim]") {
  // Gain 10x the paper's on Example 3.1 (Corollary 2): the kink where τ(t) passes D_M is large
  // enough that an unsplit step would cap the observed order near 1-2.
  auto spec = esv::test::example_3_1(40.0);
  spec.algorithm.gains(0) = -0.03;
  const double coarse_dt = 0.74 / 16;
  const auto g8 = run_at(spec, 16, coarse_dt);
  const auto g16 = run_at(spec, 32, coarse_dt);
  const auto g32 = run_at(spec, 64, coarse_dt);
  const double e1 = max_diff(g8, g16), e2 = max_diff(g16, g32);
  INFO("errors " << e1 << " " << e2 << " order " << std::log2(e1 / e2));
  CHECK(std::log2(e1 / e2) >= 3.5);
}

TEST_CASE("continuous loop: jumps of square and switching ΔD are cut out, order stays high",
          "[sim]") {
  // A jumping ΔD makes dθ̂/dt jump; integrated across, that is a first-order error per jump.
  for (auto kind : {esv::DelayProfileKind::Square, esv::DelayProfileKind::Switching}) {
    auto spec = esv::test::example_3_2(60.0);
    spec.algorithm.gains = Eigen::Vector2d(-0.03, -0.03);  // jumps in f large enough to see
    spec.plant.mu = 0.02;
    spec.simulation.delay.kind = kind;
    spec.simulation.delay.nu = 7.0;
    spec.simulation.delay.min_dwell = 0.05;
    spec.simulation.delay.max_dwell = 0.4;
    spec.simulation.delay.seed = 5;
    const double coarse_dt = 0.25 / (2 * 8);
    const auto g8 = run_at(spec, 8, coarse_dt);
    const auto g16 = run_at(spec, 16, coarse_dt);
    const auto g32 = run_at(spec, 32, coarse_dt);
    const double e1 = max_diff(g8, g16), e2 = max_diff(g16, g32);
    INFO(esv::to_string(kind) << ": errors " << e1 << " " << e2 << " order " << std::log2(e1 / e2));
    CHECK(std::log2(e1 / e2) >= 3.0);
    CHECK(e2 < 1e-6);  // unsplit: 5e-5 .. 2e-4
  }
}

TEST_CASE("continuous loop: a square ΔD in resonance with the dither, accurate at 8 steps",
          "[sim]") {
  // ΔD jumps every ε/2, at the same dither phase each time, so each jump step's error adds up
  // instead of averaging out. The jump-tail rule (sim/step_cuts.h) puts only the small
  // difference across the jump on partial steps: 4.4e-6 here, against a 64-step run. Cutting the
  // step at the jump (Simpson on each side, the breakpoints' rule) gave 6.1e-5 (checked by
  // forcing that path in split_step).
  auto spec = esv::test::example_3_2(300.0);
  spec.simulation.delay.kind = esv::DelayProfileKind::Square;
  spec.simulation.delay.amplitude = 1.0;
  spec.simulation.delay.nu = 2.0 * 3.14159265358979323846 / 0.25;  // ω_1
  spec.simulation.delay.phi = 0.3;
  const double coarse_dt = 0.25 / (2 * 8);
  const double e = max_diff(run_at(spec, 8, coarse_dt), run_at(spec, 64, coarse_dt));
  INFO("error at 8 steps per period " << e);
  CHECK(e > 0.0);
  CHECK(e < 1e-5);
}
