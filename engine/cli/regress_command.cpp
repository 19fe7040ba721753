// `esv regress [--campaigns DIR] [--baselines DIR] [--update-baselines] [--out DIR] [--threads N]`:
// the CI conservatism regression. Runs every campaign DIR/*.toml into a fresh results
// folder OUT/<name>, then compares its analytic figures and conservatism statistics with
// BASELINES/<name>.json (engine/regress/baseline.h; tolerances in campaigns/ci/README.md).
// `--junit FILE` writes the same verdicts as JUnit XML (results/junit_report.h).
// Exit status: 0 all within tolerance, 1 a violation, divergence, missing baseline or drift,
// 2 bad input (a campaign error, an unreadable baseline), 130 SIGINT.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/path_option.h"
#include "cli/run_setup.h"
#include "core/input_error.h"
#include "core/input_file.h"
#include "io/campaign_file.h"
#include "judge/evaluate_case.h"
#include "mc/runner.h"
#include "regress/baseline.h"
#include "results/folder_lock.h"
#include "results/json_file.h"
#include "results/junit_report.h"

namespace esv::cli {

namespace {

namespace fs = std::filesystem;

struct RegressOptions {
  std::string campaigns = "campaigns/ci";
  std::string baselines = "results/baselines";
  std::string out = "results/regress";
  bool update = false;
  int threads = 0;
  double statistic_tolerance = 0;  // 0: Tolerances' default
  std::string junit;               // JUnit XML of every campaign's checks; empty: none
};

// DIR/*.toml in name order, or DIR itself when it is one campaign file (one ctest test each).
std::vector<std::string> campaign_files(const std::string& dir) {
  std::error_code ec;
  if (fs::is_regular_file(dir, ec) && fs::path(dir).extension() == ".toml") return {dir};
  if (!fs::is_directory(dir, ec))
    throw InputError(dir, "--campaigns", "is neither a folder nor a .toml campaign file");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".toml") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(dir, "--campaigns", "holds no *.toml campaign");
  return files;
}

nlohmann::json read_baseline(const std::string& path) {
  require_regular_file(path, "baseline");
  std::ifstream in(path);
  try {
    return parse_json_input(in, path);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, "baseline", std::string("is not valid JSON: ") + e.what());
  }
}

void write_json(const std::string& path, const nlohmann::json& j) {
  std::ofstream out(path);
  out << j.dump(2) << "\n";
  if (!out) throw InputError(path, "--baselines", "cannot be written");
}

// The baseline comparison as three JUnit testcases (analytic figures, counts, conservatism
// statistics), each failing with its table when one of its figures is beyond tolerance.
std::vector<JunitCase> junit_baseline_checks(const std::string& campaign,
                                             const std::vector<regress::Difference>& diffs) {
  std::vector<JunitCase> out;
  const std::vector<std::pair<std::string, std::string>> groups = {
      {"analytic.", "baseline: analytic figures"},
      {"counts.", "baseline: case counts"},
      {"statistics.", "baseline: conservatism statistics"}};
  for (const auto& [prefix, name] : groups) {
    std::vector<regress::Difference> mine;
    std::size_t failed = 0;
    std::string which;
    for (const auto& d : diffs)
      if (d.figure.rfind(prefix, 0) == 0 && d.baseline != "-") {
        mine.push_back(d);
        if (d.verdict == regress::Verdict::Fail) {
          which += (failed++ ? ", " : "") + d.figure;
        }
      }
    JunitCase c = junit_case(name);
    if (failed > 0) {
      c.outcome = JunitCase::Outcome::Failure;
      c.message = fmt::format("{} figure(s) beyond tolerance: {}", failed, which);
      c.detail = regress::format_differences(campaign, mine);
    }
    out.push_back(c);
  }
  for (const auto& d : diffs)
    if (d.figure == "baseline")
      out.push_back(junit_case("baseline: present", JunitCase::Outcome::Failure, d.why, d.why));
  return out;
}

}  // namespace

