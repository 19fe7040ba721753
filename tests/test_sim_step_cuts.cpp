// The scheme's pieces that the scalar loop and every batched lane share (sim/step_grid.h,
// sim/step_cuts.h, sim/hermite_ring.h): the grid's rounding, the breakpoint search at a known
// crossing, the cut rule, the jump-tail weights, the ring's padding; and the step times of both
// paths, bit for bit, on an awkward grid.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "sim/batched_simulate.h"
#include "sim/hermite_ring.h"
#include "sim/simulate.h"
#include "sim/step_cuts.h"
#include "sim/step_grid.h"
#include "sim_test_cases.h"
#include "test_kernels.h"

namespace {

double two_roundings(double t0, double x, double dt) {
  volatile double p = x * dt;  // rounded to a double before the sum
  return t0 + p;
}

}  // namespace

TEST_CASE("step grid: t0 + x dt rounded twice, never fused", "[sim]") {
  const esv::StepGrid grid{1.7 + 1.0 / 3.0, 0.1 / 7.0, 7.0 / 0.1, 50.0};
  int fused_differs = 0;
  for (int k = -200; k < 4000; ++k) {
    const double x = 0.5 * k;
    REQUIRE(grid.time(x) == two_roundings(grid.origin, x, grid.dt));
    fused_differs += std::fma(x, grid.dt, grid.origin) != two_roundings(grid.origin, x, grid.dt);
  }
  // The rounding rule is visible on this grid: a path that fused t0 + x dt would show other times.
  CHECK(fused_differs > 0);
  // Nodes before D_M that are >= 0, and the steps to the horizon.
  const std::int64_t k0 = grid.nodes_before();
  CHECK(grid.time(-static_cast<double>(k0)) >= 0.0);
  CHECK(grid.time(-static_cast<double>(k0 + 1)) < 0.0);
  const std::int64_t steps = grid.steps();
  CHECK(grid.time(static_cast<double>(steps)) <= grid.horizon + 1e-9 * grid.dt);
  CHECK(grid.time(static_cast<double>(steps + 1)) > grid.horizon);
}

TEST_CASE("breakpoints: a constant ΔD's crossing found where it is, sorted, none on a node",
          "[sim]") {
  const esv::StepGrid grid{2.25, 1.0 / 64.0 * 0.9, 64.0 / 0.9, 100.0};
  const double d_bar[2] = {1.5137, 0.7219}, dd = 0.0031;  // channel 1 crosses first
  const auto breaks =
      esv::find_breakpoints<2>(grid, grid.steps(), 2, d_bar, dd,
                               [&](int j, double t) { return t - d_bar[j] - dd - grid.origin; });
  REQUIRE(breaks.count == 2);
  CHECK(breaks.at[0].j == 1);
  CHECK(breaks.at[1].j == 0);
  for (int b = 0; b < 2; ++b) {
    const double exact = grid.origin + d_bar[breaks.at[b].j] + dd;  // τ_j(t) = D_M there
    CHECK(std::abs(breaks.at[b].t - exact) <= 4 * std::numeric_limits<double>::epsilon() * exact);
    CHECK(breaks.at[b].t > grid.time(static_cast<double>(breaks.at[b].k)));
    CHECK(breaks.at[b].t < grid.time(static_cast<double>(breaks.at[b].k + 1)));
  }
  auto taken = breaks;
  CHECK(taken.next_step() == breaks.at[0].k);
  esv::StepCuts<2> cuts;
  cuts.add_breakpoints(taken, breaks.at[0].k);
  CHECK(cuts.count() == (breaks.at[0].k == breaks.at[1].k ? 2 : 1));
  // A read-back that passes D_M exactly at node 40 (the end of step 39): no kink inside a step,
  // no breakpoint.
  const double d_node[1] = {40.0 * grid.dt};
  const auto on_node = esv::find_breakpoints<2>(grid, grid.steps(), 1, d_node, 0.2,
                                                [&](int, double t) { return t - grid.time(40.0); });
  CHECK(on_node.count == 0);
}

TEST_CASE("cuts: sorted per channel, those at an end or on the previous cut dropped", "[sim]") {
  const double t0 = 10.0, dt = 0.01, t1 = t0 + dt, delta = esv::cut_gap(dt);
  esv::StepCuts<2> cuts;
  cuts.add(0, t0 + 0.7 * dt);
  cuts.add(0, t1 - 0.5 * delta);  // its gap would pass the step's end
  cuts.add(1, t0 + 0.5 * dt);     // another channel's
  cuts.add(0, t0 + 0.5 * delta);  // at the start
  cuts.add(0, t0 + 0.3 * dt);
  cuts.add(0, t0 + 0.3 * dt + 1.5 * delta);  // its gap would overlap the previous cut's
  double kept[esv::StepCuts<2>::kMax];
  REQUIRE(cuts.kept(0, t0, t1, delta, kept) == 2);
  CHECK(kept[0] == t0 + 0.3 * dt);
  CHECK(kept[1] == t0 + 0.7 * dt);
  REQUIRE(cuts.kept(1, t0, t1, delta, kept) == 1);
  CHECK(kept[0] == t0 + 0.5 * dt);
  // At most kMax cuts per step: the first ones added.
  esv::StepCuts<1> full;
  for (int c = 0; c < esv::StepCuts<1>::kMax + 3; ++c) full.add(0, t1 - (c + 1) * 1e-3 * dt);
  CHECK(full.count() == esv::StepCuts<1>::kMax);
  REQUIRE(full.kept(0, t0, t1, delta, kept) == esv::StepCuts<1>::kMax);
  CHECK(kept[0] == t1 - esv::StepCuts<1>::kMax * 1e-3 * dt);
}

