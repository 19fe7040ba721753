// engine/search/: CMA-ES on functions with known optima, candidates inside the assumptions by
// construction, replay of a found case (bitwise, any thread count).
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "bounds/guarantee.h"
#include "core/delay_profile.h"
#include "esv_source_dir.h"
#include "io/campaign_file.h"
#include "mc/counterexample.h"
#include "mc/evaluate_case.h"
#include "mc/rng.h"
#include "mc/sampler.h"
#include "search/cmaes.h"
#include "search/falsify.h"
#include "search/parameter_space.h"
#include "sim/loop_spec.h"

using namespace esv;

namespace {

CampaignSpec campaign(const std::string& name) {
  return load_campaign(std::string(ESV_SOURCE_DIR) + "/campaigns/paper/" + name + ".toml");
}

// Runs CMA-ES on f over [0, 1]^d for `evals` evaluations, starting anew from a random mean
// whenever it stalls (as the falsify driver does); returns the best value.
template <class F>
double minimise(F f, int d, std::int64_t evals, std::uint64_t seed, Eigen::VectorXd* at = nullptr) {
  std::int64_t used = 0;
  double best = INFINITY;
  for (std::uint64_t start = 0; used < evals; ++start) {
    Eigen::VectorXd m0 = Eigen::VectorXd::Constant(d, 0.5);
    const CounterRng rng(seed, static_cast<std::int64_t>(start), 77u);
    if (start > 0)
      for (int j = 0; j < d; ++j) m0(j) = rng.uniform(static_cast<std::uint64_t>(j));
    Cmaes es(m0, 0.3, seed * 1000 + start);
    while (used < evals && !es.stalled()) {
      const auto& xs = es.ask();
      std::vector<double> v;
      for (const auto& x : xs) v.push_back(f(x));
      es.tell(v);
      used += es.lambda();
    }
    if (es.best_value() < best) {
      best = es.best_value();
      if (at) *at = es.best_point();
    }
  }
  return best;
}

}  // namespace

TEST_CASE("CMA-ES: known optima (sphere, Rosenbrock, a corner), every point in the box",
          "[search][cmaes]") {
  bool inside = true;
  const auto sphere = [&](const Eigen::VectorXd& x) {
    inside = inside && (x.array() >= 0).all() && (x.array() <= 1).all();
    return (x.array() - 0.3).square().sum();
  };
  Eigen::VectorXd at;
  CHECK(minimise(sphere, 6, 6000, 7, &at) < 1e-12);
  CHECK((at.array() - 0.3).abs().maxCoeff() < 1e-5);
  CHECK(inside);
  // Rosenbrock on x = 4u - 2: minimum 0 at u = 0.75.
  const auto rosen = [](const Eigen::VectorXd& u) {
    const Eigen::VectorXd x = 4.0 * u.array() - 2.0;
    double s = 0;
    for (int i = 0; i + 1 < x.size(); ++i)
      s += 100 * std::pow(x(i + 1) - x(i) * x(i), 2) + std::pow(1 - x(i), 2);
    return s;
  };
  CHECK(minimise(rosen, 4, 20000, 3, &at) < 1e-8);
  CHECK((at.array() - 0.75).abs().maxCoeff() < 1e-3);
  // The optimum on the boundary (u = 1 in every coordinate): the mirror must let it get there.
  const auto corner = [](const Eigen::VectorXd& u) { return -u.sum(); };
  CHECK(minimise(corner, 5, 4000, 11) < -5.0 + 1e-6);
  // Bitwise reproducible from the seed.
  CHECK(minimise(rosen, 4, 2000, 5) == minimise(rosen, 4, 2000, 5));
  CHECK(minimise(rosen, 4, 2000, 5) != minimise(rosen, 4, 2000, 6));
}

