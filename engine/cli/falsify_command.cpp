// `esv falsify FILE [--budget N] [--objective NAME|all] [--seed S] [--seeds R] [--restarts R]
// [--out DIR]
// [--threads N] [--horizon T]`: the worst-case search over the set the theorem quantifies over
// (engine/search/), beside random sampling with the same budget and the campaign's nominal case.
// Writes DIR (default results/<name>-falsify): falsify.json, trace.csv, campaign.toml (a copy of
// FILE, for `esv report DIR`), seeds.csv (per seed of --seeds: best values and simulations to the
// first falsification), and each best case as a
// counterexample file (best_<objective>_search.json, best_<objective>_random.json, paper.json)
// that `esv simulate FILE --replay F [--horizon T]` reruns with identical figures.
// Exit status: 0 done, 2 bad input (one line), 130 SIGINT (the best so far is written first).
#include <fmt/core.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "cli/commands.h"
#include "cli/path_option.h"
#include "core/input_error.h"
#include "io/campaign_file.h"
#include "io/json_number.h"
#include "mc/counterexample.h"
#include "mc/evaluate_case.h"
#include "mc/work_limits.h"
#include "results/folder_lock.h"
#include "search/falsification_rate.h"
#include "search/falsify.h"
#include "search/tightness.h"

namespace esv::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::atomic<bool> g_stop{false};
extern "C" void on_falsify_sigint(int) { g_stop.store(true); }

struct FalsifyCommandOptions {
  std::string file, objective = "all", out, family;
  std::int64_t budget = 2000;
  std::uint64_t seed = 1;
  int restarts = 3;
  int seeds = 1;
  int threads = 0;
  std::optional<double> horizon;
  bool allow_large = false;
};

std::string save_case(const fs::path& dir, const std::string& name, const CampaignSpec& spec,
                      double epsilon, const Evaluation& e) {
  const std::string written = write_counterexample(dir.string(), spec, epsilon, e.result);
  const fs::path to = dir / (name + ".json");
  fs::rename(written, to);
  return to.filename().string();
}

// Per seed, objective and method: the best value and the simulations to the first falsification
// and to the first violating or diverging case (-1: none).
void write_seeds_csv(const fs::path& path, const std::vector<FalsifyOutcome>& runs,
                     const std::vector<std::uint64_t>& seeds) {
  std::ofstream out(path, std::ios::trunc);
  out << "seed,objective,method,simulations,best,first_falsified,first_violation\n";
  for (std::size_t k = 0; k < runs.size(); ++k)
    for (const ObjectiveOutcome& oo : runs[k].objectives)
      for (const auto* m : {&oo.search, &oo.random})
        if (m->simulations > 0)
          out << seeds[k] << ',' << to_string(oo.objective) << ','
              << (m == &oo.search ? "search" : "random") << ',' << m->simulations << ','
              << fmt::format("{:.17g}", m->best_value) << ',' << m->first_falsified << ','
              << m->first_violation << '\n';
  if (!out) throw InputError(path.string(), "--out", "cannot write");
}