void add_regress_command(CLI::App& app, int& exit_status) {
  auto opt = std::make_shared<RegressOptions>();
  auto* cmd = app.add_subcommand(
      "regress", "CI conservatism regression: run campaigns, compare with committed baselines");
  cmd->add_option("--campaigns", opt->campaigns,
                  "folder of campaign files, or one campaign file (default campaigns/ci)");
  cmd->add_option("--baselines", opt->baselines,
                  "folder of <name>.json baselines (default results/baselines)");
  cmd->add_flag(
      "--update-baselines", opt->update,
      "rewrite the baselines from this run (refused for a campaign that fails its checks)");
  cmd->add_option("--out", opt->out, "results folders go to OUT/<name> (default results/regress)")
      ->check(results_path_check());
  cmd->add_option("--threads", opt->threads, "worker threads (default: all cores)")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--statistic-tolerance", opt->statistic_tolerance,
                  "relative tolerance on the conservatism statistics (default 1e-6, see "
                  "campaigns/ci/README.md)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--junit", opt->junit,
                  "also write JUnit XML to FILE: a testsuite per campaign, a testcase per check");
  cmd->callback([opt, &exit_status] {
    check_junit_path(opt->junit, "--junit");
    regress::Tolerances tol;
    if (opt->statistic_tolerance > 0) tol.statistic_rel = opt->statistic_tolerance;
    // Every campaign is read and prepared before any simulation, so bad input stops at once.
    std::vector<CampaignContext> contexts;
    for (const auto& file : campaign_files(opt->campaigns)) {
      const CampaignSpec spec = load_campaign(file);
      if (spec.sampling.cases <= 0)
        throw InputError(file, "sampling.cases", "must be > 0 to run a campaign");
      contexts.push_back(prepare_campaign(spec));
    }
    if (!opt->update && !fs::is_directory(opt->baselines))
      throw InputError(opt->baselines, "--baselines",
                       "is not a folder (create it with --update-baselines)");
    if (opt->update) fs::create_directories(opt->baselines);

    bool failed = false;
    std::string tables, updated;
    std::vector<JunitSuite> suites;
    const auto t0 = std::chrono::steady_clock::now();
    for (const auto& ctx : contexts) {
      const CampaignSpec& spec = ctx.spec;
      RunOptions o;
      o.out_dir = (fs::path(opt->out) / spec.name).string();
      const FolderLock lock = FolderLock::acquire(o.out_dir, "--out");
      // A fresh results folder every time (all but the lock file, which this process holds).
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(o.out_dir, ec))
        if (e.path().filename() != FolderLock::kFileName) fs::remove_all(e.path(), ec);
      if (ec) throw InputError(o.out_dir, "--out", "cannot clear the folder: " + ec.message());
      o.epsilon = ctx.guarantee.epsilon;
      o.threads = opt->threads;
      o.force = true;
      o.progress = ProgressMode::Never;
      o.kernel = "scalar";  // evaluate_case: the reference loops, on every machine
      const RunReport rep = run_campaign(
          spec, {0, spec.sampling.cases}, [&ctx](const Case& c) { return evaluate_case(ctx, c); },
          o);
      if (rep.interrupted) {
        fmt::print("{}: interrupted\n", spec.name);
        exit_status = 130;
        return;  // no JUnit file: an interrupted regression has no verdict
      }
      const nlohmann::json current =
          regress::make_baseline(spec.name, ctx.guarantee, rep.summary.at("statistics"));
      write_json((fs::path(o.out_dir) / "baseline_now.json").string(), current);
      const std::string path = (fs::path(opt->baselines) / (spec.name + ".json")).string();
      std::vector<regress::Difference> diffs;
      std::string action;
      if (opt->update) {
        diffs = regress::run_failures(current);
        if (diffs.empty()) {
          // Show what the rewrite changes (for the commit), without failing on it.
          if (fs::exists(path)) {
            diffs = regress::compare_baseline(read_baseline(path), current, tol);
            updated += regress::format_differences(spec.name, diffs);
            diffs.clear();
          }
          write_json(path, current);
          action = "baseline written to " + path;
        } else {
          action = "baseline NOT written (the run fails its checks)";
        }
      } else if (!fs::exists(path)) {
        diffs = regress::run_failures(current);
        diffs.push_back(regress::failure("baseline", "-",
                                         "no " + path + ": run esv regress --update-baselines"));
      } else {
        diffs = regress::compare_baseline(read_baseline(path), current, tol);
      }
      const bool bad = regress::any_failure(diffs);
      failed = failed || bad;
      const auto changed = std::count_if(diffs.begin(), diffs.end(), [](const auto& d) {
        return d.verdict != regress::Verdict::Same;
      });
      fmt::print("{:<28} {:>6} cases {:>7.1f} s  {}  {}\n", spec.name,
                 rep.summary.at("statistics").at("cases").get<std::int64_t>(), rep.wall_seconds,
                 bad ? "FAIL" : "ok  ",
                 !action.empty() ? action
                 : changed == 0  ? std::string("identical to the baseline")
                                 : fmt::format("{} figure(s) differ", changed));
      tables += regress::format_differences(spec.name, diffs);
      JunitSuite suite;
      suite.name = spec.name;
      suite.seconds = rep.wall_seconds;
      suite.cases = junit_run_checks(rep.summary.at("statistics"));
      if (!opt->update)
        for (JunitCase& c : junit_baseline_checks(spec.name, diffs))
          suite.cases.push_back(std::move(c));
      suites.push_back(std::move(suite));
      if (!regress::run_failures(current).empty())
        fmt::print("  counterexamples: {}/counterexamples/\n", o.out_dir);
    }
    if (!tables.empty())
      fmt::print(
          "\nDifferences (analytic figures: {:g} relative; conservatism statistics: {:g} "
          "relative; counts: exact)\n{}",
          tol.analytic_rel, tol.statistic_rel, tables);
    if (!updated.empty())
      fmt::print(
          "\nFigures the rewritten baselines change (FAIL: what a plain run would have failed on; "
          "review before committing)\n{}",
          updated);
    fmt::print("esv regress: {} ({} campaigns, {:.1f} s)\n", failed ? "FAIL" : "ok",
               contexts.size(),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (!opt->junit.empty()) write_junit(opt->junit, "--junit", "esv regress", suites);
    exit_status = failed ? 1 : 0;
  });
}

}  // namespace esv::cli
