#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/input_error.h"
#include "esv_source_dir.h"
#include "io/campaign_file.h"
#include "judge/evaluate_case.h"
#include "report/case_trajectory.h"
#include "report/report_data.h"
#include "report/report_inputs.h"
#include "results/cases_csv.h"
#include "sample/sampler.h"

using namespace esv;
namespace fs = std::filesystem;

namespace {

// Example 3.2 on a short horizon (just past T_i ≈ 428 s) and a coarse step, so a case runs fast.
CampaignSpec ex3_2_short() {
  CampaignSpec spec =
      load_campaign(std::string(ESV_SOURCE_DIR "/campaigns/paper/ex3_2_theorem1.toml"));
  spec.plant.theta_lo = Eigen::Vector2d(0.1, -0.5);
  spec.plant.theta_hi = Eigen::Vector2d(0.5, -0.1);
  spec.simulation.horizon = 450.0;
  spec.simulation.steps_per_period = 16;
  spec.sampling.cases = 4;
  spec.sampling.profiles = {DelayProfileKind::Sine};
  spec.checks.audit_fraction = 0.0;
  return spec;
}

double min_bucket_margin(const CaseTrajectory& tr, int i) {
  double m = std::numeric_limits<double>::infinity();
  for (const auto& b : tr.buckets)
    if (!std::isnan(b.min_margin[i])) m = std::min(m, b.min_margin[i]);
  return m;
}

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() /
           ("esv_test_report_" + std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

}  // namespace

TEST_CASE("trace_case reproduces the campaign's worst envelope ratio and halves the step",
          "[report]") {
  const CampaignSpec spec = ex3_2_short();
  const CampaignContext ctx = prepare_campaign(spec);
  const Case c = draw_case(spec, 1, ctx.guarantee.epsilon);
  const CaseResult row = evaluate_case(ctx, c);
  REQUIRE(row.status == CaseStatus::Pass);
  const CaseTrajectory tr = trace_case(ctx, c, 500, row.worst_time, 1.0);
  // Deterministic re-simulation: the same worst ratio, coordinate and time, bitwise.
  CHECK(tr.worst_ratio == row.worst_ratio);
  CHECK(tr.worst_coordinate == row.worst_coordinate);
  CHECK(tr.worst_time == row.worst_time);
  REQUIRE(tr.buckets.size() == 500);
  std::int64_t steps = 0;
  for (const auto& b : tr.buckets) steps += b.steps;
  CHECK(steps > 450.0 / ctx.loop.dt - 2);  // every step landed in a bucket
  for (int i = 0; i < 2; ++i) {
    // The buckets' least margin is the run's least margin of that coordinate; positive (pass).
    CHECK(min_bucket_margin(tr, i) >= tr.min_margin);
    CHECK(min_bucket_margin(tr, i) > 0);
    // A half-step run happened (shared times matched) and its difference is small but not 0.
    CHECK(tr.halving_max[i] > 0);
    CHECK(tr.halving_max[i] < 1e-6);
    CHECK(tr.halving_tail_max[i] <= tr.halving_max[i]);
  }
  CHECK(std::min(min_bucket_margin(tr, 0), min_bucket_margin(tr, 1)) == tr.min_margin);
  CHECK(std::abs(tr.worst_ratio_half_step - tr.worst_ratio) < 1e-5);
  // Zoom: every step of the window, bounds NaN only before D_M.
  REQUIRE(!tr.zoom_t.empty());
  CHECK(tr.zoom_t.front() >= row.worst_time - 1.0);
  CHECK(tr.zoom_t.back() <= row.worst_time + 1.0);
  CHECK(tr.zoom_abs.size() == 2 * tr.zoom_t.size());
  for (std::size_t k = 0; k < tr.zoom_t.size(); ++k)
    CHECK(std::isnan(tr.zoom_bound[2 * k]) == (tr.zoom_t[k] < ctx.guarantee.D_M));
}

TEST_CASE("trace_case shows a violation when the bound is scaled below the trajectory",
          "[report]") {
  CampaignSpec spec = ex3_2_short();
  spec.checks.bound_scale = 0.01;  // the envelope is ~50x above this case (ratio ~0.02)
  const CampaignContext ctx = prepare_campaign(spec);
  const Case c = draw_case(spec, 1, ctx.guarantee.epsilon);
  const CaseResult row = evaluate_case(ctx, c);
  INFO("ratio " << row.worst_ratio << " note " << row.note);
  REQUIRE(row.status == CaseStatus::Violation);
  const CaseTrajectory tr = trace_case(ctx, c, 200);
  CHECK(tr.worst_ratio == row.worst_ratio);
  CHECK(tr.worst_ratio > 1.0);
  CHECK(tr.min_margin < 0);
  CHECK(std::min(min_bucket_margin(tr, 0), min_bucket_margin(tr, 1)) < 0);
  CHECK(tr.omega[0] == Approx(0.01 * ctx.guarantee.Omega(0)).epsilon(1e-15));
}

TEST_CASE("half_step_context halves the step and turns the nested audit off", "[report]") {
  CampaignSpec spec = ex3_2_short();
  spec.checks.audit_fraction = 1.0;
  const CampaignContext ctx = prepare_campaign(spec);
  const CampaignContext half = half_step_context(ctx);
  CHECK(half.loop.dt == ctx.loop.dt / 2);
  CHECK(half.audit_loop.dt == ctx.loop.dt / 4);
  CHECK(half.spec.checks.audit_fraction == 0.0);
  const Case c = draw_case(spec, 0, ctx.guarantee.epsilon);
  const CaseResult fine = evaluate_case(half, c);
  CHECK(std::isnan(fine.audit_error));  // not audited again
  const CaseResult coarse = evaluate_case(ctx, c);
  CHECK(fine.tail_max[0] != coarse.tail_max[0]);  // a different step really ran
  CHECK(std::abs(fine.tail_max[0] - coarse.tail_max[0]) < 1e-2 * coarse.tail_max[0]);
}

TEST_CASE("load_report_inputs: missing or mismatched inputs are one-line InputErrors", "[report]") {
  TempDir tmp;
  const std::string campaign = std::string(ESV_SOURCE_DIR "/campaigns/paper/ex3_2_theorem1.toml");
  CHECK_THROWS_AS(load_report_inputs((tmp.path / "nope").string(), ""), InputError);
  CHECK_THROWS_WITH(load_report_inputs(tmp.path.string(), campaign),
                    Catch::Contains("summary.json") && Catch::Contains("missing"));
  { std::ofstream(tmp.path / "summary.json") << R"({"statistics": {"campaign": "other"}})"; }
  CHECK_THROWS_WITH(load_report_inputs(tmp.path.string(), campaign), Catch::Contains("cases.csv"));
  { std::ofstream(tmp.path / "cases.csv") << cases_csv_header(2) << "\n"; }
  CHECK_THROWS_WITH(load_report_inputs(tmp.path.string(), ""), Catch::Contains("campaign_file"));
  CHECK_THROWS_WITH(load_report_inputs(tmp.path.string(), campaign), Catch::Contains("\"other\""));
  // Found through a counterexample's source_file; the right name, but no rows.
  {
    std::ofstream(tmp.path / "summary.json") << R"({"statistics": {"campaign": "ex3_2_theorem1"}})";
    fs::create_directories(tmp.path / "counterexamples");
    nlohmann::json cx{{"source_file", campaign}};
    std::ofstream(tmp.path / "counterexamples" / "case_7.json") << cx.dump();
  }
  CHECK_THROWS_WITH(load_report_inputs(tmp.path.string(), ""), Catch::Contains("no case"));
  // With one row it loads, and reports how the campaign was found.
  {
    CaseResult r = blank_case_result(draw_case(ex3_2_short(), 0, 0.25), 2);
    r.status = CaseStatus::Pass;
    std::ofstream(tmp.path / "cases.csv", std::ios::app) << format_case_row(r, 2);
  }
  const ReportInputs in = load_report_inputs(tmp.path.string(), "");
  CHECK(in.campaign_found == "counterexample");
  CHECK(in.rows.size() == 1);
  CHECK(in.n == 2);
  CHECK_THROWS_WITH(case_to_trace(in, -1), Catch::Contains("worst_cases"));
  CHECK(case_to_trace(in, 0).id == 0);
  CHECK_THROWS_WITH(case_to_trace(in, 5), Catch::Contains("no row"));
}
