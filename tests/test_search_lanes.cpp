// The search's candidates on the SIMD lanes (search/candidate_batches.h) against the scalar loop
// (evaluate_candidate): every objective's value, for candidates of each ΔD family the search
// uses (multisine, bangbang, switching), on every batched implementation the CPU runs; and the
// lanes' values do not depend on the thread count or on a case's batch mates. Measured worst
// relative difference: 1e-11 on the asymptotic objective (A_i of ϑ̃, which is far smaller than the
// θ̂ the lanes hold to 1e-12), 1e-12 on the others; the figures' documented tolerance, 1e-10
// (docs/kernels.md), is what is asserted.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "esv_source_dir.h"
#include "io/campaign_file.h"
#include "judge/evaluate_case.h"
#include "sample/rng.h"
#include "search/candidate_batches.h"
#include "search/falsify.h"
#include "search/parameter_space.h"
#include "test_kernels.h"

using namespace esv;

namespace {

double rel(double a, double b) {
  if (a == b) return 0.0;  // also both infinite
  if (std::isnan(a) && std::isnan(b)) return 0.0;
  return std::abs(a - b) / std::max(std::abs(a), std::abs(b));
}

// Three candidates of each family, uniform in its box (counter-based: the same every run).
std::vector<Case> candidates(const CampaignContext& ctx, int per_family) {
  const SearchSpace space(ctx.spec, ctx.guarantee, ctx.loop.horizon, ctx.loop.rho);
  std::vector<Case> cases;
  std::int64_t id = 0;
  for (DelayFamily f : space.families())
    for (int k = 0; k < per_family; ++k, ++id) {
      const CounterRng rng(7, id, 0x54534c6eu);
      std::vector<double> u(static_cast<std::size_t>(space.dimension(f)));
      for (std::size_t j = 0; j < u.size(); ++j) u[j] = rng.uniform(j);
      cases.push_back(space.decode(u, f, id));
    }
  return cases;
}

// Example 3.2 cut to just past its tail start, and the planted-gap Ex 3.1 (whose A_i converge
// within its 1000 s): between them every objective has values.
std::vector<CampaignContext> contexts() {
  CampaignSpec ex32 =
      load_campaign(std::string(ESV_SOURCE_DIR "/campaigns/paper/ex3_2_theorem1.toml"));
  ex32.simulation.horizon = 450.0;  // T_i = 428 s
  ex32.simulation.steps_per_period = 16;
  CampaignSpec gap =
      load_campaign(std::string(ESV_SOURCE_DIR "/tests/data/falsify/planted_gap.toml"));
  gap.simulation.steps_per_period = 16;
  return {prepare_campaign(ex32), prepare_campaign(gap)};
}

}  // namespace

TEST_CASE("search on the lanes: every objective agrees with the scalar loop, every family",
          "[search][lanes]") {
  for (const CampaignContext& ctx : contexts()) {
    INFO(ctx.spec.name);
    const std::vector<Case> cases = candidates(ctx, 3);
    REQUIRE(cases.size() == 9);
    std::vector<Evaluation> scalar;
    for (const Case& c : cases) scalar.push_back(evaluate_candidate(ctx, c));
    for (const BatchedKernel* k : test::test_kernels()) {
      INFO("kernel " << k->name);
      const std::vector<Evaluation> lanes = evaluate_candidates(ctx, cases, {k}, 2);
      REQUIRE(lanes.size() == cases.size());
      double worst[4] = {0, 0, 0, 0};
      int finite[4] = {0, 0, 0, 0};
      for (std::size_t c = 0; c < cases.size(); ++c) {
        INFO("case " << c << " " << cases[c].tag);
        CHECK(lanes[c].result.status == scalar[c].result.status);
        CHECK(lanes[c].result.drawn.id == cases[c].id);
        for (Objective o : all_objectives()) {
          INFO(to_string(o) << ": scalar " << scalar[c].value(o) << ", lanes "
                            << lanes[c].value(o));
          const int i = static_cast<int>(o);
          CHECK(std::isnan(lanes[c].value(o)) == std::isnan(scalar[c].value(o)));
          if (std::isfinite(scalar[c].value(o))) ++finite[i];
          worst[i] = std::max(worst[i], rel(lanes[c].value(o), scalar[c].value(o)));
        }
      }
      for (Objective o : all_objectives()) {
        const int i = static_cast<int>(o);
        std::printf("%s, kernel %s: %s on %d candidates, largest relative difference %.3g\n",
                    ctx.spec.name.c_str(), k->name, to_string(o), finite[i], worst[i]);
        CHECK(worst[i] <= 1e-10);
      }
      CHECK(worst[static_cast<int>(Objective::Tail)] > 0.0);  // not bitwise: the comparison is real
      CHECK(finite[static_cast<int>(Objective::Tail)] == 9);
      CHECK(finite[static_cast<int>(Objective::Envelope)] == 9);
      CHECK(finite[static_cast<int>(Objective::Decay)] >= 1);
      if (ctx.spec.name == "planted_gap_cor2")
        CHECK(finite[static_cast<int>(Objective::Asymptotic)] >= 3);
    }
  }
}

TEST_CASE("search on the lanes: bitwise the same for any thread count and batch mates",
          "[search][lanes]") {
  const CampaignContext ctx = contexts().front();
  const std::vector<Case> cases = candidates(ctx, 4);
  for (const BatchedKernel* k : test::test_kernels()) {
    INFO("kernel " << k->name);
    const auto one = evaluate_candidates(ctx, cases, {k}, 1);
    const auto two = evaluate_candidates(ctx, cases, {k}, 2);
    // Every other case: other batch mates, other lanes.
    std::vector<Case> half;
    for (std::size_t c = 1; c < cases.size(); c += 2) half.push_back(cases[c]);
    const auto alone = evaluate_candidates(ctx, half, {k}, 2);
    for (std::size_t c = 0; c < cases.size(); ++c)
      for (Objective o : all_objectives()) {
        INFO("case " << c << " " << to_string(o));
        const double a = one[c].value(o), b = two[c].value(o);
        CHECK(((std::isnan(a) && std::isnan(b)) || a == b));
        if (c % 2 == 1) {
          const double h = alone[c / 2].value(o);
          CHECK(((std::isnan(a) && std::isnan(h)) || a == h));
        }
      }
  }
}

TEST_CASE("falsify on the lanes: the saved cases are the scalar loop's judgement",
          "[search][lanes]") {
  const CampaignContext ctx = contexts().back();
  FalsifyOptions o;
  o.budget = 4;
  o.objectives = {Objective::Tail};
  o.restarts = 1;
  o.threads = 2;
  o.random_baseline = false;
  const auto kernels = test::test_kernels();
  REQUIRE(!kernels.empty());
  o.kernel = {kernels.front()};
  const FalsifyOutcome r = falsify(ctx, o);
  const FalsifyOutcome saved = saved_cases_on_scalar(ctx, r, 2);
  const MethodOutcome& m = saved.objectives.at(0).search;
  REQUIRE(m.found);
  const Evaluation again = evaluate_candidate(ctx, m.best.result.drawn);
  CHECK(again.result.worst_ratio == m.best.result.worst_ratio);
  CHECK(again.result.tail_max == m.best.result.tail_max);
  CHECK(m.best_value == r.objectives.at(0).search.best_value);  // the value ranked by stays
  CHECK(rel(m.best.value(Objective::Tail), m.best_value) <= 1e-10);
}
