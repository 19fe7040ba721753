// The batched case evaluator (judge/batch_evaluate.h) and the chunked runner: a case's row must not
// depend on which cases shared its SIMD batch, so resume, --cases splits and thread counts give
// the same cases.csv bit for bit; and it must agree with the scalar evaluate_case().
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "esv_source_dir.h"
#include "io/campaign_file.h"
#include "judge/batch_evaluate.h"
#include "judge/evaluate_case.h"
#include "mc/runner.h"
#include "results/cases_csv.h"
#include "sample/sampler.h"

using namespace esv;
namespace fs = std::filesystem;

namespace {

CampaignSpec ex3_2_batch(std::int64_t cases) {
  CampaignSpec spec =
      load_campaign(std::string(ESV_SOURCE_DIR "/campaigns/paper/ex3_2_theorem1.toml"));
  spec.sampling.cases = cases;
  spec.checks.audit_fraction = 0.3;  // some audited cases (scalar dt/2 rerun after the batch)
  return spec;
}

std::string row(const CaseResult& r) { return format_case_row(r, 2); }

std::vector<Case> draw(const CampaignSpec& spec, double eps, std::vector<std::int64_t> ids) {
  std::vector<Case> out;
  for (auto id : ids) out.push_back(draw_case(spec, id, eps));
  return out;
}

std::multiset<std::string> rows_of(const fs::path& dir) {
  std::multiset<std::string> s;
  for (const auto& r : read_cases_csv((dir / "cases.csv").string(), 2).rows) s.insert(row(r));
  return s;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("esv_mc_batch_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

}  // namespace

TEST_CASE("evaluate_batch: a case's result does not depend on its batch mates", "[mc][batch]") {
  const auto spec = ex3_2_batch(1000);
  const auto ctx = prepare_campaign(spec);
  const double eps = ctx.guarantee.epsilon;
  // Outside the hypothesis: θ* moved so that |ϑ̃(D_M)| > σ̄0 (judged without simulation).
  std::vector<Case> a = draw(spec, eps, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9});
  Case outside = a[2];
  outside.theta_star = outside.theta_hat0 + Eigen::Vector2d(2.0, 0.0);
  a.push_back(outside);
  std::vector<Case> b = draw(spec, eps, {5, 9, 3});  // other lanes, other mates, a partial batch
  const auto ra = evaluate_batch(ctx, a);
  const auto rb = evaluate_batch(ctx, b);
  REQUIRE(ra.size() == a.size());
  REQUIRE(rb.size() == b.size());
  CHECK(row(rb[0]) == row(ra[5]));
  CHECK(row(rb[1]) == row(ra[9]));
  CHECK(row(rb[2]) == row(ra[3]));
  CHECK(ra.back().status == CaseStatus::OutsideAssumptions);
  CHECK(row(ra.back()) == row(evaluate_case(ctx, outside)));
  // A one-case batch is the same again.
  CHECK(row(evaluate_batch(ctx, std::span<const Case>(&a[9], 1))[0]) == row(ra[9]));

  // Against the scalar path: same verdict, figures equal to the kernel's rounding.
  int audited = 0;
  for (std::size_t k = 0; k < 10; ++k) {
    const CaseResult s = evaluate_case(ctx, a[k]);
    INFO("case " << k << " scalar " << row(s) << " batched " << row(ra[k]));
    CHECK(ra[k].status == s.status);
    CHECK(ra[k].worst_ratio == Approx(s.worst_ratio).epsilon(1e-9));
    CHECK(ra[k].min_margin == Approx(s.min_margin).epsilon(1e-9));
    CHECK(std::isnan(ra[k].audit_error) == std::isnan(s.audit_error));
    audited += !std::isnan(s.audit_error);
  }
  CHECK(audited > 0);  // the audit rerun was exercised
}

TEST_CASE("evaluate_batch: a sine-ΔD case gives the same bits beside a square-ΔD case",
          "[mc][batch]") {
  // The kernel rotates the sine ΔD only when every lane of a batch is sine-like; the evaluator
  // must not let a square mate change a sine case's path (and bits).
  auto spec = ex3_2_batch(1000);
  spec.checks.audit_fraction = 0.0;
  const auto ctx = prepare_campaign(spec);
  const double eps = ctx.guarantee.epsilon;
  std::vector<Case> sine, square;
  for (std::int64_t id = 0; id < 200 && (sine.size() < 2 || square.empty()); ++id) {
    const Case c = draw_case(spec, id, eps);
    if (c.delay.kind == DelayProfileKind::Sine && sine.size() < 2) sine.push_back(c);
    if (c.delay.kind == DelayProfileKind::Square && square.empty()) square.push_back(c);
  }
  REQUIRE(sine.size() == 2);
  REQUIRE(square.size() == 1);
  const std::vector<Case> alone = {sine[0], sine[1]}, mixed = {sine[0], square[0]};
  CHECK(row(evaluate_batch(ctx, alone)[0]) == row(evaluate_batch(ctx, mixed)[0]));
}

TEST_CASE("evaluate_batch: a too-small bound is caught as in the scalar path", "[mc][batch]") {
  auto spec = ex3_2_batch(1000);
  spec.checks.bound_scale = 0.2;
  spec.checks.audit_fraction = 0.0;
  const auto ctx = prepare_campaign(spec);
  const auto cases = draw(spec, ctx.guarantee.epsilon, {1, 2, 3, 4});
  const auto r = evaluate_batch(ctx, cases);
  int violations = 0;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    violations += r[k].status == CaseStatus::Violation;
    CHECK(r[k].status == evaluate_case(ctx, cases[k]).status);
  }
  CHECK(violations > 0);
}