TEST_CASE("jump-tail weights: the stage values' share of the tail, exact on quadratics", "[sim]") {
  // On the step s in [0, 1] with stages at 0, 1/2, 1: w0 p(0) + wm p(1/2) + w1 p(1) must be the
  // integral of p over the tail [1 - w, 1] for every quadratic p, Simpson's weights at w = 1.
  const auto tail = [](int power, double w) {
    return (1.0 - std::pow(1.0 - w, power + 1)) / (power + 1);
  };
  for (const double w : {0.0, 1e-9, 0.1, 0.37, 0.5, 0.93, 1.0}) {
    INFO("w " << w);
    double w0, wm, w1;
    esv::jump_tail_weights(w, w0, wm, w1);
    for (int power = 0; power <= 2; ++power) {
      const double got = w0 * std::pow(0.0, power) + wm * std::pow(0.5, power) + w1;
      CHECK(got == Approx(tail(power, w)).margin(1e-15));
    }
    if (w == 1.0) CHECK((w0 == Approx(1.0 / 6) && wm == Approx(2.0 / 3) && w1 == Approx(1.0 / 6)));
    // Not exact on a cubic (the interpolant is quadratic), but at w = 1 (Simpson) and on tails
    // too short to tell: the rule's local error is of the difference's third derivative.
    const double cubic = wm * 0.125 + w1;
    if (w >= 0.1 && w < 1.0) CHECK(std::abs(cubic - tail(3, w)) > 1e-6);
  }
  // The jumps of a step in order; the value held at s after the last at or before it.
  esv::StepJumps<1> jumps;
  jumps.before = 0.5;
  jumps.add(1.0, -0.5);
  jumps.add(2.0, 0.25);
  CHECK(jumps.taken_by(0.9) == 0);
  CHECK(jumps.taken_by(1.0) == 1);
  CHECK(jumps.taken_by(5.0) == 2);
  for (int c = 2; c < esv::StepJumps<1>::kMax; ++c) jumps.add(3.0 + c, 0.0);
  CHECK_FALSE(jumps.overflow);
  jumps.add(100.0, 0.0);  // one more than it keeps: the step takes the cuts instead
  CHECK(jumps.overflow);
  CHECK(jumps.count == esv::StepJumps<1>::kMax);
}

TEST_CASE("hermite ring: exact on a cubic, the padding repeats the first intervals", "[sim]") {
  const double dt = 0.25;
  auto f = [](double t) { return 2 - t + 0.5 * t * t - 0.125 * t * t * t; };
  auto df = [](double t) { return -1 + t - 0.375 * t * t; };
  esv::HermiteRing<esv::OneCase, 1> ring(8, 3);
  REQUIRE(ring.capacity() == 8);
  for (int k = 0; k <= 19; ++k) {
    const double v[1] = {f(k * dt)}, s[1] = {dt * df(k * dt)};
    if (k == 0)
      ring.start(v, s, 1);
    else
      ring.push(v, s, 1);
  }
  CHECK(ring.newest() == 19);
  for (std::int64_t m = 12; m <= 18; ++m)
    for (double s = 0; s <= 1.0; s += 0.125)
      CHECK(ring.hermite(ring.interval(m).c, 0, s) == Approx(f((m + s) * dt)).epsilon(1e-14));
  // Intervals 15..18 one after the other in memory from interval 15 (slot 7; 16..18 are the pad).
  const auto* run = ring.from(15);
  for (int e = 0; e <= 3; ++e)
    CHECK(ring.hermite(run[e].c, 0, 0.5) == ring.hermite(ring.interval(15 + e).c, 0, 0.5));
}

TEST_CASE("step times: the scalar loop and every batched lane alike, bit for bit", "[sim]") {
  auto spec = esv::test::example_3_2(6.0);
  spec.plant.input_delays = Eigen::Vector2d(0.5137, 1.0291);
  spec.simulation.dt = 0.1 / 7.0 * 0.9137;  // D_M and dt whose products round
  const esv::LoopSpec loop = esv::make_loop_spec(spec, 0.25);
  struct Times {
    std::vector<double> t;
    void operator()(const esv::StepView& s) { t.push_back(s.t); }
  };
  std::vector<esv::Case> cases(3, esv::nominal_case(spec));
  Times scalar;
  const auto ref = esv::simulate(loop, cases[0], scalar);
  REQUIRE(scalar.t.size() > 100);
  for (const esv::BatchedKernel* kernel : esv::test::test_kernels()) {
    INFO("kernel " << kernel->name);
    std::vector<Times> lanes(cases.size());
    const auto got = esv::simulate_batched(loop, std::span<const esv::Case>(cases),
                                           std::span<Times>(lanes), kernel);
    for (std::size_t c = 0; c < cases.size(); ++c) {
      CHECK(got[c].time == ref.time);
      REQUIRE(lanes[c].t.size() == scalar.t.size());
      for (std::size_t k = 0; k < scalar.t.size(); ++k) REQUIRE(lanes[c].t[k] == scalar.t[k]);
    }
  }
}
