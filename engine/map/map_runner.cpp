#include "map/map_runner.h"

#include <fmt/core.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <set>

#include "control/interruption.h"
#include "control/parallel_tasks.h"
#include "control/progress_listener.h"
#include "control/sigint_guard.h"
#include "control/test_hold.h"
#include "core/input_error.h"
#include "judge/evaluate_case.h"
#include "judge/tail_windows.h"
#include "map/map_csv.h"
#include "map/map_frontier.h"
#include "mc/work_limits.h"
#include "results/atomic_file.h"
#include "sample/sampler.h"
#include "search/falsify.h"
#include "sim/batched_simulate.h"

namespace esv::map {

namespace fs = std::filesystem;

namespace {

struct PointWork {
  CampaignSpec spec;
  MapRow row;
  std::vector<std::optional<MapCaseResult>> cases;
  std::atomic<std::int64_t> left{0};
};

// Step halving of a finished point: the case with the worst tail (the one that sets tail_max)
// rerun at dt/2 gives the numerical error of the point's tail figure and whether its outcome
// holds. Sampled-data loops are exact between samples (sim/loop_spec.h): nothing to halve.
void halve_worst_case(PointWork& w) {
  const LoopSpec& loop = *w.row.a.loop;
  if (loop.kind != LoopKind::ContinuousSine) return;
  std::int64_t worst = -1;
  for (std::size_t c = 0; c < w.cases.size(); ++c)
    if (w.cases[c] &&
        (worst < 0 || w.cases[c]->tail > w.cases[static_cast<std::size_t>(worst)]->tail))
      worst = static_cast<std::int64_t>(c);
  if (worst < 0) return;
  LoopSpec half = loop;
  half.dt = loop.dt / 2;  // dwell_step stays: both runs see the same ΔD(t)
  const MapCaseResult& coarse = *w.cases[static_cast<std::size_t>(worst)];
  const MapCaseResult fine =
      evaluate_map_case(w.spec, half, draw_case(w.spec, worst, w.row.a.epsilon));
  w.row.halving_case = worst;
  w.row.tail_dt2 = fine.tail;
  w.row.halving_error = std::abs(fine.tail - coarse.tail);
  w.row.halving_same = fine.outcome == coarse.outcome;
}

// The worst-case search at a finished, certified point (`--search`): CMA-ES on the tail and the
// asymptotic objectives (search/falsify.h), no random baseline, one thread (the map runs points
// in parallel), on the map's kernel, seeded by the point's seed. A first SIGINT stops it: the point
// is then not written (CaseAborted), so a resume redoes it whole and the row stays reproducible.
void search_point(PointWork& w, std::int64_t budget, const KernelChoice& kernel) {
  if (!w.row.a.certified) {
    w.row.search_note = "not certified: no bound to search against";
    return;
  }
  CampaignContext ctx;
  try {
    ctx = prepare_campaign_at_step(w.spec);
  } catch (const InputError& e) {
    w.row.search_note = e.what();
    return;
  }
  FalsifyOptions fo;
  fo.budget = budget;
  fo.objectives = {Objective::Tail, Objective::Asymptotic};
  fo.seed = w.spec.sampling.seed;
  fo.restarts = 2;
  fo.threads = 1;
  fo.kernel = kernel;
  fo.random_baseline = false;
  fo.stop = &SigintGuard::flag();
  const FalsifyOutcome r = falsify(ctx, fo);
  if (r.interrupted || SigintGuard::interrupted()) throw CaseAborted{};
  w.row.search_simulations = r.simulations;
  w.row.search_violation = 0;
  for (const auto& oo : r.objectives) {
    if (oo.objective == Objective::Tail) w.row.search_tail = oo.search.best_value;
    if (oo.objective == Objective::Asymptotic) w.row.search_asymptotic = oo.search.best_value;
    if (oo.search.first_violation >= 0) w.row.search_violation = 1;
  }
}

// Over the searched rows: how many, and the worst ratios found.
nlohmann::json search_summary(const MapCsvFile& back, std::int64_t budget) {
  double tail = NAN, asym = NAN;
  std::int64_t points = 0, violations = 0;
  for (const auto& r : back.rows) {
    if (!(r.number("search_simulations") > 0)) continue;
    ++points;
    violations += r.number("search_violation") == 1;
    const double t = r.number("search_tail_ratio"), a = r.number("search_asymptotic_ratio");
    if (std::isfinite(t) && !(t <= tail)) tail = t;
    if (std::isfinite(a) && !(a <= asym)) asym = a;
  }
  nlohmann::json j = {{"budget_per_objective", budget},
                      {"objectives", {"tail", "asymptotic"}},
                      {"points", points},
                      {"points_with_violation", violations}};
  j["worst_tail_ratio"] = std::isfinite(tail) ? nlohmann::json(tail) : nlohmann::json();
  j["worst_asymptotic_ratio"] = std::isfinite(asym) ? nlohmann::json(asym) : nlohmann::json();
  return j;
}

// Over the written rows: the largest step-halving error of tail_max, absolute and relative, and
// the points whose worst case changed its outcome at dt/2.
nlohmann::json halving_summary(const MapCsvFile& back) {
  double worst_abs = 0, worst_rel = 0;
  std::int64_t points = 0, flips = 0;
  nlohmann::json flipped = nlohmann::json::array();
  for (const auto& r : back.rows) {
    const double same = r.number("halving_outcome_same");
    if (std::isnan(same)) continue;
    ++points;
    if (same == 0) ++flips, flipped.push_back(r.point);
    const double e = r.number("halving_error"), t = r.number("tail_max");
    if (std::isfinite(e)) {
      worst_abs = std::max(worst_abs, e);
      if (t > 0 && std::isfinite(t)) worst_rel = std::max(worst_rel, e / t);
    }
  }
  return {
      {"method", "per point, the case with the worst tail rerun at dt/2: |tail(dt) - tail(dt/2)|"},
      {"points", points},
      {"max_abs_error", worst_abs},
      {"max_rel_error", worst_rel},
      {"outcome_changed", flips},
      {"outcome_changed_points", flipped}};
}

void write_json_atomically(const fs::path& path, const nlohmann::json& j) {
  write_file_atomically(path, j.dump(2) + "\n", "--out");
}

nlohmann::json design_json(const CampaignSpec& spec, const MapGrid& grid, const MapOptions& o) {
  nlohmann::json axes = nlohmann::json::array();
  for (const auto& a : grid.axes)
    axes.push_back({{"text", a.text},
                    {"key", a.key.path},
                    {"lo", a.lo},
                    {"hi", a.hi},
                    {"count", a.count},
                    {"spacing", a.log ? "log" : "linear"},
                    {"values", a.values}});
  return {{"campaign", spec.name},
          {"campaign_file", spec.source_file},
          {"theorem", to_string(spec.guarantee.theorem)},
          {"n", static_cast<int>(spec.algorithm.gains.size())},
          {"axes", axes},
          {"cases_per_point", o.cases},
          {"seed", spec.sampling.seed},
          {"horizon", spec.simulation.horizon},
          {"growth_tolerance", kGrowthTolerance},
          {"tail_windows", kTailWindows}};
}

}  // namespace

std::string map_identity(const CampaignSpec& spec, const MapGrid& grid, const MapOptions& o) {
  return fmt::format(
      "campaign={} id={} design=[{}] cases={} seed={} horizon={:.17g} search={} kernel={}",
      spec.name, o.campaign_identity.empty() ? "-" : o.campaign_identity, grid.identity(), o.cases,
      spec.sampling.seed, spec.simulation.horizon, o.search_budget, o.kernel.name());
}

MapReport run_map(const CampaignSpec& spec, const MapGrid& grid, const MapOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const int n = static_cast<int>(spec.algorithm.gains.size());
  if (o.cases < 1 || o.cases > 1000000)
    throw InputError("--cases", std::to_string(o.cases), "must be in [1, 1e6]");
  if (o.out_dir.empty()) throw InputError("--out", "", "no map folder given");
  if (o.resume && o.force) throw InputError("--resume", "", "cannot be combined with --force");
  const fs::path dir(o.out_dir), csv = dir / "map.csv";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir.string(), "--out", "cannot create: " + ec.message());
  const std::string identity = map_identity(spec, grid, o);

