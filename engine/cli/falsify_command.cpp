// `esv falsify FILE [--budget N] [--objective NAME|all] [--seed S] [--seeds R] [--restarts R]
// [--out DIR]
// [--threads N] [--horizon T] [--kernel K]`: the worst-case search over the set the theorem
// quantifies over (engine/search/), beside random sampling with the same budget and the campaign's
// nominal case.
// Writes DIR (default results/<name>-falsify): falsify.json, trace.csv, campaign.toml (a copy of
// FILE, for `esv report DIR`), seeds.csv (per seed of --seeds: best values and simulations to the
// first falsification), and each best case as a
// counterexample file (best_<objective>_search.json, best_<objective>_random.json, paper.json)
// that `esv simulate FILE --replay F [--horizon T]` reruns with identical figures.
// Exit status: 0 done, 2 bad input (one line), 130 SIGINT (the best so far is written first).
#include <fmt/core.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "cli/commands.h"
#include "cli/path_option.h"
#include "control/sigint_guard.h"
#include "core/input_error.h"
#include "io/campaign_file.h"
#include "judge/evaluate_case.h"
#include "judge/map_case.h"
#include "mc/work_limits.h"
#include "results/atomic_file.h"
#include "results/counterexample.h"
#include "results/folder_lock.h"
#include "results/json_number.h"
#include "results/results_folder.h"
#include "search/bilevel_search.h"
#include "search/candidate_batches.h"
#include "search/evaluation_journal.h"
#include "search/falsification_rate.h"
#include "search/falsify.h"
#include "search/falsify_outputs.h"
#include "search/outside.h"
#include "search/tightness.h"
#include "search/worst_delay_report.h"
#include "sim/batched_kernel.h"

namespace esv::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct FalsifyCommandOptions {
  std::string file, objective = "all", out, family, outside;
  int outside_steps = 6, bisections = 3;
  std::string allocation = "split";
  std::string inner =
      "kernel";  // the asymptotic objective's inner worst ΔD: kernel, families, both
  bool budget_given = false;
  std::int64_t budget = 2000;
  std::uint64_t seed = 1;
  int restarts = 3;
  int seeds = 1;
  int threads = 0;
  std::optional<double> horizon;
  bool allow_large = false;
  bool force = false;
  bool resume = false;  // continue DIR/evaluations.jsonl (search/evaluation_journal.h)
  // As `esv run --kernel` (sim/batched_kernel.h choose_kernel).
  std::string kernel = "auto";
};

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The results folder, claimed under its lock before any simulation (results/results_folder.h):
// another command's or campaign's results, or this command's own, need --force (this search's
// own: also --resume); a folder that cannot be written is refused now rather than after the
// search.
void claim_folder(const fs::path& dir, const std::string& key, ResultsKind kind,
                  const FalsifyCommandOptions& o) {
  if (o.resume && kind == ResultsKind::Outside)
    throw InputError("<command line>", "--resume", "applies to the search, not to --outside");
  claim_results_folder({dir.string(), key, kind, file_text(o.file), o.force, !o.resume});
  if (!o.force) return;
  // The best cases of objectives this run may not search again.
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("best_", 0) == 0 && e.path().extension() == ".json") fs::remove(e.path(), ec);
  }
}

std::string factor_text(double s) { return std::isnan(s) ? "-" : fmt::format("x{:.4g}", s); }

