#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "sim/simulate.h"
#include "sim_test_cases.h"

namespace {

// Keeps θ̃ at every stride-th step (test only: the engine itself stores nothing).
struct GridSampler {
  int stride = 1;
  long count = 0;
  std::vector<double> t, err;
  void operator()(const esv::StepView& s) {
    if (count++ % stride) return;
    t.push_back(s.t);
    err.insert(err.end(), s.theta_err.begin(), s.theta_err.end());
  }
};

GridSampler run_at(const esv::CampaignSpec& spec, int steps_per_period, int stride) {
  esv::CampaignSpec s = spec;
  s.simulation.steps_per_period = steps_per_period;
  const esv::LoopSpec loop = esv::make_loop_spec(s, *s.algorithm.epsilon);
  GridSampler g;
  g.stride = stride;
  const auto r = esv::simulate(loop, esv::nominal_case(s), g);
  REQUIRE(r.status == esv::SimStatus::Completed);
  return g;
}

double max_diff(const GridSampler& a, const GridSampler& b) {
  REQUIRE(a.t.size() == b.t.size());
  double m = 0;
  for (std::size_t i = 0; i < a.t.size(); ++i) REQUIRE(a.t[i] == b.t[i]);
  for (std::size_t i = 0; i < a.err.size(); ++i) m = std::max(m, std::abs(a.err[i] - b.err[i]));
  return m;
}

}  // namespace

TEST_CASE("continuous loop: observed order >= 3.5 on Example 3.2 by step halving", "[sim]") {
  const auto spec = esv::test::example_3_2(200.0);
  const auto g8 = run_at(spec, 8, 1);
  const auto g16 = run_at(spec, 16, 2);
  const auto g32 = run_at(spec, 32, 4);
  const auto g64 = run_at(spec, 64, 8);
  const double e1 = max_diff(g8, g16), e2 = max_diff(g16, g32), e3 = max_diff(g32, g64);
  const double p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e3);
  INFO("errors " << e1 << " " << e2 << " " << e3 << " orders " << p1 << " " << p2);
  CHECK(p1 >= 3.5);
  CHECK(p2 >= 3.5);
  CHECK(e3 < 1e-9);
}
