#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "core/input_error.h"
#include "mc/runner.h"
#include "results/cases_csv.h"
#include "results/counterexample.h"
#include "sample/sampler.h"
#include "test_mc_fake_evaluator.h"
#include "test_mc_specs.h"

using namespace esv;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("esv_mc_run_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

// Ex 3.3 with uncertainty, every ΔD family, and an H̄ close enough to indefinite that some cases
// fall outside the assumptions: every status occurs.
CampaignSpec runner_spec() {
  auto spec = test::example_3_3_uncertain(120);
  spec.plant.H_bar = Eigen::Matrix2d{{-2.0, -1.0}, {-1.0, -0.7}};  // eigenvalues ≈ -2.5, -0.18
  spec.checks.audit_fraction = 0.3;
  return spec;
}

RunOptions options(const fs::path& dir, int threads) {
  RunOptions o;
  o.out_dir = dir.string();
  o.epsilon = 0.25;
  o.threads = threads;
  o.progress = ProgressMode::Never;
  o.summary.max_replicates = 200;
  return o;
}

std::multiset<std::string> rows_of(const fs::path& dir) {
  std::multiset<std::string> s;
  for (const auto& r : read_cases_csv((dir / "cases.csv").string(), 2).rows)
    s.insert(format_case_row(r, 2));
  return s;
}

}  // namespace

