// `esv run FILE [--cases A:B] [--threads N] [--out DIR] [--force | --resume] [--progress M]`:
// the Monte Carlo campaign: sample cases inside the assumed bounds, simulate each, check it
// against the guarantee, stream the results to DIR (default results/<name>), summarise.
// Exit status: 0 every checked case passed, 1 a violation or divergence, 2 bad input, 130 SIGINT.
#include <fmt/core.h>

#include <charconv>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "core/input_error.h"
#include "io/campaign_file.h"
#include "mc/evaluate_case.h"
#include "mc/runner.h"

namespace esv::cli {

namespace {

struct RunCommandOptions {
  std::string file;
  std::string cases;  // "A:B"
  std::string out;
  int threads = 0;
  bool force = false;
  bool resume = false;
  std::string progress = "auto";
};

std::int64_t parse_index(const std::string& text, const std::string& whole) {
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || v < 0)
    throw InputError("", "--cases", fmt::format("expected A:B with integers 0 <= A < B, got \"{}\"", whole));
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
    throw InputError("", "--cases",
                     fmt::format("range {} is empty or outside [0, {}) (sampling.cases)", text, cases));
  return r;
}

std::int64_t count(const nlohmann::json& summary, const char* key) {
  const auto& c = summary.at("statistics").at("counts");
  return c.contains(key) ? c.at(key).get<std::int64_t>() : 0;
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_status) {
  auto opt = std::make_shared<RunCommandOptions>();
  auto* cmd = app.add_subcommand("run", "Monte Carlo campaign: sample, simulate, check, summarise");
  cmd->add_option("file", opt->file, "campaign file (TOML)")->required();
  cmd->add_option("--cases", opt->cases, "case range A:B (default: all of sampling.cases)");
  cmd->add_option("--out", opt->out, "results folder (default: output.dir or results/<name>)");
  cmd->add_option("--threads", opt->threads, "worker threads (default: all cores)")
      ->check(CLI::Range(0, 1024));
  auto* force = cmd->add_flag("--force", opt->force, "replace the results already in the folder");
  cmd->add_flag("--resume", opt->resume, "continue the cases.csv already in the folder")
      ->excludes(force);
  cmd->add_option("--progress", opt->progress, "progress line on stderr: auto (terminal only), "
                  "always, never")
      ->check(CLI::IsMember({"auto", "always", "never"}));
  cmd->callback([opt, &exit_status] {
    const CampaignSpec spec = load_campaign(opt->file);
    if (spec.sampling.cases <= 0)
      throw InputError(opt->file, "sampling.cases", "must be > 0 to run a campaign");
    const CampaignContext ctx = prepare_campaign(spec);  // all input errors before any case
    RunOptions o;
    o.out_dir = !opt->out.empty() ? opt->out
                : !spec.output.dir.empty() ? spec.output.dir
                                           : "results/" + spec.name;
    o.epsilon = ctx.guarantee.epsilon;
    o.threads = opt->threads;
    o.resume = opt->resume;
    o.force = opt->force;
    o.progress = opt->progress == "always"  ? ProgressMode::Always
                 : opt->progress == "never" ? ProgressMode::Never
                                            : ProgressMode::Auto;
    const CaseRange range = parse_range(opt->cases, spec.sampling.cases);
    const RunReport rep = run_campaign(
        spec, range, [&ctx](const Case& c) { return evaluate_case(ctx, c); }, o);
    const auto& s = rep.summary;
    const std::int64_t bad = count(s, "violation") + count(s, "diverged");
    fmt::print("{}: {} cases ({} run now, {} resumed) in {:.1f} s: {} pass, {} violation, "
               "{} diverged, {} inconclusive, {} outside assumptions\n",
               spec.name, range.end - range.begin, rep.evaluated, rep.resumed, rep.wall_seconds,
               count(s, "pass"), count(s, "violation"), count(s, "diverged"),
               count(s, "inconclusive"), count(s, "outside-assumptions"));
    fmt::print("results: {}/summary.json, {}/cases.csv\n", o.out_dir, o.out_dir);
    if (rep.interrupted) {
      fmt::print("interrupted: run again with --resume to complete the range\n");
      exit_status = 130;
    } else {
      exit_status = bad > 0 ? 1 : 0;
    }
  });
}

}  // namespace esv::cli