void write_outputs(const fs::path& dir, const CampaignContext& ctx, const FalsifyCommandOptions& o,
                   const std::vector<FalsifyOutcome>& runs,
                   const std::vector<std::uint64_t>& seeds) {
  const double eps = ctx.guarantee.epsilon;
  const FalsifyOutcome& r = runs.front();  // the cases and traces are the first seed's
  json j = falsify_json(ctx, r);
  j["falsification"] = falsification_rates_json(falsification_rates(runs), seeds);
  j["budget"] = o.budget;
  j["seed"] = o.seed;
  j["restarts"] = o.restarts;
  j["seeds"] = o.seeds;
  j["interrupted"] = runs.back().interrupted || static_cast<int>(runs.size()) < o.seeds;
  j["campaign_file"] = o.file;
  j["paper"]["counterexample"] = save_case(dir, "paper", ctx.spec, eps, r.paper);
  j["paper_centred"]["counterexample"] =
      save_case(dir, "paper_centred", ctx.spec, eps, r.paper_centred);
  for (std::size_t k = 0; k < r.objectives.size(); ++k) {
    const ObjectiveOutcome& oo = r.objectives[k];
    const std::string name = to_string(oo.objective);
    json& jo = j["objectives"][k];
    if (oo.search.found)
      jo["search"]["counterexample"] =
          save_case(dir, "best_" + name + "_search", ctx.spec, eps, oo.search.best);
    if (oo.random.found)
      jo["random"]["counterexample"] =
          save_case(dir, "best_" + name + "_random", ctx.spec, eps, oo.random.best);
  }
  const fs::path tmp = dir / "falsify.json.tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << j.dump(2) << '\n';
    if (!out) throw InputError(tmp.string(), "--out", "cannot write");
  }
  fs::rename(tmp, dir / "falsify.json");
  std::ofstream trace(dir / "trace.csv", std::ios::trunc);
  trace << "objective,method,simulations,best\n";
  for (const ObjectiveOutcome& oo : r.objectives)
    for (const auto* m : {&oo.search, &oo.random})
      for (const TracePoint& p : m->trace)
        trace << to_string(oo.objective) << ',' << (m == &oo.search ? "search" : "random") << ','
              << p.simulations << ',' << fmt::format("{:.17g}", p.best) << '\n';
  if (!trace) throw InputError((dir / "trace.csv").string(), "--out", "cannot write");
  write_seeds_csv(dir / "seeds.csv", runs, seeds);
}

void run_falsify(const FalsifyCommandOptions& o, int& exit_status) {
  FalsifyOptions fo;
  if (o.objective != "all") {
    const auto obj = parse_objective(o.objective);
    if (!obj)
      throw InputError(
          "<command line>", "--objective",
          "unknown objective '" + o.objective + "' (asymptotic, tail, envelope, decay or all)");
    fo.objectives = {*obj};
  }
  if (!o.family.empty()) {
    bool known = false;
    for (DelayFamily f :
         {DelayFamily::None, DelayFamily::MultiSine, DelayFamily::BangBang, DelayFamily::Switching})
      if (o.family == to_string(f)) {
        fo.families = {f};
        known = true;
      }
    if (!known)
      throw InputError("<command line>", "--family",
                       "unknown family '" + o.family +
                           "' (multisine, bangbang, switching; none for the sampled loop)");
  }
  if (o.budget < 1)
    throw InputError("<command line>", "--budget", "must be >= 1, got " + std::to_string(o.budget));
  if (o.restarts < 1 || o.restarts > 1000)
    throw InputError("<command line>", "--restarts", "must be in [1, 1000]");
  if (o.seeds < 1 || o.seeds > 10000)
    throw InputError("<command line>", "--seeds", "must be in [1, 10000]");
  if (o.threads < 0 || o.threads > 1024)
    throw InputError("<command line>", "--threads", "must be in [0, 1024]");
  CampaignSpec spec = load_campaign(o.file);
  if (o.horizon) {
    if (!(*o.horizon > 0)) throw InputError("<command line>", "--horizon", "must be > 0 s");
    spec.simulation.horizon = *o.horizon;
  }
  const CampaignContext ctx = prepare_campaign(spec);  // InputError when infeasible
  fo.budget = o.budget;
  fo.seed = o.seed;
  fo.restarts = o.restarts;
  fo.threads = o.threads > 0 ? o.threads
                             : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // Every simulation of the search, the random sample and the paper's case, before any starts.
  const std::int64_t simulations =
      o.seeds * (2 + o.budget * (1 + static_cast<std::int64_t>(fo.objectives.size())));
  enforce_run_limits(spec, ctx.loop, simulations, o.allow_large);
  const fs::path dir =
      !o.out.empty() ? fs::path(o.out) : fs::path("results") / (spec.name + "-falsify");
  // One writer per folder (results/folder_lock.h), for the whole search.
  const FolderLock lock = FolderLock::acquire(dir.string(), o.out.empty() ? "name" : "--out");

  g_stop.store(false);
  struct sigaction sa {
  }, previous{};
  sa.sa_handler = on_falsify_sigint;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &previous);
  fo.stop = &g_stop;
  const bool terminal = isatty(STDERR_FILENO);
  const auto t0 = std::chrono::steady_clock::now();
  // R seeds: R independent searches (and random samples), for the falsification rate. The
  // folder's cases and traces are the first seed's; a SIGINT keeps the seeds finished so far and
  // the interrupted one's best.
  std::vector<FalsifyOutcome> runs;
  std::vector<std::uint64_t> seeds;
  for (int k = 0; k < o.seeds && !g_stop.load(); ++k) {
    fo.seed = o.seed + static_cast<std::uint64_t>(k);
    if (terminal)
      fo.progress = [t0, k, &o](std::int64_t done, std::int64_t planned) {
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        fmt::print(stderr, "\rfalsify: seed {}/{}: {}/{} simulations, {:.0f} s   ", k + 1, o.seeds,
                   done, planned, s);
      };
    runs.push_back(falsify(ctx, fo));
    seeds.push_back(fo.seed);
    if (runs.back().interrupted) break;
  }
  sigaction(SIGINT, &previous, nullptr);
  if (terminal) fmt::print(stderr, "\n");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const FalsifyOutcome& r = runs.front();
  const bool interrupted = runs.back().interrupted || static_cast<int>(runs.size()) < o.seeds;
  write_outputs(dir, ctx, o, runs, seeds);
  // The exact campaign beside the results, for `esv report DIR` and replays.
  std::error_code ec;
  fs::copy_file(o.file, dir / "campaign.toml", fs::copy_options::overwrite_existing, ec);
  std::int64_t total = 0;
  for (const FalsifyOutcome& x : runs) total += x.simulations;
  fmt::print("{}: {} simulations ({} seed{}) in {:.1f} s on {} threads{}; results in {}\n",
             spec.name, total, runs.size(), runs.size() == 1 ? "" : "s", wall, fo.threads,
             interrupted ? " (interrupted)" : "", dir.string());
  for (const std::string& line : falsify_summary_lines(r)) fmt::print("{}\n", line);
  if (runs.size() > 1)
    for (const std::string& line : falsification_rate_lines(falsification_rates(runs)))
      fmt::print("{}\n", line);
  exit_status = interrupted ? 130 : 0;
}

}  // namespace

