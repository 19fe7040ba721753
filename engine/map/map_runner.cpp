#include "map/map_runner.h"

#include <fmt/core.h>
#include <omp.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <set>

#include "core/input_error.h"
#include "map/map_csv.h"
#include "map/map_frontier.h"
#include "map/tail_windows.h"
#include "mc/sampler.h"

namespace esv::map {

namespace fs = std::filesystem;

namespace {

struct PointWork {
  CampaignSpec spec;
  MapRow row;
  std::vector<std::optional<MapCaseResult>> cases;
  std::atomic<std::int64_t> left{0};
};

void write_json_atomically(const fs::path& path, const nlohmann::json& j) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << j.dump(2) << '\n';
    if (!out) throw InputError(tmp.string(), "--out", "cannot write");
  }
  fs::rename(tmp, path);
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
  return fmt::format("campaign={} id={} design=[{}] cases={} seed={} horizon={:.17g}", spec.name,
                     o.campaign_identity.empty() ? "-" : o.campaign_identity, grid.identity(),
                     o.cases, spec.sampling.seed, spec.simulation.horizon);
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
  if (exists && o.resume) {
    const MapCsvFile f = read_map_csv(csv.string(), n);
    if (f.identity != identity)
      throw InputError(csv.string(), "--resume",
                       "was written for another map (" + f.identity + "), not " + identity);
    for (const auto& r : f.rows) done.insert(r.point);
    writer.emplace(MapCsvWriter::open_resume(csv.string(), f.valid_bytes));
  } else {
    writer.emplace(MapCsvWriter::open_new(csv.string(), identity, n));
  }

  // Analytic part of every point still to do (cheap next to the simulations), in point order.
  std::vector<std::unique_ptr<PointWork>> work;
  for (std::int64_t p = 0; p < grid.size(); ++p) {
    if (done.count(p)) continue;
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

  // Tasks: (point, case) pairs, slow points (small ε: many steps) spread by the dynamic schedule.
  std::vector<std::pair<std::int64_t, std::int64_t>> tasks;
  std::int64_t finished_points = 0;
  for (std::int64_t k = 0; k < points; ++k) {
    PointWork& w = *work[static_cast<std::size_t>(k)];
    if (w.cases.empty()) {  // nothing to simulate: the row is complete now
      fold_cases(w.row, w.cases);
      writer->write_line(format_row(w.row, n));
      ++finished_points;
    }
    for (std::int64_t c = 0; c < static_cast<std::int64_t>(w.cases.size()); ++c)
      tasks.emplace_back(k, c);
  }
  const bool show =
      o.progress == Progress::Always || (o.progress == Progress::Auto && isatty(STDERR_FILENO));
  const auto total_tasks = static_cast<std::int64_t>(tasks.size());
  std::int64_t finished_tasks = 0;
  auto last_print = std::chrono::steady_clock::now();
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t t = 0; t < total_tasks; ++t) {
    if (stop.load()) continue;
    try {
      const auto [k, c] = tasks[static_cast<std::size_t>(t)];
      PointWork& w = *work[static_cast<std::size_t>(k)];
      const Case drawn = draw_case(w.spec, c, w.row.a.epsilon);
      if (!assumption_violation(w.spec, drawn))
        w.cases[static_cast<std::size_t>(c)] = evaluate_map_case(w.spec, *w.row.a.loop, drawn);
      const bool last = w.left.fetch_sub(1) == 1;
      const std::lock_guard lock(io);
      ++finished_tasks;
      if (last) {
        fold_cases(w.row, w.cases);
        writer->write_line(format_row(w.row, n));
        ++finished_points;
        w.cases.clear();
      }
      const auto now = std::chrono::steady_clock::now();
      if (show && (now - last_print > std::chrono::milliseconds(500) || last)) {
        last_print = now;
        const double secs = std::chrono::duration<double>(now - t0).count();
        const double rate = secs > 0 ? finished_tasks / secs : 0.0;
        const double eta = rate > 0 ? (total_tasks - finished_tasks) / rate : 0.0;
        std::fprintf(stderr, "\r%lld/%lld points, %lld/%lld cases, %.1f cases/s, ETA %.0fs   ",
                     static_cast<long long>(done.size() + finished_points),
                     static_cast<long long>(grid.size()), static_cast<long long>(finished_tasks),
                     static_cast<long long>(total_tasks), rate, eta);
        std::fflush(stderr);
      }
    } catch (...) {
      const std::lock_guard lock(io);
      if (!failure) failure = std::current_exception();
      stop.store(true);
    }
  }
  if (show) std::fprintf(stderr, "\n");
  writer.reset();
  if (failure) std::rethrow_exception(failure);

  // Everything below is read back from map.csv: a resumed map ends exactly as an uninterrupted one.
  const MapCsvFile back = read_map_csv(csv.string(), n);
  finish_map_csv(csv.string(), back, n);
  MapReport rep;
  rep.evaluated = points;
  rep.resumed = static_cast<std::int64_t>(done.size());
  rep.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json j;
  j["design"] = design_json(spec, grid, o);
  j["identity"] = identity;
  std::set<std::int64_t> have;
  for (const auto& r : back.rows) have.insert(r.point);
  j["complete"] = static_cast<std::int64_t>(have.size()) == grid.size();
  j["classification"] =
      "per channel i: e0 = |theta_err_i(D_M)|, m1/m2 = max over the previous/last fifth of "
      "[D_M, T]; diverged: blow-up, non-finite or m2 > (1+g) m1 and m2 > e0; left_box: m2 >= "
      "sigma_i; undecided: m2 > (1+g) m1, m2 <= e0; else converged";
  j["frontier"] = map_frontiers(back, grid, o.cases);
  // Not reproducible by nature (clock, machine): kept apart.
  j["run"] = {{"evaluated_now", rep.evaluated},
              {"resumed", rep.resumed},
              {"threads", threads},
              {"wall_seconds", rep.wall_seconds}};
  write_json_atomically(dir / "map.json", j);
  rep.json = j;
  return rep;
}

}  // namespace esv::map