TEST_CASE("run_campaign_chunked: 1 and 2 threads, split and resumed ranges give the same rows",
          "[mc][batch]") {
  const auto spec = ex3_2_batch(1000);
  const auto ctx = prepare_campaign(spec);
  const ChunkEvaluator eval = [&ctx](std::span<const Case> c) { return evaluate_batch(ctx, c); };
  auto options = [&](const fs::path& dir, int threads) {
    RunOptions o;
    o.out_dir = dir.string();
    o.epsilon = ctx.guarantee.epsilon;
    o.threads = threads;
    o.progress = ProgressMode::Never;
    o.summary.max_replicates = 200;
    return o;
  };
  const auto d1 = fresh_dir("t1"), d2 = fresh_dir("t2"), d3 = fresh_dir("split");
  const auto r1 = run_campaign_chunked(spec, {0, 20}, eval, options(d1, 1));
  const auto r2 = run_campaign_chunked(spec, {0, 20}, eval, options(d2, 2));
  CHECK(r1.evaluated == 20);
  CHECK(rows_of(d1) == rows_of(d2));
  CHECK(r1.summary["statistics"] == r2.summary["statistics"]);
  // [0, 3) then a resume of [0, 20): the chunks regroup (3..10, 11..18, 19) yet the rows match.
  run_campaign_chunked(spec, {0, 3}, eval, options(d3, 1));
  auto o = options(d3, 2);
  o.resume = true;
  const auto r3 = run_campaign_chunked(spec, {0, 20}, eval, o);
  CHECK(r3.resumed == 3);
  CHECK(r3.evaluated == 17);
  CHECK(rows_of(d3) == rows_of(d1));
  CHECK(r3.summary["statistics"] == r1.summary["statistics"]);
  for (const auto& d : {d1, d2, d3}) fs::remove_all(d);
}

TEST_CASE(
    "plan_chunks: every id once, audited ids first in chunks of their own, small runs "
    "in smaller chunks",
    "[mc][batch]") {
  auto spec = ex3_2_batch(1000);
  spec.checks.audit_fraction = 0.2;
  const auto check = [&](std::int64_t count, int chunk, int threads, std::int64_t want_width) {
    std::vector<std::int64_t> todo;
    for (std::int64_t id = 0; id < count; ++id) todo.push_back(3 * id);  // gaps, as after resume
    const std::vector<std::int64_t> before = todo;
    const auto starts = plan_chunks(spec, todo, chunk, threads);
    REQUIRE(starts.front() == 0);
    REQUIRE(starts.back() == count);
    CHECK(std::multiset<std::int64_t>(todo.begin(), todo.end()) ==
          std::multiset<std::int64_t>(before.begin(), before.end()));
    std::int64_t widest = 0, audited_chunks = 0;
    bool plain_seen = false;
    for (std::size_t q = 0; q + 1 < starts.size(); ++q) {
      const std::int64_t width = starts[q + 1] - starts[q];
      REQUIRE(width > 0);
      widest = std::max(widest, width);
      int audited = 0;
      for (std::int64_t k = starts[q]; k < starts[q + 1]; ++k) audited += is_audited(spec, todo[k]);
      if (chunk > 1) {
        CHECK((audited == 0 || audited == width));  // never mixed
        if (audited) {
          CHECK_FALSE(plain_seen);  // audited chunks come first
          CHECK(width <= kMinChunk);
          ++audited_chunks;
        } else {
          plain_seen = true;
        }
      }
    }
    CHECK(widest == want_width);
    if (chunk > 1) CHECK(audited_chunks > 0);
    if (chunk == 1) CHECK(todo == before);  // one id per chunk, in order
  };
  check(400, 16, 2, 16);  // enough chunks per thread: the full width
  check(60, 16, 2, 8);    // a small run: half width
  check(60, 16, 1, 8);
  check(10, 1, 2, 1);  // the scalar path: unchanged

  // With a key, no chunk holds two keys.
  std::vector<std::int64_t> todo;
  for (std::int64_t id = 0; id < 200; ++id) todo.push_back(id);
  const auto key = [](std::int64_t id) { return static_cast<int>(id % 3); };
  const auto starts = plan_chunks(spec, todo, 16, 2, key);
  REQUIRE(starts.back() == 200);
  for (std::size_t q = 0; q + 1 < starts.size(); ++q)
    for (std::int64_t k = starts[q]; k < starts[q + 1]; ++k) {
      CHECK(key(todo[k]) == key(todo[starts[q]]));
      CHECK(is_audited(spec, todo[k]) == is_audited(spec, todo[starts[q]]));
    }
}