void add_falsify_command(CLI::App& app, int& exit_status) {
  auto o = std::make_shared<FalsifyCommandOptions>();
  auto* cmd = app.add_subcommand(
      "falsify", "worst-case search over the assumed set: how tight is the theorem?");
  cmd->add_option("file", o->file, "campaign file (TOML)")->required();
  cmd->add_option("--budget", o->budget, "simulations per method and objective (default 2000)");
  cmd->add_option("--objective", o->objective,
                  "asymptotic, tail, envelope, decay or all (default all)");
  cmd->add_option("--family", o->family,
                  "search and sample one Delta D family only: multisine, bangbang, switching "
                  "(none: the sampled loop's only one); default all");
  cmd->add_option("--seed", o->seed, "seed of the search and of the random sample (default 1)");
  cmd->add_option("--seeds", o->seeds,
                  "independent searches with seeds S, S+1, ..., S+R-1: the falsification rate "
                  "and simulations to the first falsification over them (default 1)");
  cmd->add_option("--restarts", o->restarts,
                  "CMA-ES restarts per objective, cycling the Delta D families (default 3)");
  cmd->add_option("--out", o->out, "results folder (default results/<name>-falsify)")
      ->check(results_path_check());
  cmd->add_flag("--allow-large", o->allow_large, "lift the work limits (README \"Limits\")");
  cmd->add_option("--threads", o->threads, "worker threads (default: all cores)");
  cmd->add_option("--horizon", o->horizon,
                  "simulated time T_end (s) instead of the file's (replay with the same)");
  cmd->callback([o, &exit_status] { run_falsify(*o, exit_status); });
}

}  // namespace esv::cli