// `esv falsify FILE --outside rho=2,...`: the search beyond the assumptions (search/outside.h).
void run_outside(const FalsifyCommandOptions& o, const CampaignSpec& spec, const LoopSpec& loop,
                 int threads, int& exit_status) {
  const std::vector<OutsideFactor> bounds = parse_outside(o.outside, spec);
  if (o.outside_steps < 2 || o.outside_steps > 100)
    throw InputError("<command line>", "--outside-steps", "must be in [2, 100]");
  if (o.bisections < 0 || o.bisections > 30)
    throw InputError("<command line>", "--bisections", "must be in [0, 30]");
  OutsideOptions oo;
  oo.budget = o.budget_given ? o.budget : 200;
  oo.steps = o.outside_steps;
  oo.bisections = o.bisections;
  oo.restarts = std::min(o.restarts, 2);
  oo.seed = o.seed;
  oo.threads = threads;
  // Every simulation, before any starts: each factor searched costs at most the budget. In
  // double: a product of user numbers that an integer could wrap below the limit.
  const double simulations = static_cast<double>(bounds.size()) * (o.outside_steps + o.bisections) *
                             static_cast<double>(oo.budget);
  enforce_search_limits(spec, loop, simulations,
                        {"--budget",
                         fmt::format("{} bounds x ({} steps + {} bisections) x {} simulations",
                                     bounds.size(), o.outside_steps, o.bisections, oo.budget),
                         "a smaller --budget, fewer --outside bounds, --outside-steps or "
                         "--bisections"},
                        o.allow_large);
  const fs::path dir =
      !o.out.empty() ? fs::path(o.out) : fs::path("results") / (spec.name + "-outside");
  const std::string key = o.out.empty() ? "name" : "--out";
  const FolderLock lock = FolderLock::acquire(dir.string(), key);
  claim_folder(dir, key, ResultsKind::Outside, o);
  // SIGINT: the chunk in flight finishes and the best so far is written (chunks are short: a
  // second SIGINT needs no harder stop).
  std::optional<SigintGuard> sigint(std::in_place, SigintGuard::Second::Ignored);
  oo.stop = &SigintGuard::flag();
  if (isatty(STDERR_FILENO))
    oo.progress = [](const std::string& line) { fmt::print(stderr, "\r{:<70}", line); };
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<OutsideSweep> sweeps = search_outside(spec, bounds, oo);
  sigint.reset();
  if (oo.progress) fmt::print(stderr, "\n");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_outside_outputs(dir, spec, {o.file, oo.budget, o.outside_steps, o.bisections, o.seed},
                        sweeps);
  bool interrupted = false;
  std::int64_t total = 0;
  for (const OutsideSweep& sw : sweeps) {
    interrupted = interrupted || sw.interrupted;
    for (const OutsideStep& st : sw.steps) total += st.simulations;
  }
  std::error_code ec;
  fs::copy_file(o.file, dir / "campaign.toml", fs::copy_options::overwrite_existing, ec);
  fmt::print(
      "{}: beyond the assumptions, {} simulations in {:.1f} s on {} threads{}; results in "
      "{}\n",
      spec.name, total, wall, threads, interrupted ? " (interrupted)" : "", dir.string());
  for (const OutsideSweep& sw : sweeps) {
    const std::string cert =
        std::isnan(sw.stops_certifying)
            ? fmt::format("certifies the whole range (to x{:.4g})", sw.bound.factor)
            : fmt::format("certifies up to {} ({}: {})", factor_text(sw.certified_up_to),
                          factor_text(sw.stops_certifying), sw.stop_reason);
    std::string loop_text;
    if (std::isnan(sw.breaks_at)) {
      loop_text = fmt::format("no break found up to {} ({} simulations per factor)",
                              factor_text(sw.holds_to), oo.budget);
    } else {
      const OutsideStep* first = nullptr;
      for (const OutsideStep& st : sw.steps)
        if (st.broke && st.scale == sw.breaks_at) first = &st;
      loop_text =
          fmt::format("the real loop first broke at {} ({}, after {} simulations)",
                      factor_text(sw.breaks_at), first ? first->worst_break : std::string("-"),
                      first ? first->first_break : -1) +
          (std::isnan(sw.holds_to) ? std::string()
                                   : fmt::format("; none found at {}", factor_text(sw.holds_to)));
    }
    fmt::print("{} x[1, {:.4g}]: the theorem {}; {}\n", sw.bound.name, sw.bound.factor, cert,
               loop_text);
  }
  exit_status = interrupted ? 130 : 0;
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
  try {
    fo.kernel = choose_kernel(o.kernel);
  } catch (const std::invalid_argument& e) {
    throw InputError(o.kernel == "auto" ? "ESV_KERNEL" : "<command line>", "--kernel", e.what());
  }
  CampaignSpec spec = load_campaign(o.file);
  if (o.horizon) {
    if (!(*o.horizon > 0)) throw InputError("<command line>", "--horizon", "must be > 0 s");
    spec.simulation.horizon = *o.horizon;
  }
  const CampaignContext ctx = prepare_campaign(spec);  // InputError when infeasible
  if (!o.outside.empty()) {
    run_outside(o, spec, ctx.loop,
                o.threads > 0 ? o.threads
                              : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())),
                exit_status);
    return;
  }
  fo.budget = o.budget;
  // The sampled-data loop has no ΔD: its asymptotic objective keeps the plain search.
  const bool continuous = ctx.loop.kind == LoopKind::ContinuousSine;
  if (o.inner == "kernel" && continuous) fo.unsearched = {Objective::Asymptotic};
  fo.seed = o.seed;
  fo.restarts = o.restarts;
  fo.pooled = o.allocation == "pooled";
  fo.threads = o.threads > 0 ? o.threads
                             : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // Every simulation of the search, the random sample and the paper's cases, before any starts.
  // In double: a product of user numbers that an integer could wrap below the limit.
  const double objectives = static_cast<double>(fo.objectives.size());
  // The bilevel search (--inner both or kernel): its budget and the final bracket's runs (the
  // response's 65, 48 polish runs and 2ρ / dt/2 runs per coordinate; dt/2 counts twice).
  const bool bilevel = o.inner != "families" && ctx.loop.kind == LoopKind::ContinuousSine &&
                       (o.objective == "all" || o.objective == "asymptotic");
  const double simulations =
      o.seeds * (2.0 + static_cast<double>(o.budget) * (1.0 + objectives)) +
      (bilevel ? static_cast<double>(o.budget) + 65.0 + 52.0 * ctx.guarantee.n : 0.0);
  enforce_search_limits(
      spec, ctx.loop, simulations,
      {"--budget",
       fmt::format("{} seed{} x (2 + {} x (1 + {} objective{}))", o.seeds, o.seeds == 1 ? "" : "s",
                   o.budget, fo.objectives.size(), fo.objectives.size() == 1 ? "" : "s"),
       "a smaller --budget, fewer --seeds, or one --objective"},
      o.allow_large);
  const fs::path dir =
      !o.out.empty() ? fs::path(o.out) : fs::path("results") / (spec.name + "-falsify");
  // One writer per folder (results/folder_lock.h), for the whole search.
  const std::string key = o.out.empty() ? "name" : "--out";
  const FolderLock lock = FolderLock::acquire(dir.string(), key);
  claim_folder(dir, key, ResultsKind::Falsify, o);
  // What makes the chunks: a journal of other options or another campaign is not resumed.
  const std::string identity = fmt::format(
      "campaign={} budget={} seed={} seeds={} objective={} family={} restarts={} allocation={} "
      "{}horizon={} kernel={}",
      spec.content_hash, o.budget, o.seed, o.seeds, o.objective, o.family, o.restarts, o.allocation,
      o.inner == "kernel" && continuous ? "inner=kernel " : "",
      o.horizon ? fmt::format("{:.17g}", *o.horizon) : "file", fo.kernel.name());
  EvaluationJournal journal((dir / "evaluations.jsonl").string(), identity, o.resume);
  fo.journal = &journal;

  std::optional<SigintGuard> sigint(std::in_place, SigintGuard::Second::Ignored);
  fo.stop = &SigintGuard::flag();
  const bool terminal = isatty(STDERR_FILENO);
  const auto t0 = std::chrono::steady_clock::now();
  // R seeds: R independent searches (and random samples), for the falsification rate. The
  // folder's cases and traces are the first seed's; a SIGINT keeps the seeds finished so far and
  // the interrupted one's best.
  std::vector<FalsifyOutcome> runs;
  std::vector<std::uint64_t> seeds;
  for (int k = 0; k < o.seeds && !fo.stop->load(); ++k) {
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
  // The asymptotic objective's computed worst ΔD (continuous loops: the sampled one has none).
  std::optional<BilevelOutcome> computed;
  const bool asymptotic = std::find(fo.objectives.begin(), fo.objectives.end(),
                                    Objective::Asymptotic) != fo.objectives.end();
  if (o.inner != "families" && asymptotic && ctx.loop.kind == LoopKind::ContinuousSine &&
      !fo.stop->load() && !runs.empty() && !runs.back().interrupted) {
    BilevelOptions bo;
    bo.budget = o.budget;
    bo.seed = o.seed;
    bo.threads = fo.threads;
    bo.kernel = fo.kernel;
    bo.stop = fo.stop;
    std::int64_t done = 0;
    if (terminal)
      bo.tick = [&done, t0](std::int64_t sims) {
        done += sims;
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        fmt::print(stderr, "\rfalsify: computed worst ΔD: {} simulations, {:.0f} s   ", done, s);
      };
    computed = bilevel_search(ctx, bo);
  }
  sigint.reset();
  if (terminal) fmt::print(stderr, "\n");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const FalsifyOutcome& r = runs.front();
  const bool interrupted = runs.back().interrupted || static_cast<int>(runs.size()) < o.seeds ||
                           (computed && computed->interrupted);
  write_falsify_outputs(
      dir, ctx, {o.file, o.budget, o.seed, o.restarts, o.seeds, fo.threads, fo.kernel.name()}, runs,
      seeds, computed);
  // The exact campaign beside the results, for `esv report DIR` and replays.
  std::error_code ec;
  fs::copy_file(o.file, dir / "campaign.toml", fs::copy_options::overwrite_existing, ec);
  std::int64_t total = computed ? computed->simulations : 0;
  for (const FalsifyOutcome& x : runs) total += x.simulations;
  fmt::print("{}: {} simulations ({} seed{}) in {:.1f} s on {} threads{}; results in {}\n",
             spec.name, total, runs.size(), runs.size() == 1 ? "" : "s", wall, fo.threads,
             interrupted ? " (interrupted)" : "", dir.string());
  if (journal.replayed() > 0)
    fmt::print("resumed: {} simulations taken from {}\n", journal.replayed(),
               (dir / "evaluations.jsonl").string());
  for (const std::string& line : falsify_summary_lines(r)) fmt::print("{}\n", line);
  if (computed)
    for (const std::string& line : worst_delay_lines(*computed)) fmt::print("{}\n", line);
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
  cmd->add_option("--budget", o->budget,
                  "simulations per method and objective (default 2000); with --outside, per "
                  "factor searched (default 200)")
      ->each([o](const std::string&) { o->budget_given = true; });
  cmd->add_option("--allocation", o->allocation,
                  "split: each restart spends its own share; pooled: every restart's design "
                  "first, then CMA-ES from the best design points (default split)")
      ->check(CLI::IsMember({"split", "pooled"}));
  cmd->add_option("--outside", o->outside,
                  "search beyond the assumptions instead: bounds inflated one at a time, e.g. "
                  "rho=2,kappa=1.5 (rho, kappa, Q_M, sigma0, theta): where the real loop first "
                  "breaks against where the theorem stops certifying");
  cmd->add_option("--outside-steps", o->outside_steps,
                  "--outside: factors on the grid from 1 to each factor (default 6)");
  cmd->add_option("--bisections", o->bisections,
                  "--outside: bisections between the last factor without a break and the first "
                  "with one (default 3)");
  cmd->add_option("--inner", o->inner,
                  "the asymptotic objective's worst Delta D: kernel (the bilevel search: CMA-ES "
                  "over the plant, the worst Delta D computed from the loop's linear response), "
                  "families (CMA-ES within the Delta D families), or both; default kernel")
      ->check(CLI::IsMember({"both", "families", "kernel"}));
  cmd->add_option("--objective", o->objective,
                  "asymptotic, tail, envelope, decay or all (default all)");
  cmd->add_option("--family", o->family,
                  "search and sample one Delta D family only: multisine, bangbang, switching "
                  "(none: the sampled loop's only one); default all");
  cmd->add_option("--seed", o->seed, "seed of the search and of the random sample (default 1)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--seeds", o->seeds,
                  "independent searches with seeds S, S+1, ..., S+R-1: the falsification rate "
                  "and simulations to the first falsification over them (default 1)");
  cmd->add_option("--restarts", o->restarts,
                  "CMA-ES restarts per objective, cycling the Delta D families (default 3)");
  cmd->add_option("--out", o->out, "results folder (default results/<name>-falsify)")
      ->check(results_path_check());
  cmd->add_flag("--allow-large", o->allow_large, "lift the work limits (README \"Limits\")");
  auto* force = cmd->add_flag("--force", o->force,
                              "replace the results already in the folder (this search's, another "
                              "campaign's or another command's)");
  cmd->add_flag("--resume", o->resume,
                "continue the search in the folder (after a kill or SIGINT): the simulations in "
                "its evaluations.jsonl are taken, the rest run; same options as the first run")
      ->excludes(force);
  cmd->add_option("--threads", o->threads, "worker threads (default: all cores)");
  cmd->add_option("--kernel", o->kernel,
                  "simulation kernel of the search, as esv run's: auto (ESV_KERNEL if set, else "
                  "the fastest for this CPU), scalar, batched (the widest SIMD lanes) or one "
                  "implementation (avx512, avx2, sse2, generic8); `esv kernels` lists them. Lanes "
                  "agree with scalar to rounding, not bitwise (docs/falsify.md); each is bitwise "
                  "reproducible for any thread count");
  cmd->add_option("--horizon", o->horizon,
                  "simulated time T_end (s) instead of the file's (replay with the same)");
  // An empty value would read as "not given" (all families, no --outside) or as 0.
  for (const char* name :
       {"--seed", "--horizon", "--family", "--outside", "--budget", "--objective", "--seeds",
        "--restarts", "--threads", "--out", "--kernel"})
    cmd->get_option(name)->check(non_empty());
  cmd->callback([o, &exit_status] { run_falsify(*o, exit_status); });
}

}  // namespace esv::cli
