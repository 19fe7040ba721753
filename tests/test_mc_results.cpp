#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/input_error.h"
#include "mc/summary.h"
#include "results/cases_csv.h"
#include "results/counterexample.h"
#include "sample/stats.h"
#include "test_mc_fake_evaluator.h"
#include "test_mc_specs.h"

using namespace esv;
namespace fs = std::filesystem;

namespace {
fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("esv_mc_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
std::vector<CaseResult> sample_results(const CampaignSpec& spec, int count) {
  std::vector<CaseResult> rows;
  for (int id = 0; id < count; ++id)
    rows.push_back(test::fake_evaluate(spec, draw_case(spec, id, 0.25), false));
  return rows;
}
}  // namespace

TEST_CASE("judge_case: pass, violation, scaled-down bound, audit, empty tail", "[mc][results]") {
  auto spec = test::example_3_3_uncertain(200);
  spec.checks.audit_fraction = 1.0;
  int pass = 0, violation = 0, inconclusive = 0;
  for (int id = 0; id < 200; ++id) {
    const Case c = draw_case(spec, id, 0.25);
    const CaseResult r = test::fake_evaluate(spec, c, false);
    const double e0 = std::abs(c.theta_hat0(0) - c.theta_star(0));
    const double e1 = std::abs(c.theta_hat0(1) - c.theta_star(1));
    // The synthetic error starts at e_i·e^(-0.02) + 0.01 sin 2 against B(2) = B0 e^(-0.016)+0.02.
    // Beyond the ripple's reach (0.01), the verdict is certain:
    if (std::max(e0, e1) * std::exp(-0.02) > test::kFakeB0 * std::exp(-0.016) + 0.02 + 0.01)
      CHECK(r.status == CaseStatus::Violation);
    if (r.status == CaseStatus::Pass) CHECK(r.worst_ratio < 1.0);
    pass += r.status == CaseStatus::Pass;
    violation += r.status == CaseStatus::Violation;
    inconclusive += r.status == CaseStatus::Inconclusive;
    CHECK(r.conservatism[0] == Approx(0.05 / r.tail_max[0]));
    // The transient's rate is 0.01; the fit is within 10% because at T_end = 500 s the transient
    // (0.3 e^-5) is still a quarter of the ripple the plateau estimate takes for the settled level.
    if (e0 > 0.1) CHECK(r.decay_rate[0] == Approx(0.01).epsilon(0.1));
  }
  CHECK(pass > 0);
  CHECK(violation > 0);
  CHECK(inconclusive > 0);  // audit errors 4e-4 next to margins below 4e-3
  // bound_scale < 1 turns every case into a violation (the check can fail).
  spec.checks.bound_scale = 0.1;
  for (int id = 0; id < 20; ++id)
    CHECK(test::fake_evaluate(spec, draw_case(spec, id, 0.25), false).status ==
          CaseStatus::Violation);
  // A tail beyond the horizon: inconclusive, never pass.
  spec.checks.bound_scale = 1.0;
  const Case c = draw_case(spec, 150, 0.25);
  EnvelopeRecord env;
  env.worst_ratio = 0.5;
  env.worst_theta_ratio = 0.5;
  env.min_margin = 0.1;
  TailMax tail({1e9, 1e9});
  DecayFit decay(2, 0, 1);
  GuaranteeFigures g{{0.1, 0.1}, {1, 1}, {1.1, 1.1}, {1e9, 1e9}, {}};
  CHECK(judge_case(c, g, env, tail, decay, {}, spec.checks).status == CaseStatus::Inconclusive);
  SimulationOutcome diverged;
  diverged.diverged = true;
  CHECK(judge_case(c, g, env, tail, decay, diverged, spec.checks).status == CaseStatus::Diverged);
  g.omega.pop_back();
  CHECK_THROWS_AS(judge_case(c, g, env, tail, decay, {}, spec.checks), std::invalid_argument);
}

TEST_CASE("cases.csv: rows round-trip bitwise, summary from the file equals the in-memory one",
          "[mc][results]") {
  const auto spec = test::example_3_3_uncertain(60);
  const auto rows = sample_results(spec, 60);
  const fs::path dir = fresh_dir("roundtrip");
  const std::string path = (dir / "cases.csv").string();
  {
    auto w = CasesCsvWriter::open_new(path, 2);
    for (const auto& r : rows) w.write(r);
  }
  const auto back = read_cases_csv(path, 2);
  REQUIRE(back.rows.size() == rows.size());
  CHECK(!back.torn_tail);
  CHECK(back.valid_bytes == fs::file_size(path));
  for (std::size_t k = 0; k < rows.size(); ++k) {
    CHECK(format_case_row(back.rows[k], 2) == format_case_row(rows[k], 2));
    CHECK(back.rows[k].drawn.H == rows[k].drawn.H);  // bitwise doubles
    CHECK(back.rows[k].drawn.delay.seed == rows[k].drawn.delay.seed);
  }
  const auto a = summarise_cases(spec, rows, 2).dump();
  const auto b = summarise_cases(spec, back.rows, 2).dump();
  CHECK(a == b);
  // Order of the rows does not matter.
  std::vector<CaseResult> reversed(rows.rbegin(), rows.rend());
  CHECK(summarise_cases(spec, reversed, 2).dump() == a);
  fs::remove_all(dir);
}

TEST_CASE("cases.csv: a torn last line is dropped, a bad middle line or header throws",
          "[mc][results]") {
  const auto spec = test::example_3_2(10);
  const auto rows = sample_results(spec, 10);
  const fs::path dir = fresh_dir("torn");
  const std::string path = (dir / "cases.csv").string();
  {
    auto w = CasesCsvWriter::open_new(path, 2);
    for (const auto& r : rows) w.write(r);
  }
  const auto full = fs::file_size(path);
  fs::resize_file(path, full - 17);  // cut inside the last row
  auto torn = read_cases_csv(path, 2);
  CHECK(torn.torn_tail);
  CHECK(torn.rows.size() == 9);
  // Resuming cuts the torn bytes and appends after the last complete row.
  {
    auto w = CasesCsvWriter::open_resume(path, 2, torn.valid_bytes);
    w.write(rows[9]);
  }
  const auto healed = read_cases_csv(path, 2);
  CHECK(!healed.torn_tail);
  CHECK(healed.rows.size() == 10);
  CHECK(fs::file_size(path) == full);
  // Garbage in the middle is not silently skipped.
  {
    std::ofstream out(path, std::ios::app);
    out << "garbage,row\n";
    out << format_case_row(rows[0], 2);
  }
  CHECK_THROWS_AS(read_cases_csv(path, 2), InputError);
  // A file of another dimension is refused.
  CHECK_THROWS_AS(read_cases_csv(path, 3), InputError);
  fs::remove_all(dir);
}

TEST_CASE("summary: counts, Clopper-Pearson, worst cases, duplicate ids", "[mc][results]") {
  auto spec = test::example_3_3_uncertain(80);
  auto rows = sample_results(spec, 80);
  const auto s = summarise_cases(spec, rows, 2);
  std::int64_t v = 0, p = 0, inc = 0, d = 0;
  for (const auto& r : rows) {
    v += r.status == CaseStatus::Violation;
    p += r.status == CaseStatus::Pass;
    inc += r.status == CaseStatus::Inconclusive;
    d += r.status == CaseStatus::Diverged;
  }
  CHECK(s["counts"]["violation"] == v);
  CHECK(s["counts"]["pass"] == p);
  CHECK(s["violation_probability"]["failures"] == v + d);
  CHECK(s["violation_probability"]["trials"] == 80 - inc);
  CHECK(s["violation_probability"]["upper_bound"].get<double>() ==
        Approx(clopper_pearson_upper(v + d, 80 - inc)));
  CHECK(s["extreme_cases"] == 32);
  // Worst cases: descending ratios, the first is the max.
  double max_ratio = 0;
  for (const auto& r : rows) max_ratio = std::max(max_ratio, r.worst_ratio);
  REQUIRE(s["worst_cases"].size() == 10);
  CHECK(s["worst_cases"][0]["worst_ratio"].get<double>() == max_ratio);
  for (int k = 1; k < 10; ++k)
    CHECK(s["worst_cases"][k]["worst_ratio"].get<double>() <=
          s["worst_cases"][k - 1]["worst_ratio"].get<double>());
  // Conservatism quantiles lie within their bootstrap intervals.
  for (const auto& q : s["coordinates"][0]["conservatism"]["quantiles"]) {
    CHECK(q["ci"][0].get<double>() <= q["value"].get<double>());
    CHECK(q["ci"][1].get<double>() >= q["value"].get<double>());
  }
  // The run's tightness bracket: the largest tail max per coordinate over the judged rows, with
  // its own case's bound, and the largest envelope ratio against 1.
  const auto& tight = s["tightness"];
  for (int i = 0; i < 2; ++i) {
    const CaseResult* worst = nullptr;
    for (const auto& r : rows)
      if (r.status != CaseStatus::OutsideAssumptions && r.status != CaseStatus::Diverged &&
          std::isfinite(r.tail_max[i]) && (!worst || r.tail_max[i] > worst->tail_max[i]))
        worst = &r;
    REQUIRE(worst);
    const auto& b = tight["coordinates"][i]["tail"];
    CHECK(b["worst_found"].get<double>() == worst->tail_max[i]);
    CHECK(b["case"] == worst->id);
    CHECK(b["ratio"].get<double>() == worst->tail_max[i] / worst->tail_bound[i]);
    CHECK(b["worst_found"] == s["coordinates"][i]["tail_max_largest"]);
  }
  CHECK(tight["envelope"]["worst_found"].get<double>() <= max_ratio);
  CHECK(tight["envelope"]["guaranteed"].get<double>() == 1.0);
  // An identical duplicate is kept once; a conflicting one throws.
  rows.push_back(rows[5]);
  CHECK(summarise_cases(spec, rows, 2).dump() == s.dump());
  rows.back().worst_ratio += 1e-12;
  CHECK_THROWS_AS(summarise_cases(spec, rows, 2), std::runtime_error);
  // No rows at all: a summary with zero counts and a bound of 1, not a crash.
  const auto empty = summarise_cases(spec, {}, 2);
  CHECK(empty["cases"] == 0);
  CHECK(empty["violation_probability"]["upper_bound"].get<double>() == 1.0);
}

TEST_CASE("counterexample files are replayable: the drawn case comes back exactly",
          "[mc][results]") {
  auto spec = test::example_3_3_uncertain(100);
  spec.checks.bound_scale = 0.1;  // every case violates
  const Case c = draw_case(spec, 77, 0.25);
  const CaseResult r = test::fake_evaluate(spec, c, false);
  REQUIRE(r.status == CaseStatus::Violation);
  const fs::path dir = fresh_dir("cx");
  const std::string path = write_counterexample(dir.string(), spec, 0.25, r);
  const Counterexample cx = read_counterexample(path);
  CHECK(cx.seed == spec.sampling.seed);
  CHECK(cx.id == 77);
  CHECK(cx.epsilon == 0.25);
  CHECK(cx.status == CaseStatus::Violation);
  CHECK(cx.worst_ratio == r.worst_ratio);
  CHECK(cx.drawn.H == c.H);
  CHECK(cx.drawn.theta_star == c.theta_star);
  CHECK(cx.drawn.Q_star == c.Q_star);
  CHECK(cx.drawn.theta_hat0 == c.theta_hat0);
  CHECK(cx.drawn.delay.kind == c.delay.kind);
  CHECK(cx.drawn.delay.nu == c.delay.nu);
  CHECK(cx.drawn.delay.seed == c.delay.seed);
  // ... and equals the sampler's case for (seed, id, ε).
  CHECK(draw_case(spec, cx.id, cx.epsilon).H == cx.drawn.H);
  {
    std::ofstream bad(dir / "bad.json");
    bad << "{\"format\": \"esv-counterexample-1\"}";
  }
  CHECK_THROWS_AS(read_counterexample((dir / "bad.json").string()), InputError);
  CHECK_THROWS_AS(read_counterexample((dir / "missing.json").string()), InputError);
  fs::remove_all(dir);
}