TEST_CASE("search space: every decoded candidate is inside the assumptions", "[search][space]") {
  for (const std::string name :
       {"ex3_2_theorem1", "ex3_3_uncertain", "ex3_1_corollary2", "ex4_2_theorem2"}) {
    const CampaignSpec spec = campaign(name);
    const Guarantee g = compute_guarantee(spec);  // U, σ̄0, ε: feasibility is not needed here
    REQUIRE(g.epsilon > 0);
    const LoopSpec loop = make_loop_spec(spec, g.epsilon);
    const SearchSpace space(spec, g, loop.horizon, loop.rho);
    int checked = 0;
    for (DelayFamily f : space.families()) {
      const int d = space.dimension(f);
      for (std::int64_t k = 0; k < 60; ++k) {
        const CounterRng rng(99, k, 7u);
        std::vector<double> u(d);
        for (int j = 0; j < d; ++j) {
          u[j] = rng.uniform(j);
          if (k % 3 == 1) u[j] = u[j] < 0.5 ? 0.0 : 1.0;  // the box's corners
          if (k % 3 == 2) u[j] = 3.0 * u[j] - 1.0;        // outside: clamped
        }
        const Case c = space.decode(u, f, k);
        const auto why = outside_theorem(spec, g, c, loop.rho, loop.horizon);
        INFO(name << " family " << to_string(f) << " point " << k << ": " << why.value_or(""));
        CHECK(!why);
        CHECK(!assumption_violation(spec, c));
        ++checked;
      }
    }
    CHECK(checked >= 60);
    // The checker can fail: a planted case outside the box, and a ΔD above ρ.
    std::vector<double> mid(space.dimension(space.families().front()), 0.5);
    Case bad = space.decode(mid, space.families().front(), 0);
    bad.theta_star(0) = spec.plant.theta_hi(0) + 1e-9;
    CHECK(outside_theorem(spec, g, bad, loop.rho, loop.horizon));
    if (loop.rho > 0) {
      Case loud = space.decode(mid, space.families().front(), 0);
      loud.delay = DelayProfileSpec{};
      loud.delay.kind = DelayProfileKind::MultiSine;
      loud.delay.coefficients = {0.6, 0.5};
      loud.delay.frequencies = {1.0, 2.0};
      loud.delay.phases = {0.0, 0.0};
      CHECK_THROWS(outside_theorem(spec, g, loud, loop.rho, loop.horizon));  // Σ|c| > 1
    }
  }
}

TEST_CASE("delay profiles of the search: multisine and periodic pieces", "[search][space]") {
  DelayProfileSpec s;
  s.kind = DelayProfileKind::Pieces;
  s.amplitude = 1.0;
  s.period = 2.0;
  s.phi = 0.0;
  s.breaks = {0.0, 0.25};
  s.piece_levels = {1.0, -0.5};
  DelayProfile p(s, 0.1, 1e-3);
  CHECK(p(0.1) == 0.1);
  CHECK(p(0.6) == -0.05);
  CHECK(p(2.1) == 0.1);
  CHECK(p.bound() == 0.1);
  CHECK(p.next_jump_after(0.1) == Approx(0.5));
  CHECK(p.next_jump_after(0.6) == Approx(2.0));
  CHECK(slowest_period(s) == 2.0);
  DelayProfileSpec m;
  m.kind = DelayProfileKind::MultiSine;
  m.amplitude = 1.0;
  m.coefficients = {0.5, -0.5};
  m.frequencies = {1.0, 3.0};
  m.phases = {0.0, 0.5};
  DelayProfile q(m, 0.2, 1e-3);
  CHECK(q(1.3) == Approx(0.1 * std::sin(1.3) - 0.1 * std::sin(3.9 + 0.5)).epsilon(1e-12));
  CHECK(std::isinf(q.next_jump_after(0.0)));
  CHECK(slowest_period(m) == Approx(2 * M_PI));
}

TEST_CASE("falsify: replaying a found case gives identical figures", "[search][falsify]") {
  CampaignSpec spec = campaign("ex3_1_corollary2");
  const CampaignContext ctx = prepare_campaign(spec);
  FalsifyOptions o;
  o.budget = 6;
  o.objectives = {Objective::Tail};
  o.restarts = 1;
  o.threads = 2;
  const FalsifyOutcome r = falsify(ctx, o);
  REQUIRE(r.objectives.size() == 1);
  const MethodOutcome& m = r.objectives[0].search;
  REQUIRE(m.found);
  CHECK(m.simulations == 6);
  const auto dir = std::filesystem::temp_directory_path() / "esv_test_search_replay";
  std::filesystem::create_directories(dir);
  const std::string path =
      write_counterexample(dir.string(), spec, ctx.guarantee.epsilon, m.best.result);
  const Counterexample cx = read_counterexample(path);
  const Evaluation again = evaluate_candidate(ctx, cx.drawn);
  for (Objective obj : all_objectives()) {
    INFO(to_string(obj));
    const double a = m.best.value(obj), b = again.value(obj);
    CHECK(((std::isnan(a) && std::isnan(b)) || a == b));
  }
  CHECK(again.result.worst_ratio == m.best.result.worst_ratio);
  CHECK(again.result.tail_max == m.best.result.tail_max);
  // Same outcome on one thread (bitwise, whatever the thread count).
  o.threads = 1;
  const FalsifyOutcome one = falsify(ctx, o);
  CHECK(one.objectives[0].search.best_value == m.best_value);
  CHECK(one.objectives[0].random.best_value == r.objectives[0].random.best_value);
  std::filesystem::remove_all(dir);
}
