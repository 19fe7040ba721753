// `esv simulate FILE`: runs the campaign's nominal case ([simulation]) and writes its trajectory
// (CSV) and a JSON sidecar; --audit reruns at half the step, --plot draws the PNG.
#include <fmt/core.h>
#include <fmt/ostream.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "bounds/guarantee.h"
#include "cli/commands.h"
#include "core/input_error.h"
#include "io/campaign_file.h"
#include "mc/counterexample.h"
#include "mc/evaluate_case.h"
#include "sim/simulate.h"
#include "sim/trajectory_recorder.h"

namespace esv::cli {

namespace {

struct SimulateOptions {
  std::string file;
  std::string out;
  std::optional<double> horizon;
  std::optional<double> epsilon;
  std::optional<std::int64_t> stride;
  std::string replay;  // counterexample JSON
  bool audit = false;
  bool plot = false;
};

// The guarantee at the ε the run uses: --epsilon, else the file's ε or q (A5, via the A1
// multipliers), else the largest admissible ε <= ε*. Its envelope and bounds go into the plot.
Guarantee guarantee_for(const CampaignSpec& spec, const SimulateOptions& o) {
  return compute_guarantee(spec, o.epsilon);
}

nlohmann::json to_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json to_json(const Eigen::VectorXd& v) {
  return nlohmann::json(std::vector<double>(v.data(), v.data() + v.size()));
}

// With --replay and no FILE: <results>/campaign.toml beside <results>/counterexamples/.
std::string campaign_path(const SimulateOptions& o) {
  if (!o.file.empty()) return o.file;
  if (o.replay.empty())
    throw InputError("<command line>", "file", "a campaign file is required (or --replay)");
  const auto copy = std::filesystem::path(o.replay).parent_path().parent_path() / "campaign.toml";
  if (std::filesystem::exists(copy)) return copy.string();
  const std::string recorded = read_counterexample(o.replay).source_file;
  if (!recorded.empty() && std::filesystem::exists(recorded)) return recorded;
  throw InputError(o.replay, "source_file",
                   "cannot find the campaign file: give it as FILE (" + copy.string() +
                       " does not exist)");
}

int run_simulate(const SimulateOptions& opts) {
  SimulateOptions o = opts;
  o.file = campaign_path(opts);
  CampaignSpec spec = load_campaign(o.file);
  if (o.horizon) spec.simulation.horizon = *o.horizon;
  if (o.stride) {
    if (*o.stride < 1) throw InputError("<command line>", "--stride", "must be >= 1");
    spec.simulation.stride = static_cast<int>(*o.stride);
  }
  std::optional<Counterexample> cx;
  if (!o.replay.empty()) {
    cx = read_counterexample(o.replay);
    if (cx->campaign != spec.name)
      throw InputError(o.replay, "campaign",
                       fmt::format("belongs to campaign \"{}\", not \"{}\" ({})", cx->campaign,
                                   spec.name, o.file));
  }
  const Guarantee g =
      cx ? compute_guarantee(spec, cx->epsilon) : guarantee_for(spec, o);
  const double epsilon = g.epsilon;
  const LoopSpec loop = make_loop_spec(spec, epsilon);
  const Case nominal = cx ? cx->drawn : nominal_case(spec);
  validate(loop, nominal);
  bool replay_failed = false;
  if (cx) {
    // Judge the replayed case exactly as `esv run` did, then write and plot its trajectory.
    CampaignSpec judged = spec;
    judged.simulation.horizon = loop.horizon;
    const CampaignContext ctx = prepare_campaign(judged);
    const CaseResult r = evaluate_case(ctx, nominal);
    fmt::print("replay of case {} (seed {}): status {} (recorded {}), worst envelope ratio {:.12g} "
               "(recorded {:.12g}) at t = {:g} on coordinate {}\n",
               cx->id, cx->seed, to_string(r.status), to_string(cx->status), r.worst_ratio,
               cx->worst_ratio, r.worst_time, r.worst_coordinate + 1);
    replay_failed = r.status == CaseStatus::Violation || r.status == CaseStatus::Diverged;
  }

  namespace fs = std::filesystem;
  const fs::path dir = !o.out.empty()             ? fs::path(o.out)
                       : !spec.output.dir.empty() ? fs::path(spec.output.dir)
                                                  : fs::path("results") / spec.name;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError("<command line>", "--out", "cannot create " + dir.string());
  const fs::path csv = dir / "trajectory.csv", meta = dir / "trajectory.json";
  std::ofstream out(csv);
  if (!out) throw InputError("<command line>", "--out", "cannot write " + csv.string());

  SimResult result;
  std::int64_t rows = 0;
  {
    TrajectoryRecorder recorder(out, loop.n, spec.simulation.stride);
    result = simulate(loop, nominal, recorder);
    rows = recorder.rows();
  }
  fmt::print("{}: {} loop, n = {}, epsilon = {:g}, dt = {:g}, D_M = {:g}\n", spec.name,
             loop.kind == LoopKind::SampledSquare ? "sampled-data" : "continuous", loop.n,
             loop.epsilon, loop.dt, estimator_start(loop));
  fmt::print("status: {} at t = {:g} after {} {}\n", to_string(result.status), result.time,
             result.steps, loop.kind == LoopKind::SampledSquare ? "samples" : "steps");
  fmt::print("trajectory: {} ({} rows, stride {})\n", csv.string(), rows, spec.simulation.stride);

  nlohmann::json j;
  j["campaign"] = spec.name;
  j["theorem"] = to_string(spec.guarantee.theorem);
  j["loop"] = loop.kind == LoopKind::SampledSquare ? "sampled" : "continuous";
  j["n"] = loop.n;
  j["epsilon"] = loop.epsilon;
  j["dt"] = loop.dt;
  j["rho"] = loop.rho;
  j["D_M"] = estimator_start(loop);
  j["horizon"] = loop.horizon;
  j["theta_star"] = to_json(nominal.theta_star);
  j["U"] = to_json(loop.U);
  j["delay_profile"] = to_string(nominal.delay.kind);
  j["status"] = to_string(result.status);
  {
    // Envelope B_i(t) from D_M for this case's |ϑ̃_i(D_M)| (θ̂ is frozen until D_M), Ω_i and the
    // refined UB: what the paper's figures would show beside the trajectory.
    nlohmann::json bounds;
    bounds["feasible"] = g.feasible;
    bounds["reason"] = g.reason;
    const Eigen::VectorXd initial = (g.U * (nominal.theta_hat0 - nominal.theta_star)).cwiseAbs();
    for (int i = 0; i < loop.n; ++i) {
      nlohmann::json ch;
      if (g.feasible) {
        nlohmann::json env = nlohmann::json::array();
        const int points = 600;
        for (int k = 0; k <= points; ++k) {
          const double t = g.D_M + (loop.horizon - g.D_M) * k / points;
          const double b = g.envelope(i, t, initial(i));
          if (std::isfinite(b)) env.push_back({t, b});
        }
        ch["envelope"] = env;
        ch["ultimate"] = g.Omega(i);
        if (g.refined_B) ch["refined"] = (*g.refined_B)(i);
      }
      bounds["channels"].push_back(ch);
    }
    j["bounds"] = bounds;
  }
  j["time"] = result.time;
  j["steps"] = result.steps;
  j["state_bytes"] = result.state_bytes;

  if (o.audit) {
    if (loop.kind == LoopKind::SampledSquare) {
      fmt::print("audit: the sampled-data loop is integrated exactly; no step to halve\n");
      j["audit_max_diff"] = 0.0;
    } else {
      // Compare at D_M + m·stride·dt: grid points of both runs (t = D_M + k·dt in each).
      ErrorTrace coarse, fine;
      coarse.origin = fine.origin = estimator_start(loop);
      coarse.spacing = fine.spacing = loop.dt * spec.simulation.stride;
      simulate(loop, nominal, coarse);
      LoopSpec half = loop;
      half.dt = 0.5 * loop.dt;
      const SimResult r2 = simulate(half, nominal, fine);
      const TraceDifference d = compare_traces(coarse, fine, loop.dt);
      if (d.matched == 0) throw std::logic_error("audit: the two runs share no time");
      const double diff = d.max_abs;
      fmt::print(
          "audit: max |theta_err(dt) - theta_err(dt/2)| = {:.3e} over {} times "
          "(dt/2 run: {})\n",
          diff, d.matched, to_string(r2.status));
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
    const std::string cmd = fmt::format("/usr/bin/python3 '{}' '{}' '{}' '{}'", script.string(),
                                        csv.string(), meta.string(), png.string());
    const int rc = std::system(cmd.c_str());
    if (rc != 0) {
      fmt::print(stderr, "esv simulate: plotting failed (status {})\n", rc);
      return 3;
    }
    fmt::print("plot: {}\n", png.string());
  }
  return result.status == SimStatus::Completed && !replay_failed ? 0 : 1;
}

}  // namespace

void add_simulate_command(CLI::App& app, int& exit_status) {
  auto o = std::make_shared<SimulateOptions>();
  auto* cmd = app.add_subcommand("simulate", "simulate the campaign's nominal case");
  cmd->add_option("file", o->file,
                  "campaign file (TOML); with --replay, default: the results folder's "
                  "campaign.toml");
  cmd->add_option("--out", o->out, "output folder (default: [output].dir or results/<name>)");
  cmd->add_option("--horizon", o->horizon, "simulated time T_end (s)");
  cmd->add_option("--stride", o->stride, "keep every N-th step in the trajectory");
  cmd->add_option("--epsilon", o->epsilon, "dither period (overrides the file)");
  cmd->add_option("--replay", o->replay,
                  "rerun a counterexample (counterexamples/case_<id>.json of `esv run`) instead "
                  "of the nominal case, judge it and write its trajectory")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--audit", o->audit, "rerun at half the step and print the largest change");
  cmd->add_flag("--plot", o->plot, "draw trajectory.png (matplotlib)");
  cmd->callback([o, &exit_status] { exit_status = run_simulate(*o); });
}

}  // namespace esv::cli