  std::set<std::int64_t> done;
  std::optional<MapCsvWriter> writer;
  const bool exists = fs::exists(csv);
  if (exists && !o.resume && !o.force)
    throw InputError(csv.string(), "--out",
                     "a map already exists; use --resume to continue or --force to replace");
  std::optional<std::uintmax_t> resume_bytes;  // map.csv is opened only once the work is accepted
  if (exists && o.resume) {
    const MapCsvFile f = read_map_csv(csv.string(), n);
    if (f.identity != identity)
      throw InputError(csv.string(), "--resume",
                       "was written for another map (" + f.identity + "), not " + identity);
    for (const auto& r : f.rows) done.insert(r.point);
    resume_bytes = f.valid_bytes;
  }

  // Analytic part of every point still to do (cheap next to the simulations), in point order.
  std::vector<std::unique_ptr<PointWork>> work;
  for (std::int64_t p = 0; p < grid.size(); ++p) {
    if (done.count(p)) continue;
    if (o.only_points && !std::binary_search(o.only_points->begin(), o.only_points->end(), p))
      continue;  // another rank's point (MPI)
    auto w = std::make_unique<PointWork>();
    w->spec = grid.point_spec(spec, p);
    w->spec.sampling.cases = o.cases;
    w->spec.sampling.seed = point_seed(spec.sampling.seed, p);
    w->row.point = p;
    w->row.ix = static_cast<int>(p % grid.nx());
    w->row.iy = static_cast<int>(p / grid.nx());
    w->row.x = grid.x(p);
    w->row.y = grid.y(p);
    work.push_back(std::move(w));
  }
  const auto points = static_cast<std::int64_t>(work.size());
  const int threads = o.threads > 0 ? o.threads : omp_get_max_threads();
  std::mutex io;
  std::exception_ptr failure;
  std::atomic<bool> stop{false};
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t k = 0; k < points; ++k) {
    try {
      PointWork& w = *work[static_cast<std::size_t>(k)];
      w.row.a = analyse_point(w.spec);
      const std::int64_t m = w.row.a.loop ? o.cases : 0;
      w.cases.assign(static_cast<std::size_t>(m), std::nullopt);
      w.left.store(m);
    } catch (...) {
      const std::lock_guard lock(io);
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);

  // Refuse oversized work (README "Limits") before any case runs or map.csv is touched.
  {
    std::vector<const LoopSpec*> loops;
    std::vector<std::string> at;
    for (const auto& w : work) {
      if (!w->row.a.loop) continue;
      loops.push_back(&*w->row.a.loop);
      std::string label =
          fmt::format("point {} ({} = {:.6g}", w->row.point, grid.axes[0].key.path, w->row.x);
      if (grid.axes.size() > 1)
        label += fmt::format(", {} = {:.6g}", grid.axes[1].key.path, w->row.y);
      at.push_back(label + ")");
    }
    enforce_map_limits(spec.source_file, loops, at, o.cases,
                       o.search_budget > 0 ? 2 * o.search_budget + 2 : 0, o.allow_large,
                       &spec.simulation.delay);
  }
  if (resume_bytes)
    writer.emplace(MapCsvWriter::open_resume(csv.string(), *resume_bytes));
  else
    writer.emplace(MapCsvWriter::open_new(csv.string(), identity, n));

  // Tasks: a point's cases inside the assumptions, one per task on the scalar path, or batches of
  // one kernel class (sim/batched_simulate.h) in id order for the SIMD lanes, so that a case's
  // bits do not depend on the thread count; the dynamic schedule spreads slow points (small ε).
  struct Task {
    std::int64_t k;
    std::vector<std::int64_t> ids;
  };
  std::vector<Task> tasks;
  std::int64_t finished_points = 0;
  const BatchedKernel* lanes = o.kernel.batched;
  for (std::int64_t k = 0; k < points; ++k) {
    PointWork& w = *work[static_cast<std::size_t>(k)];
    std::vector<std::vector<std::int64_t>> by_class(kBatchedKernelClasses);
    std::int64_t inside = 0;
    for (std::int64_t c = 0; c < static_cast<std::int64_t>(w.cases.size()); ++c) {
      const Case drawn = draw_case(w.spec, c, w.row.a.epsilon);
      if (assumption_violation(w.spec, drawn)) continue;  // stays nullopt: outside the set
      ++inside;
      if (lanes && w.row.a.loop->n <= kMaxBatchedDimension)
        by_class[static_cast<std::size_t>(batched_kernel_class(*w.row.a.loop, drawn))].push_back(c);
      else
        tasks.push_back({k, {c}});
    }
    const auto chunk = static_cast<std::size_t>(lanes ? 2 * lanes->lanes : 1);
    for (const auto& ids : by_class)
      for (std::size_t b = 0; b < ids.size(); b += chunk)
        tasks.push_back(
            {k, std::vector<std::int64_t>(
                    ids.begin() + static_cast<std::ptrdiff_t>(b),
                    ids.begin() + static_cast<std::ptrdiff_t>(std::min(ids.size(), b + chunk)))});
    w.left.store(inside);
    if (inside == 0) {  // nothing to simulate: the row is complete now
      fold_cases(w.row, w.cases);
      writer->write_line(format_row(w.row, n));
      ++finished_points;
      w.cases.clear();
    }
  }
  const bool show =
      o.progress == Progress::Always || (o.progress == Progress::Auto && isatty(STDERR_FILENO));
  const auto task_count = static_cast<std::int64_t>(tasks.size());
  std::int64_t total_tasks = 0, finished_tasks = 0;  // in cases
  for (const Task& t : tasks) total_tasks += static_cast<std::int64_t>(t.ids.size());
  ProgressLine progress(show);
  const SigintGuard sigint;  // first SIGINT: no new cases; second: in-flight cases stop too
  TestHold hold = TestHold::from_environment();
  std::int64_t written_now = 0;  // rows this process wrote, for the test hold
  run_tasks_in_parallel(task_count, threads, [&](std::int64_t t) {
    const Task& task = tasks[static_cast<std::size_t>(t)];
    PointWork& w = *work[static_cast<std::size_t>(task.k)];
    std::vector<Case> drawn;
    for (const std::int64_t c : task.ids) drawn.push_back(draw_case(w.spec, c, w.row.a.epsilon));
    if (drawn.size() == 1 && !(lanes && w.row.a.loop->n <= kMaxBatchedDimension)) {
      w.cases[static_cast<std::size_t>(task.ids[0])] =
          evaluate_map_case(w.spec, *w.row.a.loop, drawn[0]);
    } else {
      const auto r = evaluate_map_cases(w.spec, *w.row.a.loop, drawn, *lanes);
      for (std::size_t j = 0; j < r.size(); ++j)
        w.cases[static_cast<std::size_t>(task.ids[j])] = r[j];
    }
    const auto m = static_cast<std::int64_t>(task.ids.size());
    const bool last = w.left.fetch_sub(m) == m;
    if (last) {  // outside the lock: a simulation at dt/2, the search
      halve_worst_case(w);
      if (o.search_budget > 0) search_point(w, o.search_budget, o.kernel);
    }
    const std::lock_guard lock(io);
    finished_tasks += m;
    notify_progress(finished_tasks, total_tasks);
    if (last) {
      fold_cases(w.row, w.cases);
      writer->write_line(format_row(w.row, n));
      ++finished_points;
      w.cases.clear();
      hold.after_rows(++written_now, SigintGuard::interrupted);
    }
    if (progress.due(last)) {
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double rate = secs > 0 ? finished_tasks / secs : 0.0;
      const double eta = rate > 0 ? (total_tasks - finished_tasks) / rate : 0.0;
      progress.print(fmt::format("{}/{} points, {}/{} cases, {:.1f} cases/s, ETA {:.0f}s   ",
                                 done.size() + finished_points, grid.size(), finished_tasks,
                                 total_tasks, rate, eta));
    }
  });  // a second SIGINT drops the task: this point's row is not written; --resume redoes it
  const bool interrupted = SigintGuard::interrupted() && finished_tasks < total_tasks;
  progress.finish();
  writer.reset();

  // Everything below is read back from map.csv: a resumed map ends exactly as an uninterrupted one.
  const MapCsvFile back = read_map_csv(csv.string(), n);
  finish_map_csv(csv.string(), back, n);
  MapReport rep;
  rep.evaluated = finished_points;
  rep.resumed = static_cast<std::int64_t>(done.size());
  rep.interrupted = interrupted;
  rep.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.summarise) return rep;
  // Not reproducible by nature (clock, machine): kept apart.
  const nlohmann::json run = {{"evaluated_now", rep.evaluated},
                              {"interrupted", rep.interrupted},
                              {"resumed", rep.resumed},
                              {"threads", threads},
                              {"wall_seconds", rep.wall_seconds}};
  rep.json = summarise_map(spec, grid, o, back, run);
  return rep;
}

nlohmann::json summarise_map(const CampaignSpec& spec, const MapGrid& grid, const MapOptions& o,
                             const MapCsvFile& back, const nlohmann::json& run) {
  nlohmann::json j;
  j["design"] = design_json(spec, grid, o);
  j["identity"] = map_identity(spec, grid, o);
  std::set<std::int64_t> have;
  for (const auto& r : back.rows) have.insert(r.point);
  j["complete"] = static_cast<std::int64_t>(have.size()) == grid.size();
  j["classification"] =
      "per channel i: e0 = |theta_err_i(D_M)|, m1/m2 = max over the previous/last fifth of "
      "[D_M, T]; diverged: blow-up, non-finite or m2 > (1+g) m1 and m2 > e0; left_box: m2 >= "
      "sigma_i; undecided: m2 > (1+g) m1, m2 <= e0; else converged";
  j["frontier"] = map_frontiers(back, grid, o.cases);
  j["step_halving"] = halving_summary(back);
  if (o.search_budget > 0) j["search"] = search_summary(back, o.search_budget);
  j["run"] = run;
  write_json_atomically(fs::path(o.out_dir) / "map.json", j);
  return j;
}

}  // namespace esv::map
