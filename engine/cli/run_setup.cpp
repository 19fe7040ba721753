#include "cli/run_setup.h"

#include <fmt/core.h>
#include <unistd.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/input_error.h"
#include "core/safe_name.h"
#include "dist/result_parts.h"
#include "io/campaign_file.h"
#include "judge/batch_evaluate.h"
#include "mc/work_limits.h"
#include "results/cases_csv.h"
#include "results/junit_report.h"
#include "results/results_folder.h"
#include "sim/batched_kernel.h"

namespace esv::cli {

namespace {

std::int64_t parse_index(const std::string& text, const std::string& whole) {
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || v < 0)
    throw InputError("", "--cases",
                     fmt::format("expected A:B with integers 0 <= A < B, got \"{}\"", whole));
  return v;
}

CaseRange parse_range(const std::string& text, std::int64_t cases) {
  if (text.empty()) return {0, cases};
  const auto colon = text.find(':');
  if (colon == std::string::npos)
    throw InputError("", "--cases", fmt::format("expected A:B, got \"{}\"", text));
  const std::string a = text.substr(0, colon), b = text.substr(colon + 1);
  CaseRange r{a.empty() ? 0 : parse_index(a, text), b.empty() ? cases : parse_index(b, text)};
  if (r.begin >= r.end || r.end > cases)
    throw InputError(
        "", "--cases",
        fmt::format("range {} is empty or outside [0, {}) (sampling.cases)", text, cases));
  return r;
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::int64_t count(const nlohmann::json& summary, const char* key) {
  const auto& c = summary.at("statistics").at("counts");
  return c.contains(key) ? c.at(key).get<std::int64_t>() : 0;
}

}  // namespace

PreparedRun prepare_run(const RunCommandOptions& opt) {
  PreparedRun p;
  p.spec = load_campaign(opt.file);
  if (p.spec.sampling.cases <= 0)
    throw InputError(opt.file, "sampling.cases", "must be > 0 to run a campaign");
  p.ctx = prepare_campaign(p.spec);  // all input errors before any case
  RunOptions& o = p.options;
  o.out_dir = !opt.out.empty()             ? opt.out
              : !p.spec.output.dir.empty() ? p.spec.output.dir
                                           : "results/" + p.spec.name;
  o.epsilon = p.ctx.guarantee.epsilon;
  o.threads = opt.threads;
  o.resume = opt.resume;
  o.force = opt.force;
  o.progress = opt.progress == "always"  ? ProgressMode::Always
               : opt.progress == "never" ? ProgressMode::Never
                                         : ProgressMode::Auto;
  p.range = parse_range(opt.cases, p.spec.sampling.cases);
  enforce_run_limits(p.spec, p.ctx.loop, p.range.end - p.range.begin, opt.allow_large);
  try {
    p.kernel = choose_kernel(opt.kernel);
  } catch (const std::invalid_argument& e) {
    throw InputError(opt.kernel == "auto" ? "ESV_KERNEL" : "<command line>", "--kernel", e.what());
  }
  o.kernel = p.kernel.name();
  if (const auto& ch = p.ctx.step_choice) {  // steps_per_period = "auto": what it chose and why
    nlohmann::json trials = nlohmann::json::array();
    for (const StepTrial& t : ch->trials)
      trials.push_back({{"steps_per_period", t.steps_per_period},
                        {"dt", t.dt},
                        {"error", t.error},
                        {"margin", t.margin},
                        {"worst_case", t.worst_case},
                        {"pilot_cases", t.pilot_cases},
                        {"accepted", t.accepted}});
    o.numerics = {{"steps_per_period", ch->steps_per_period},
                  {"auto", true},
                  {"dt", ch->dt},
                  {"pilot_step_error", ch->error},
                  {"pilot_margin", ch->margin},
                  {"pilot_worst_case", ch->worst_case},
                  {"pilot_cases", ch->pilot_cases},
                  {"fraction", ch->fraction},
                  {"trials", trials}};
  }
  return p;
}

RunReport run_prepared(const PreparedRun& p, CaseRange range, const RunOptions& options) {
  const CampaignContext& ctx = p.ctx;
  if (const BatchedKernel* k = p.kernel.batched)
    return run_campaign_chunked(
        p.spec, range,
        [&ctx, k](std::span<const Case> cases) { return evaluate_batch(ctx, cases, k); }, options,
        kRunChunk,  // 16 ids, of one kernel class each: whole SIMD batches of any width
        [&ctx](const Case& c) { return batch_group(ctx, c); });
  return run_campaign(
      p.spec, range, [&ctx](const Case& c) { return evaluate_case(ctx, c); }, options);
}

void claim_run_folder(const RunCommandOptions& opt, const RunOptions& o, const std::string& key) {
  claim_results_folder({o.out_dir, key, ResultsKind::Run, read_text(opt.file), opt.force, false});
}

void snapshot_campaign(const CampaignSpec& spec, const std::string& file, const RunOptions& o) {
  namespace fs = std::filesystem;
  const fs::path dir(o.out_dir), copy = dir / "campaign.toml";
  const std::string text = read_text(file);
  if (fs::exists(dir / "cases.csv") && !o.resume && !o.force) return;  // run_campaign refuses
  // Rows of another campaign are refused before this folder's campaign.toml is touched (also
  // when it is gone: the rows carry their identity).
  if (o.resume) {
    const RowSetIdentity id = identity_of(spec);
    for (const std::string& part : result_parts(o.out_dir)) {
      const std::string csv = (fs::path(part) / "cases.csv").string();
      const CasesFile f = read_cases_csv(csv, campaign_dimension(spec));
      if (f.valid_bytes > 0) require_identity(f, id, csv, "--resume");
    }
  }
  if (o.resume && fs::exists(copy) && read_text(copy) != text)
    throw InputError(copy.string(), "--resume",
                     fmt::format("the results in {} come from a different campaign file than {}",
                                 o.out_dir, file));
  std::error_code ec;
  fs::create_directories(dir, ec);
  std::ofstream out(copy, std::ios::binary | std::ios::trunc);
  if (ec || !(out << text) || !out.flush())
    throw InputError(o.out_dir, "output.dir", "cannot write campaign.toml (is it writable?)");
}

void check_junit_path(const std::string& path, const std::string& key) {
  namespace fs = std::filesystem;
  if (path.empty()) return;
  if (const auto why = unsafe_path_reason(path)) throw InputError(path, key, *why);
  const fs::path parent =
      fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  std::error_code ec;
  if (!fs::is_directory(parent, ec))
    throw InputError(path, key, "its folder " + parent.string() + " does not exist");
  if (fs::is_directory(path, ec)) throw InputError(path, key, "is a folder, not a file");
  if (::access(parent.c_str(), W_OK) != 0)
    throw InputError(path, key, "its folder " + parent.string() + " cannot be written");
}

void write_run_junit(const std::string& path, const std::string& name,
                     const nlohmann::json& summary, double wall_seconds) {
  JunitSuite suite;
  suite.name = name;
  suite.seconds = wall_seconds;
  suite.cases = junit_run_checks(summary.at("statistics"));
  if (!summary.value("complete", false))
    suite.cases.push_back(junit_case("complete", JunitCase::Outcome::Skipped,
                                     "the folder does not hold every case of the range "
                                     "(interrupted, or --cases A:B): the checks cover the cases "
                                     "it holds"));
  write_junit(path, "--junit", "esv run", {suite});
}

int report_run(const std::string& name, CaseRange range, const nlohmann::json& summary,
               std::int64_t evaluated, std::int64_t resumed, double wall_seconds, bool interrupted,
               const std::string& out_dir) {
  const std::int64_t bad = count(summary, "violation") + count(summary, "diverged");
  const std::int64_t in_folder = summary.at("statistics").at("cases").get<std::int64_t>();
  const std::int64_t missing = (range.end - range.begin) - evaluated - resumed;
  // The counts are those of every row in the folder (summary.json's), which can hold more than
  // this range (an earlier --cases range, a merge): say which is which.
  fmt::print(
      "{}: cases [{}, {}): {} run now, {} resumed{} in {:.1f} s; the folder's {} cases: {} pass, "
      "{} violation, {} diverged, {} inconclusive, {} outside assumptions\n",
      name, range.begin, range.end, evaluated, resumed,
      missing > 0 ? fmt::format(", {} not run", missing) : std::string(), wall_seconds, in_folder,
      count(summary, "pass"), count(summary, "violation"), count(summary, "diverged"),
      count(summary, "inconclusive"), count(summary, "outside-assumptions"));
  if (summary.contains("run") && summary["run"].contains("kernel"))
    fmt::print("kernel: {}\n", summary["run"]["kernel"].get<std::string>());
  if (summary.contains("numerics") && summary["numerics"].value("auto", false)) {
    const nlohmann::json& m = summary["numerics"];
    const double err = m["pilot_step_error"].get<double>(), mar = m["pilot_margin"].get<double>();
    fmt::print(
        "steps_per_period: auto -> {} (dt {:.4g} s; step-halving error at most {:.2g}% of the "
        "margin on {} pilot cases, worst case {}: {:.3g} of {:.3g}; limit {:g}%)\n",
        m["steps_per_period"].get<int>(), m["dt"].get<double>(), 100 * err / mar,
        m["pilot_cases"].get<int>(), m["pilot_worst_case"].get<std::int64_t>(), err, mar,
        100 * m["fraction"].get<double>());
  }
  if (summary.at("statistics").contains("tightness")) {
    // worst found / guaranteed per bound and coordinate, over the folder's cases.
    const nlohmann::json& t = summary["statistics"]["tightness"];
    std::string line;
    const auto ratio = [](const nlohmann::json& b) {
      return b["ratio"].is_number() ? fmt::format("{:.3g}", b["ratio"].get<double>())
                                    : std::string("-");
    };
    for (const char* bound : {"asymptotic", "tail", "decay"}) {
      std::string per;
      for (const nlohmann::json& c : t["coordinates"])
        per += (per.empty() ? "" : ", ") + (c.contains(bound) ? ratio(c[bound]) : "-");
      line += fmt::format("{}{} [{}]", line.empty() ? "" : "; ", bound, per);
    }
    if (t.contains("envelope")) line += "; envelope " + ratio(t["envelope"]);
    fmt::print("tightness (worst case of this run / guaranteed; esv falsify searches): {}\n", line);
  }
  fmt::print("results: {}/summary.json, {}/cases.csv\n", out_dir, out_dir);
  if (interrupted) {
    fmt::print("interrupted: run again with --resume to complete the range\n");
    return 130;
  }
  return bad > 0 ? 1 : 0;
}

}  // namespace esv::cli