TEST_CASE("runner: 1 and 2 threads give the same rows and the same summary", "[mc][runner]") {
  const auto spec = runner_spec();
  const auto eval = [&](const Case& c) { return test::fake_evaluate(spec, c); };
  const fs::path a = fresh_dir("t1"), b = fresh_dir("t2");
  const auto ra = run_campaign(spec, {0, 120}, eval, options(a, 1));
  const auto rb = run_campaign(spec, {0, 120}, eval, options(b, 2));
  CHECK(ra.evaluated == 120);
  CHECK(!ra.interrupted);
  CHECK(ra.summary["complete"] == true);
  CHECK(ra.summary["statistics"].dump() == rb.summary["statistics"].dump());
  CHECK(rows_of(a) == rows_of(b));
  const auto& counts = ra.summary["statistics"]["counts"];
  CHECK(counts["pass"].get<int>() > 0);
  CHECK(counts["violation"].get<int>() > 0);
  CHECK(counts["outside-assumptions"].get<int>() > 0);
  // Each violation left a replayable counterexample that matches the sampler.
  int files = 0;
  for (const auto& e : fs::directory_iterator(a / "counterexamples")) {
    const auto cx = read_counterexample(e.path().string());
    CHECK(draw_case(spec, cx.id, 0.25).H == cx.drawn.H);
    ++files;
  }
  CHECK(files == counts["violation"].get<int>() + counts["diverged"].get<int>());
  // summary.json on disk is what was returned.
  std::ifstream in(a / "summary.json");
  CHECK(nlohmann::json::parse(in)["statistics"].dump() == ra.summary["statistics"].dump());
  // Outside-assumption cases are recorded, never evaluated.
  for (const auto& r : read_cases_csv((a / "cases.csv").string(), 2).rows)
    if (r.status == CaseStatus::OutsideAssumptions) {
      CHECK(assumption_violation(spec, r.drawn));
      CHECK(std::isnan(r.worst_ratio));
    }
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_CASE("runner: split ranges merge to the summary of one run", "[mc][runner]") {
  const auto spec = runner_spec();
  const auto eval = [&](const Case& c) { return test::fake_evaluate(spec, c, false); };
  const fs::path whole = fresh_dir("whole"), lo = fresh_dir("lo"), hi = fresh_dir("hi");
  const auto all = run_campaign(spec, {0, 120}, eval, options(whole, 2));
  const auto part = run_campaign(spec, {0, 50}, eval, options(lo, 2));
  run_campaign(spec, {50, 120}, eval, options(hi, 1));
  CHECK(part.summary["complete"] == true);
  CHECK(part.summary["statistics"]["cases"] == 50);
  auto o = options(whole, 1).summary;
  CHECK(merge_results(spec, {lo.string(), hi.string()}, o).dump() ==
        all.summary["statistics"].dump());
  CHECK(merge_results(spec, {hi.string(), lo.string()}, o).dump() ==
        all.summary["statistics"].dump());
  fs::remove_all(whole);
  fs::remove_all(lo);
  fs::remove_all(hi);
}

TEST_CASE("runner: resume after a torn cases.csv gives the uninterrupted summary", "[mc][runner]") {
  const auto spec = runner_spec();
  std::atomic<int> calls{0};
  const auto eval = [&](const Case& c) {
    ++calls;
    return test::fake_evaluate(spec, c, false);
  };
  const fs::path ref = fresh_dir("ref"), cut = fresh_dir("cut");
  const auto full = run_campaign(spec, {0, 120}, eval, options(ref, 2));
  // Simulate a SIGKILL mid-row: keep the header and part of the file, cut inside a row.
  fs::create_directories(cut);
  fs::copy_file(ref / "cases.csv", cut / "cases.csv");
  const auto size = fs::file_size(cut / "cases.csv");
  fs::resize_file(cut / "cases.csv", size / 2);
  const auto before = read_cases_csv((cut / "cases.csv").string(), 2);
  REQUIRE(before.torn_tail);
  calls = 0;
  auto o = options(cut, 2);
  o.resume = true;
  const auto resumed = run_campaign(spec, {0, 120}, eval, o);
  CHECK(resumed.resumed == static_cast<std::int64_t>(before.rows.size()));
  CHECK(resumed.summary["complete"] == true);
  CHECK(resumed.summary["statistics"].dump() == full.summary["statistics"].dump());
  CHECK(rows_of(cut) == rows_of(ref));
  // Only the missing cases were evaluated (outside-assumption ones are not evaluated at all).
  CHECK(calls.load() <= 120 - static_cast<int>(before.rows.size()));
  // Resuming a finished run does nothing and changes nothing.
  const auto again = run_campaign(spec, {0, 120}, eval, o);
  CHECK(again.evaluated == 0);
  CHECK(again.summary["statistics"].dump() == full.summary["statistics"].dump());
  fs::remove_all(ref);
  fs::remove_all(cut);
}

TEST_CASE("runner: SIGINT finishes in-flight cases, flushes, and resume completes",
          "[mc][runner]") {
  const auto spec = runner_spec();
  std::atomic<int> calls{0};
  const auto eval = [&](const Case& c) {
    if (++calls == 30) std::raise(SIGINT);  // as if the user pressed Ctrl-C here
    return test::fake_evaluate(spec, c, false);
  };
  const fs::path ref = fresh_dir("sigref"), dir = fresh_dir("sig");
  const auto full = run_campaign(
      spec, {0, 120}, [&](const Case& c) { return test::fake_evaluate(spec, c, false); },
      options(ref, 1));
  const auto stopped = run_campaign(spec, {0, 120}, eval, options(dir, 1));
  CHECK(stopped.interrupted);
  CHECK(stopped.summary["complete"] == false);
  const auto flushed = read_cases_csv((dir / "cases.csv").string(), 2);
  CHECK(!flushed.torn_tail);
  CHECK(flushed.rows.size() >= 30);
  CHECK(flushed.rows.size() < 120);
  auto o = options(dir, 2);
  o.resume = true;
  const auto resumed = run_campaign(
      spec, {0, 120}, [&](const Case& c) { return test::fake_evaluate(spec, c, false); }, o);
  CHECK(!resumed.interrupted);
  CHECK(resumed.summary["statistics"].dump() == full.summary["statistics"].dump());
  fs::remove_all(ref);
  fs::remove_all(dir);
}

TEST_CASE("runner: bad input is refused before any case runs", "[mc][runner]") {
  const auto spec = runner_spec();
  int calls = 0;
  const auto eval = [&](const Case& c) {
    ++calls;
    return test::fake_evaluate(spec, c, false);
  };
  const fs::path dir = fresh_dir("bad");
  CHECK_THROWS_AS(run_campaign(spec, {0, 121}, eval, options(dir, 1)), InputError);
  CHECK_THROWS_AS(run_campaign(spec, {5, 5}, eval, options(dir, 1)), InputError);
  CHECK_THROWS_AS(run_campaign(spec, {-1, 5}, eval, options(dir, 1)), InputError);
  auto no_eps = options(dir, 1);
  no_eps.epsilon = 0;
  CHECK_THROWS_AS(run_campaign(spec, {0, 5}, eval, no_eps), InputError);
  CHECK(calls == 0);
  run_campaign(spec, {0, 5}, eval, options(dir, 1));
  const int after_first = calls;
  // An existing results folder is never overwritten without --force or --resume.
  CHECK_THROWS_AS(run_campaign(spec, {0, 5}, eval, options(dir, 1)), InputError);
  CHECK(calls == after_first);
  auto force = options(dir, 1);
  force.force = true;
  CHECK(run_campaign(spec, {0, 5}, eval, force).evaluated == 5);
  fs::remove_all(dir);
}

TEST_CASE("runner: an exception in evaluate is rethrown after the finished rows are flushed",
          "[mc][runner]") {
  const auto spec = runner_spec();
  std::atomic<int> calls{0};
  std::atomic<std::int64_t> failing{-1};
  const auto eval = [&](const Case& c) {
    if (++calls == 10) {
      failing = c.id;
      throw std::runtime_error("simulator failed");
    }
    return test::fake_evaluate(spec, c, false);
  };
  const fs::path dir = fresh_dir("throw");
  CHECK_THROWS_WITH(run_campaign(spec, {0, 40}, eval, options(dir, 1)), "simulator failed");
  const auto f = read_cases_csv((dir / "cases.csv").string(), 2);
  CHECK(!f.torn_tail);
  CHECK(f.rows.size() >= 9);
  CHECK(static_cast<std::int64_t>(f.rows.size()) == failing.load());  // 1 thread: ids before it
  for (const auto& r : f.rows) CHECK(r.id != failing.load());
  fs::remove_all(dir);
}

TEST_CASE("progress line format", "[mc][runner]") {
  CHECK(format_progress(1234, 10000, 35.25, 2) ==
        "1234/10000 cases, 35.2/s, ETA 4m09s, 2 violations");
  CHECK(format_progress(0, 10, 0.0, 0) == "0/10 cases, 0.0/s, ETA ?, 0 violations");
  CHECK(format_progress(0, 100000, 10.0, 0) == "0/100000 cases, 10.0/s, ETA 2h46m, 0 violations");
}

// The child half of the SIGKILL test: runs a campaign into $ESV_MC_KILL_DIR, held after 20 rows
// (ESV_TEST_HOLD, set by the parent) until it is killed.
TEST_CASE("runner: SIGKILL child (run by the test below)", "[.mc-kill-child]") {
  const char* dir = std::getenv("ESV_MC_KILL_DIR");
  if (!dir) return;  // selected by the file tag in ctest: only the parent test below runs it
  const auto spec = runner_spec();
  const auto eval = [&](const Case& c) { return test::fake_evaluate(spec, c, false); };
  run_campaign(spec, {0, 120}, eval, options(dir, 2));
}

TEST_CASE("runner: a run killed with SIGKILL resumes to the uninterrupted summary",
          "[mc][runner]") {
  const auto spec = runner_spec();
  const auto eval = [&](const Case& c) { return test::fake_evaluate(spec, c, false); };
  const fs::path ref = fresh_dir("killref"), dir = fresh_dir("kill");
  const auto full = run_campaign(spec, {0, 120}, eval, options(ref, 2));
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    setenv("ESV_MC_KILL_DIR", dir.c_str(), 1);
    setenv("ESV_TEST_HOLD", "rows:20", 1);
    execl(self.c_str(), self.c_str(), "[.mc-kill-child]", static_cast<char*>(nullptr));
    _exit(127);
  }
  // The child holds after its 20th row (one row per lock: the other thread waits on the lock), so
  // 20 rows is a state it stays in until killed; the limit is for a child that never gets there.
  std::size_t held = 0;
  for (int k = 0; k < 60000 && held < 20; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (fs::exists(dir / "cases.csv"))
      held = read_cases_csv((dir / "cases.csv").string(), 2).rows.size();
  }
  REQUIRE(held == 20);
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  REQUIRE(WIFSIGNALED(status));
  const auto partial = read_cases_csv((dir / "cases.csv").string(), 2);
  CHECK(partial.rows.size() == 20);
  auto o = options(dir, 2);
  o.resume = true;
  const auto resumed = run_campaign(spec, {0, 120}, eval, o);
  CHECK(resumed.summary["complete"] == true);
  CHECK(resumed.summary["statistics"].dump() == full.summary["statistics"].dump());
  CHECK(rows_of(dir) == rows_of(ref));
  fs::remove_all(ref);
  fs::remove_all(dir);
}
