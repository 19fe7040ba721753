// How close the batched kernels' verdict figures are to the scalar path's (docs/kernels.md).
// The lanes agree with the scalar loop to ~1e-13 relative on θ̂ (test_sim_batched.cpp holds them
// to 1e-12), but the checks' figures are built from θ̃ = θ̂ - θ* and ϑ̃ = U θ̃, which can be 100x
// smaller than θ̂, so their relative differences are larger (5.3e-12 was measured on a tail
// maximum). README states 1e-10 relative for the verdict figures; this test measures the worst
// over every kernel the CPU runs, prints it, and fails above that.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "esv_source_dir.h"
#include "io/campaign_file.h"
#include "judge/batch_evaluate.h"
#include "judge/evaluate_case.h"
#include "sample/sampler.h"
#include "sim/batched_kernel.h"

using namespace esv;

namespace {

// The tolerance README states for the verdict figures (tail maxima, envelope ratios, decay
// rates): relative to the figure, 1e-10. θ̂ itself is held to 1e-12 (test_sim_batched.cpp).
constexpr double kFigureTolerance = 1e-10;

double rel(double a, double b) {
  if (a == b) return 0.0;  // also both infinite
  if (std::isnan(a) && std::isnan(b)) return 0.0;
  return std::abs(a - b) / std::max(std::abs(a), std::abs(b));
}

}  // namespace

TEST_CASE("batched kernels: verdict figures within the documented tolerance of scalar",
          "[mc][kernels]") {
  CampaignSpec spec =
      load_campaign(std::string(ESV_SOURCE_DIR "/campaigns/paper/ex3_2_theorem1.toml"));
  spec.simulation.horizon = 450.0;  // just past T_i = 428 s
  spec.simulation.steps_per_period = 16;
  spec.checks.audit_fraction = 0.0;
  const CampaignContext ctx = prepare_campaign(spec);
  std::vector<Case> cases;
  for (int id = 0; id < 24; ++id) {
    Case c = draw_case(spec, id, ctx.guarantee.epsilon);
    if (!assumption_violation(spec, c)) cases.push_back(c);
  }
  REQUIRE(cases.size() >= 16);
  std::vector<CaseResult> scalar;
  for (const Case& c : cases) scalar.push_back(evaluate_case(ctx, c));
  int kernels = 0;
  for (const BatchedKernel* k : batched_kernels()) {
    if (!k->supported()) continue;
    ++kernels;
    const std::vector<CaseResult> lanes = evaluate_batch(ctx, cases, k);
    REQUIRE(lanes.size() == scalar.size());
    double worst = 0.0;
    for (std::size_t c = 0; c < cases.size(); ++c) {
      const CaseResult &a = scalar[c], &b = lanes[c];
      CHECK(a.status == b.status);
      worst = std::max(worst, rel(a.worst_ratio, b.worst_ratio));
      for (std::size_t i = 0; i < a.tail_max.size(); ++i) {
        worst = std::max(worst, rel(a.tail_max[i], b.tail_max[i]));
        worst = std::max(worst, rel(a.conservatism[i], b.conservatism[i]));
        worst = std::max(worst, rel(a.decay_rate[i], b.decay_rate[i]));
      }
    }
    std::printf("kernel %s: largest relative difference of a verdict figure from scalar: %.3g\n",
                k->name, worst);
    CHECK(worst <= kFigureTolerance);
    CHECK(worst > 0.0);  // the lanes are not bitwise the scalar loop: the comparison is real
  }
  CHECK(kernels >= 1);
}
