// `esv map FILE --x KEY=LO:HI:N[:log] [--y KEY=LO:HI:N[:log]] [--cases M] [--out DIR]
//  [--threads N] [--progress auto|always|never] [--resume | --force] [--horizon T]
//  [--search BUDGET]`:
// the design-space map (engine/map/): at every grid point the theorem's figures and M sampled
// cases of the assumed set simulated and classified, DIR/map.csv (one row per point) and
// DIR/map.json (design, frontiers), then the frontiers printed. Default DIR:
// results/maps/<name>__<x key>[__<y key>].
// Exit status: 0 written, 2 bad input (one line on stderr), 130 SIGINT (the points done are kept;
// --resume continues).
#include <fmt/core.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>

#include "cli/commands.h"
#include "cli/map_setup.h"
#include "cli/mpi_run.h"
#include "cli/path_option.h"
#include "core/input_error.h"
#include "io/campaign_file.h"
#include "map/map_grid.h"
#include "map/map_runner.h"
#include "results/folder_lock.h"
#include "results/results_folder.h"

namespace esv::cli {

namespace fs = std::filesystem;

namespace {

std::string safe(const std::string& key) {
  std::string s;
  for (const char c : key) s += std::isalnum(static_cast<unsigned char>(c)) || c == '.' ? c : '_';
  return s;
}

// The campaign file's content hash (results/row_set_identity.h, as cases.csv carries it): a
// resume against an edited file is refused.
std::string file_identity(const CampaignSpec& spec) { return "fnv1a64:" + spec.content_hash; }

std::string edge(const nlohmann::json& run, const char* side) {
  if (!run.value("exists", false)) return "none";
  const auto& e = run[side];
  if (e["censored"].get<bool>())
    return fmt::format("{:.6g} (grid end: censored)", e["value"].get<double>());
  return fmt::format("{:.6g} (next grid value {:.6g} fails)", e["value"].get<double>(),
                     e["next"].get<double>());
}

void print_line_frontier(const nlohmann::json& f, const std::string& at) {
  const auto& emp = f["empirical"];
  fmt::print("{}{}: empirically convergent up to {}", at, f["key"].get<std::string>(),
             edge(emp, "upper"));
  if (emp.value("exists", false) && !emp["lower"]["censored"].get<bool>())
    fmt::print(", down to {}", edge(emp, "lower"));
  fmt::print("; {} cases/point (a failure rate above {:.3g} would show, 95%)\n",
             emp["cases_per_point"].get<long long>(), emp["failure_probability_95"].get<double>());
  fmt::print("{}  certified on the grid up to {}", at, edge(f["certified_grid"], "upper"));
  if (!f["eps_star"].is_null()) fmt::print("; eps* = {:.6g}", f["eps_star"].get<double>());
  if (!f["delay_condition"].is_null())
    fmt::print("; delta D_M = 1/e at {:.6g}", f["delay_condition"].get<double>());
  else if (f.contains("delay_condition_note"))
    fmt::print("; {}", f["delay_condition_note"].get<std::string>());
  fmt::print("\n");
  if (f.contains("ratio_to_eps_star"))
    fmt::print("{}  empirical / eps* = {:.3g}\n", at, f["ratio_to_eps_star"].get<double>());
  if (f.contains("ratio_to_delay_condition"))
    fmt::print("{}  empirical / (delta D_M = 1/e) = {:.3g}\n", at,
               f["ratio_to_delay_condition"].get<double>());
}

}  // namespace

PreparedMap prepare_map(const MapCommandOptions& opt) {
  if (opt.search && (*opt.search < 1 || *opt.search > 1000000))
    throw InputError("<command line>", "--search",
                     fmt::format("must be in [1, 1000000], got {}", *opt.search));
  CampaignSpec spec = load_campaign(opt.file);
  if (spec.simulation.auto_steps)
    fmt::print(stderr,
               "esv map: note: {}: steps_per_period = \"auto\" is chosen for one campaign, not "
               "per grid point; the map integrates at {} steps per period (its step-halving "
               "columns give the error)\n",
               opt.file, spec.simulation.steps_per_period);
  if (opt.horizon) {
    if (!(*opt.horizon > 0) || !std::isfinite(*opt.horizon))
      throw InputError("<command line>", "--horizon",
                       fmt::format("must be finite and > 0 s, got {}", *opt.horizon));
    spec.simulation.horizon = *opt.horizon;
  }
  if (!(spec.simulation.horizon > 0))
    throw InputError(opt.file, "simulation.horizon", "missing: give it or --horizon");
  if (opt.cases < 1 || opt.cases > 1000000)
    throw InputError("--cases", std::to_string(opt.cases), "must be in [1, 1000000]");
  std::vector<map::MapAxis> axes{map::parse_axis(opt.x, spec, "--x")};
  if (!opt.y.empty()) axes.push_back(map::parse_axis(opt.y, spec, "--y"));
  map::MapGrid grid = map::make_grid(std::move(axes), spec);

  map::MapOptions o;
  o.cases = opt.cases;
  o.threads = opt.threads;
  o.resume = opt.resume;
  o.force = opt.force;
  o.allow_large = opt.allow_large;
  o.search_budget = opt.search.value_or(0);
  try {
    o.kernel = choose_kernel(opt.kernel);
  } catch (const std::invalid_argument& e) {
    // "auto" comes from ESV_KERNEL (or the CPU): name what the user set, as `esv run` does.
    throw InputError(opt.kernel == "auto" ? "ESV_KERNEL" : "<command line>", "--kernel", e.what());
  }
  o.progress = opt.progress == "always"  ? map::Progress::Always
               : opt.progress == "never" ? map::Progress::Never
                                         : map::Progress::Auto;
  o.campaign_identity = file_identity(spec);
  o.out_dir = opt.out;
  if (o.out_dir.empty()) {
    std::string name = spec.name + "__" + safe(grid.axes[0].key.path);
    if (grid.axes.size() > 1) name += "__" + safe(grid.axes[1].key.path);
    o.out_dir = (fs::path("results") / "maps" / name).string();
  }
  PreparedMap p;
  p.out_key = opt.out.empty() ? "output" : "--out";
  p.spec = std::move(spec);
  p.grid = std::move(grid);
  p.options = std::move(o);
  return p;
}

int report_map(const PreparedMap& p, const map::MapReport& rep) {
  fmt::print("map {}: {} points x {} cases ({} resumed) in {:.1f} s\n", p.spec.name, p.grid.size(),
             p.options.cases, rep.resumed, rep.wall_seconds);
  if (rep.interrupted) {
    fmt::print(
        "map: interrupted (SIGINT): {} of {} points written to {}/map.csv; --resume "
        "continues\n",
        rep.resumed + rep.evaluated, p.grid.size(), p.options.out_dir);
    return 130;
  }
  const auto& fx = rep.json["frontier"]["x"];
  const std::size_t shown = std::min<std::size_t>(fx.size(), 12);
  for (std::size_t k = 0; k < shown; ++k) {
    const std::string at =
        fx[k].contains("at_y")
            ? fmt::format("[{} = {:.6g}] ", p.grid.axes[1].key.path, fx[k]["at_y"].get<double>())
            : "";
    print_line_frontier(fx[k], at);
  }
  if (shown < fx.size()) fmt::print("... {} more lines in map.json\n", fx.size() - shown);
  const auto& h = rep.json["step_halving"];
  if (h["points"].get<long long>() > 0)
    fmt::print(
        "step halving (each point's worst case at dt/2): tail_max error <= {:.3g} "
        "({:.3g} relative); outcome changed at {} of {} points\n",
        h["max_abs_error"].get<double>(), h["max_rel_error"].get<double>(),
        h["outcome_changed"].get<long long>(), h["points"].get<long long>());
  if (rep.json.contains("search")) {
    const auto& s = rep.json["search"];
    const auto or_none = [](const nlohmann::json& v) {
      return v.is_null() ? std::string("none") : fmt::format("{:.4g}", v.get<double>());
    };
    fmt::print(
        "search ({} simulations per objective at {} certified points): worst tail / (Omega + "
        "dOmega) = {}, worst A_i / refined UB_i = {}; points with a violation: {}\n",
        s["budget_per_objective"].get<long long>(), s["points"].get<long long>(),
        or_none(s["worst_tail_ratio"]), or_none(s["worst_asymptotic_ratio"]),
        s["points_with_violation"].get<long long>());
  }
  fmt::print("map: {}/map.csv, {}/map.json\n", p.options.out_dir, p.options.out_dir);
  return 0;
}

void claim_map_folder(const MapCommandOptions& opt, const PreparedMap& p) {
  std::ifstream text(opt.file, std::ios::binary);
  claim_results_folder({p.options.out_dir, p.out_key, ResultsKind::Map,
                        std::string(std::istreambuf_iterator<char>(text), {}), opt.force, false});
}

void add_map_command(CLI::App& app, int& exit_status) {
  auto opt = std::make_shared<MapCommandOptions>();
  auto* cmd = app.add_subcommand(
      "map", "Design-space map: certified vs empirically convergent region over 1-2 campaign keys");
  cmd->add_option("file", opt->file, "campaign file (TOML)")->required();
  cmd->add_option("--x", opt->x,
                  "first axis KEY=LO:HI:N or KEY=LO:HI:N:log; KEY: algorithm.epsilon, "
                  "algorithm.gains[i] (1-based), algorithm.gains[*] (set all), algorithm.gains* "
                  "(scale all), algorithm.amplitudes, plant.output_delay, plant.input_delays[i], "
                  "plant.mu, plant.kappa, plant.Q_M, plant.h_m, plant.h_M, guarantee.sigma0, "
                  "guarantee.sigma")
      ->required();
  cmd->add_option("--y", opt->y, "second axis, same form (2-D map)");
  cmd->add_option("--cases", opt->cases, "sampled cases per grid point (default 16)");
  cmd->add_option("--search", opt->search,
                  "worst-case search at every certified point: CMA-ES (esv falsify's) on the "
                  "tail and asymptotic objectives, BUDGET simulations each");
  cmd->add_option(
      "--kernel", opt->kernel,
      "kernel of the sampled cases and of --search: auto (ESV_KERNEL if set, else the fastest for "
      "this CPU), scalar, batched, avx512, avx2, sse2, generic8 (esv kernels lists them)");
  cmd->add_option("--out", opt->out, "map folder (default results/maps/<name>__<keys>)")
      ->check(results_path_check());
  cmd->add_option("--threads", opt->threads, "worker threads (default: all cores)")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--horizon", opt->horizon,
                  "simulation horizon T (s) instead of simulation.horizon (shorter: faster, but "
                  "slow decays may read as undecided)");
  cmd->add_flag("--allow-large", opt->allow_large,
                "lift the limits on steps, memory and total work (README: Limits)");
  auto* force = cmd->add_flag("--force", opt->force,
                              "replace the results already in the folder (a map, another "
                              "campaign's or another command's)");
  cmd->add_flag("--resume", opt->resume, "continue the map.csv already in the folder")
      ->excludes(force);
  cmd->add_option("--progress", opt->progress,
                  "progress line on stderr: auto (terminal), always, never")
      ->check(CLI::IsMember({"auto", "always", "never"}));
  // An empty value would read as 0 or as not given.
  for (const char* name : {"--x", "--y", "--cases", "--search", "--horizon", "--out", "--threads"})
    cmd->get_option(name)->check(non_empty());
  cmd->callback([opt, &exit_status] {
#ifdef ESV_WITH_MPI
    if (started_by_mpi_launcher()) {
      exit_status = map_distributed(*opt);
      return;
    }
#endif
    const PreparedMap p = prepare_map(*opt);
    const FolderLock lock = FolderLock::acquire(p.options.out_dir, p.out_key);
    claim_map_folder(*opt, p);
    const map::MapReport rep = map::run_map(p.spec, p.grid, p.options);
    std::error_code ec;
    fs::copy_file(opt->file, fs::path(p.options.out_dir) / "campaign.toml",
                  fs::copy_options::overwrite_existing, ec);
    exit_status = report_map(p, rep);
  });
}

}  // namespace esv::cli
