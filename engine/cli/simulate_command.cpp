// `esv simulate FILE`: runs the campaign's nominal case ([simulation]) and writes its trajectory
// (CSV) and a JSON sidecar; --audit reruns at half the step, --plot draws the PNG.
// Bench options (bench/peers/): --steps-per-period, --grid (rows at D_M + m·G), --kernel batched
// (the trajectory from the SIMD-lane kernel) and --time-kernel K (kernel time per case, JSON).
#include <fmt/core.h>
#include <fmt/ostream.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "bounds/guarantee.h"
#include "cli/child_process.h"
#include "cli/commands.h"
#include "cli/path_option.h"
#include "cli/report_script.h"
#include "cli/simulate_timing.h"
#include "core/input_error.h"
#include "core/safe_name.h"
#include "esv_source_dir.h"
#include "io/campaign_file.h"
#include "judge/evaluate_case.h"
#include "mc/work_limits.h"
#include "report/simulate_trajectory.h"
#include "results/counterexample.h"
#include "results/folder_lock.h"
#include "sim/batched_kernel.h"

namespace esv::cli {

namespace {

struct SimulateOptions {
  std::string file;
  std::string out;
  std::optional<double> horizon;
  std::optional<double> epsilon;
  std::optional<std::int64_t> stride;
  std::optional<std::int64_t> steps_per_period;
  std::optional<double> grid;      // rows at D_M + m·grid only
  std::string kernel = "scalar";   // which path writes the trajectory: scalar | batched
  std::optional<int> time_kernel;  // lane copies for the kernel timing
  int time_repeats = 5;
  std::string replay;  // counterexample JSON of `esv run`
  bool audit = false;
  bool plot = false;
  bool allow_large = false;
};

// With --replay and no FILE: <results>/campaign.toml beside <results>/counterexamples/.
std::string campaign_path(const SimulateOptions& o) {
  if (!o.file.empty()) return o.file;
  if (o.replay.empty())
    throw InputError("<command line>", "file", "a campaign file is required (or --replay)");
  const auto copy = std::filesystem::path(o.replay).parent_path().parent_path() / "campaign.toml";
  if (std::filesystem::exists(copy)) return copy.string();
  const std::string recorded = read_counterexample(o.replay).source_file;
  if (!recorded.empty() && std::filesystem::exists(recorded)) return recorded;
  throw InputError(
      o.replay, "source_file",
      "cannot find the campaign file: give it as FILE (" + copy.string() + " does not exist)");
}

int run_simulate(const SimulateOptions& opts) {
  SimulateOptions o = opts;
  o.file = campaign_path(opts);
  CampaignSpec spec = load_campaign(o.file);
  std::optional<Counterexample> cx;
  if (!o.replay.empty()) {
    cx = read_counterexample(o.replay);
    if (cx->campaign != spec.name)
      throw InputError(o.replay, "campaign",
                       fmt::format("belongs to campaign \"{}\", not \"{}\" ({})", cx->campaign,
                                   spec.name, o.file));
    o.epsilon = cx->epsilon;  // the counterexample's ε, whatever the command line says
    if (cx->horizon) spec.simulation.horizon = *cx->horizon;  // --horizon below still overrides
  }
  if (o.horizon) spec.simulation.horizon = *o.horizon;
  if (o.stride) {
    if (*o.stride < 1 || *o.stride > 1000000000)
      throw InputError("<command line>", "--stride",
                       fmt::format("must be in [1, 1e9], got {}", *o.stride));
    spec.simulation.stride = static_cast<int>(*o.stride);
  }
  if (o.steps_per_period) {
    // The same range as the file key [simulation].steps_per_period.
    if (*o.steps_per_period < 4 || *o.steps_per_period > 1000000)
      throw InputError("<command line>", "--steps-per-period",
                       fmt::format("must be in [4, 1e6], got {}", *o.steps_per_period));
    spec.simulation.steps_per_period = static_cast<int>(*o.steps_per_period);
    spec.simulation.dt.reset();  // the step follows from steps_per_period, not the file's dt
  }
  if (spec.simulation.auto_steps && !o.steps_per_period && !spec.simulation.dt) {
    // steps_per_period = "auto": the step `esv run` would choose (at the file's epsilon).
    const CampaignContext ctx = prepare_campaign(spec);
    if (const auto& ch = ctx.step_choice) {
      spec.simulation.steps_per_period = ch->steps_per_period;
      fmt::print(stderr,
                 "esv simulate: steps_per_period auto -> {} (step-halving error at most {:.3g} "
                 "of the margin on {} pilot cases; limit {:g}%)\n",
                 ch->steps_per_period, ch->error / ch->margin, ch->pilot_cases, 100 * ch->fraction);
    }
  }
  KernelChoice kernel;
  try {
    kernel = choose_kernel(o.kernel);
  } catch (const std::invalid_argument& e) {
    throw InputError(o.kernel == "auto" ? "ESV_KERNEL" : "<command line>", "--kernel", e.what());
  }

  if (o.time_kernel && (*o.time_kernel < 1 || *o.time_kernel > 4096))
    throw InputError("<command line>", "--time-kernel", "must be in [1, 4096] copies");
  if (o.time_repeats < 1 || o.time_repeats > 1000)
    throw InputError("<command line>", "--time-repeats", "must be in [1, 1000]");
  // The bounds engine resolves ε (--epsilon, the file's ε or q, else ε*) and gives the envelope.
  const Guarantee g = compute_guarantee(spec, o.epsilon);
  const double epsilon = g.epsilon;
  if (!(epsilon > 0))
    throw InputError(spec.source_file, "algorithm.epsilon",
                     fmt::format("no epsilon to simulate at: none given and no epsilon* ({}); "
                                 "pass --epsilon",
                                 g.reason));
  const LoopSpec loop = make_loop_spec(spec, epsilon);
  // n above the lanes' limit: simulate_batched runs the scalar loop.
  const std::string kernel_name =
      kernel.batched && loop.n > kMaxBatchedDimension ? "scalar" : kernel.name();
  const Case nominal = cx ? cx->drawn : nominal_case(spec);
  validate(loop, nominal);
  // `run` refuses such a campaign (eq65a needs |ϑ̃_i(D_M)| <= σ̄0_i); exploring is allowed here.
  if (g.feasible) {
    const Eigen::VectorXd start = (g.U * (nominal.theta_hat0 - nominal.theta_star)).cwiseAbs();
    for (int i = 0; i < g.n; ++i)
      if (start(i) > g.sigma0(i))
        fmt::print(stderr,
                   "esv simulate: warning: {}: simulation.theta_hat0: |vartheta_err_{}(D_M)| = "
                   "{:.6g} is above sigma0 = {:.6g}: the theorem's hypothesis (eq65a) does not "
                   "hold, so its envelope is not a guarantee here\n",
                   spec.source_file, i + 1, start(i), g.sigma0(i));
  }
  if (o.grid) {
    // Rows at D_M + m·grid: the recorder starts at D_M (a grid point: t_k = D_M + k dt), and
    // keeps every (grid/dt)-th step. Output times shared by runs at different steps.
    const double steps = *o.grid / loop.dt;
    if (!(*o.grid > 0) || !std::isfinite(steps) || std::round(steps) < 1 ||
        std::round(steps) > 1e9 || std::abs(std::round(steps) - steps) > 1e-9 * steps)
      throw InputError(
          "<command line>", "--grid",
          *o.grid > 0
              ? fmt::format("{:g} s is not a whole number of steps (dt = {:g} s)", *o.grid, loop.dt)
              : fmt::format("must be > 0 s, got {:g}", *o.grid));
    spec.simulation.stride = static_cast<int>(std::round(steps));
  }
  const bool stride_chosen = spec.simulation.stride == 0;
  if (stride_chosen) spec.simulation.stride = static_cast<int>(default_trajectory_stride(loop));
  enforce_simulate_limits(loop, spec.simulation.stride, o.audit, o.allow_large, &nominal.delay);
  bool replay_failed = false;
  // The case judged as `esv run` judges it (same checks, bound_scale, audit): for a replay, and
  // for the asymptotic amplitude A_i printed below (its own run: the figures need the checks).
  std::optional<CaseResult> judged;
  std::string judged_why;
  if (cx || g.feasible) {
    try {
      const CampaignContext ctx = prepare_campaign(spec);
      judged = evaluate_case(ctx, nominal);
    } catch (const InputError& e) {
      if (cx) throw;
      judged_why = e.what();
    }
  }
  if (cx) {
    const CaseResult& r = *judged;
    fmt::print(
        "replay of case {} (seed {}): status {} (recorded {}), worst envelope ratio {:.12g} "
        "(recorded {:.12g}) at t = {:g} on coordinate {}\n",
        cx->id, cx->seed, to_string(r.status), to_string(cx->status), r.worst_ratio,
        cx->worst_ratio, r.worst_time, r.worst_coordinate + 1);
    replay_failed = r.status == CaseStatus::Violation || r.status == CaseStatus::Diverged;
  }
  namespace fs = std::filesystem;
  const fs::path dir = !o.out.empty()             ? fs::path(o.out)
                       : !spec.output.dir.empty() ? fs::path(spec.output.dir)
                                                  : fs::path("results") / spec.name;
  if (const auto why = unsafe_path_reason(dir.string()))
    throw InputError("<command line>", "--out", *why);
  const FolderLock lock = FolderLock::acquire(dir.string(), o.out.empty() ? "output.dir" : "--out");
  const fs::path csv = dir / "trajectory.csv", meta = dir / "trajectory.json";
  std::ofstream out(csv);
  if (!out) throw InputError("<command line>", "--out", "cannot write " + csv.string());

  const TrajectoryRun run = simulate_trajectory(
      loop, nominal, g, out, spec.simulation.stride,
      o.grid ? estimator_start(loop) : -std::numeric_limits<double>::infinity(), kernel);
  const SimResult& result = run.result;
  const EnvelopeRatio& env = run.envelope;
  const std::int64_t rows = run.rows;
  fmt::print("{}: {} loop, n = {}, epsilon = {:g}, dt = {:g}, D_M = {:g}\n", spec.name,
             loop.kind == LoopKind::SampledSquare ? "sampled-data" : "continuous", loop.n,
             loop.epsilon, loop.dt, estimator_start(loop));
  fmt::print("status: {} at t = {:g} after {} {}\n", to_string(result.status), result.time,
             result.steps, loop.kind == LoopKind::SampledSquare ? "samples" : "steps");
  fmt::print("trajectory: {} ({} rows, stride {}{}, {} kernel)\n", csv.string(), rows,
             spec.simulation.stride,
             stride_chosen && spec.simulation.stride > 1
                 ? fmt::format(" chosen to keep it under {:.0f} MB; --stride 1 for every step",
                               kDefaultTrajectoryBytes / (1024 * 1024))
                 : "",
             kernel_name);

  if (g.feasible) {
    fmt::print(
        "envelope: max |vartheta_err_i(t)| / B_i(t) over t >= D_M = {:.4f} (at t = {:g}){}\n",
        env.worst, env.worst_t, env.worst < 1.0 ? "" : "  ** ABOVE THE ENVELOPE **");
    for (int i = 0; i < g.n; ++i)
      fmt::print("channel {}: final |vartheta_err| = {:.4g}, ultimate bound Omega = {:.4g}{}\n",
                 i + 1, env.last.size() == g.n ? env.last(i) : NAN, g.Omega(i),
                 g.refined_B ? fmt::format(", refined B = {:.4g}", (*g.refined_B)(i)) : "");
  } else {
    fmt::print("envelope: no guarantee at epsilon = {:g} ({})\n", epsilon, g.reason);
  }
  if (judged) {
    for (int i = 0; i < g.n && i < static_cast<int>(judged->amplitude_status.size()); ++i) {
      const AmplitudeStatus st = judged->amplitude_status[i];
      if (st == AmplitudeStatus::Converged)
        fmt::print(
            "channel {}: asymptotic amplitude A = lim sup |vartheta_err| = {:.6g} (converged); "
            "refined UB / A = {:.4g}, Omega / A = {:.4g}\n",
            i + 1, judged->amplitude[i], judged->refined_over_amplitude[i],
            judged->omega_over_amplitude[i]);
      else
        fmt::print(
            "channel {}: asymptotic amplitude A: {} (no number: see "
            "engine/judge/asymptotic_amplitude.h)\n",
            i + 1, to_string(st));
    }
  } else if (g.feasible) {
    fmt::print("asymptotic amplitude: not computed ({})\n", judged_why);
  }

  nlohmann::json j = trajectory_json(spec, loop, nominal, g, run, judged, kernel_name, o.grid);
  if (o.time_kernel) {
    const nlohmann::json kt = time_kernels(
        loop, nominal, KernelTimingOptions{*o.time_kernel, o.time_repeats, kernel.batched});
    const auto& b = kt["batched"]["timing"];
    const auto& s = kt["scalar"]["timing"];
    fmt::print(
        "kernel time per case (median of {}, CPU): batched {:.6g} s ({} copies, {:.3g} ns per "
        "case-step), scalar {:.6g} s ({:.3g} ns per step); start-up, parsing, bounds and output "
        "excluded\n",
        o.time_repeats, b["cpu_s_per_case"].get<double>(), *o.time_kernel,
        b["ns_per_case_step_cpu"].get<double>(), s["cpu_s_per_case"].get<double>(),
        s["ns_per_case_step_cpu"].get<double>());
    j["kernel_timing"] = kt;
  }
  if (o.audit) {
    if (loop.kind == LoopKind::SampledSquare) {
      fmt::print("audit: the sampled-data loop is integrated exactly; no step to halve\n");
      j["audit_max_diff"] = 0.0;
    } else {
      // Compare at D_M + m·stride·dt: grid points of both runs (t = D_M + k·dt in each).
      const StepHalving h = step_halving_error(loop, nominal, loop.dt * spec.simulation.stride);
      const double diff = h.max_diff;
      fmt::print(
          "audit: max |theta_err(dt) - theta_err(dt/2)| = {:.3e} over {} times "
          "(dt/2 run: {})\n",
          diff, h.matched, to_string(h.half_step_status));
      j["audit_max_diff"] = diff;
    }
  }
  {
    std::ofstream m(meta);
    m << j.dump(2) << "\n";
    if (!m) throw InputError("<command line>", "--out", "cannot write " + meta.string());
  }
  if (o.plot) {
    const fs::path png = dir / "trajectory.png";
    const fs::path script = fs::path(ESV_SOURCE_DIR) / "scripts" / "plot_trajectory.py";
    const std::string python = python_interpreter("");
    std::string why;
    const int rc = run_child_process(
        {python, script.string(), csv.string(), meta.string(), png.string()}, why);
    if (rc != 0) {
      fmt::print(stderr, "esv simulate: plotting failed ({})\n",
                 rc < 0 ? "cannot start " + python + ": " + why : fmt::format("status {}", rc));
      return 3;
    }
    fmt::print("plot: {}\n", png.string());
  }
  const bool below = !g.feasible || env.worst < 1.0;
  return result.status == SimStatus::Completed && below && !replay_failed ? 0 : 1;
}

}  // namespace

void add_simulate_command(CLI::App& app, int& exit_status) {
  auto o = std::make_shared<SimulateOptions>();
  auto* cmd = app.add_subcommand("simulate", "simulate the campaign's nominal case");
  cmd->add_option("file", o->file,
                  "campaign file (TOML); with --replay, default: the results folder's "
                  "campaign.toml");
  cmd->add_option("--out", o->out, "output folder (default: [output].dir or results/<name>)")
      ->check(results_path_check());
  cmd->add_option("--horizon", o->horizon, "simulated time T_end (s)");
  cmd->add_option("--stride", o->stride,
                  "keep every N-th step in the trajectory (default: every step while "
                  "trajectory.csv stays under 20 MB, else the smallest stride that fits)");
  cmd->add_option("--epsilon", o->epsilon, "dither period (overrides the file)");
  cmd->add_option("--replay", o->replay,
                  "rerun a counterexample (counterexamples/case_<id>.json of `esv run`) instead "
                  "of the nominal case, judge it and write its trajectory")
      ->check(CLI::ExistingFile);
  cmd->add_option("--steps-per-period", o->steps_per_period,
                  "steps per period of the fastest dither (overrides [simulation] "
                  "steps_per_period and dt)");
  cmd->add_option("--grid", o->grid,
                  "write rows at D_M + m*G only (G a whole number of steps; overrides --stride)");
  cmd->add_option(
      "--kernel", o->kernel,
      "which path simulates the written trajectory: scalar (default), auto, batched "
      "(the widest SIMD lanes this CPU runs) or avx512, avx2, sse2, generic8 (`esv kernels`)");
  cmd->add_option("--time-kernel", o->time_kernel,
                  "also time the bare kernels on the nominal case: simulate_batched on K copies "
                  "and scalar simulate; per-case times into trajectory.json (kernel_timing)");
  cmd->add_option("--time-repeats", o->time_repeats,
                  "timed calls per kernel with --time-kernel (median; default 5)");
  cmd->add_flag("--audit", o->audit, "rerun at half the step and print the largest change");
  cmd->add_flag("--plot", o->plot,
                "draw trajectory.png (matplotlib; Python: $ESV_PYTHON, else /usr/bin/python3)");
  cmd->add_flag("--allow-large", o->allow_large,
                "simulate even when the estimated steps, memory or trajectory size is above the "
                "documented limits (README: Limits)");
  cmd->callback([o, &exit_status] { exit_status = run_simulate(*o); });
}

}  // namespace esv::cli
