#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>

#include "core/input_error.h"
#include "esv_source_dir.h"
#include "io/campaign_file.h"
#include "judge/evaluate_case.h"
#include "sample/sampler.h"

using namespace esv;

namespace {
CampaignSpec ex3_2_small(std::int64_t cases) {
  CampaignSpec spec =
      load_campaign(std::string(ESV_SOURCE_DIR "/campaigns/paper/ex3_2_theorem1.toml"));
  // θ* near θ̂0 so that |ϑ̃(D_M)| <= σ̄0 = 0.5 holds for every draw (U = I here).
  spec.plant.theta_lo = Eigen::Vector2d(0.1, -0.5);
  spec.plant.theta_hi = Eigen::Vector2d(0.5, -0.1);
  spec.sampling.cases = cases;
  spec.sampling.profiles = {DelayProfileKind::Sine, DelayProfileKind::Switching};
  spec.checks.audit_fraction = 0.5;
  return spec;
}
}  // namespace

TEST_CASE("evaluate_case: Example 3.2 cases pass the real envelope; a scaled bound fails",
          "[mc][evaluate]") {
  auto spec = ex3_2_small(6);
  const auto ctx = prepare_campaign(spec);
  int audited = 0;
  for (int id = 0; id < 6; ++id) {
    const Case c = draw_case(spec, id, ctx.guarantee.epsilon);
    const auto t0 = std::chrono::steady_clock::now();
    const CaseResult r = evaluate_case(ctx, c);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    INFO("case " << id << " status " << to_string(r.status) << " ratio " << r.worst_ratio
                 << " audit " << r.audit_error << " margin " << r.min_margin << " took " << secs);
    CHECK(r.status == CaseStatus::Pass);
    CHECK(r.worst_ratio < 1.0);
    CHECK(r.worst_ratio > 0.0);
    CHECK(r.tail_max[0] < r.omega[0]);
    CHECK(r.conservatism[0] > 1.0);
    if (!std::isnan(r.audit_error)) {
      ++audited;
      CHECK(r.audit_error < 1e-6);
    }
    WARN("case " << id << " took " << secs << " s, ratio " << r.worst_ratio << ", decay "
                 << r.decay_rate[0] << " vs delta " << r.delta[0]);
  }
  CHECK(audited > 0);
  spec.checks.bound_scale = 0.05;
  const auto scaled = prepare_campaign(spec);
  const CaseResult r = evaluate_case(scaled, draw_case(spec, 3, scaled.guarantee.epsilon));
  CHECK(r.status == CaseStatus::Violation);
  CHECK(r.worst_ratio > 1.0);
}
