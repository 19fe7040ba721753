#include "report/simulate_trajectory.h"

#include <cmath>
#include <limits>
#include <ostream>
#include <span>
#include <stdexcept>
#include <vector>

#include "results/json_number.h"
#include "sim/batched_simulate.h"
#include "sim/simulate.h"
#include "sim/trajectory_recorder.h"

namespace esv {

namespace {

// What one simulation feeds: the CSV recorder (from `from` on) and, with a guarantee, the envelope.
struct TrajectorySink {
  static constexpr bool needs_output = true;  // the CSV has y
  TrajectoryRecorder* recorder = nullptr;
  EnvelopeRatio* envelope = nullptr;
  double from = -std::numeric_limits<double>::infinity();
  void operator()(const StepView& v) {
    if (v.t >= from) (*recorder)(v);
    if (envelope) (*envelope)(v);
  }
};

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

}  // namespace

void EnvelopeRatio::operator()(const StepView& v) {
  last = Eigen::Map<const Eigen::VectorXd>(v.vartheta_err.data(),
                                           static_cast<Eigen::Index>(v.vartheta_err.size()))
             .cwiseAbs();
  if (v.t < D_M) return;
  for (int i = 0; i < g->n; ++i) {
    const double r = std::abs(v.vartheta_err[i]) / g->envelope(i, v.t, initial_abs(i));
    if (r > worst) {
      worst = r;
      worst_t = v.t;
    }
  }
}

TrajectoryRun simulate_trajectory(const LoopSpec& loop, const Case& c, const Guarantee& g,
                                  std::ostream& csv, int stride, double from,
                                  const KernelChoice& kernel) {
  TrajectoryRun run;
  run.envelope.g = &g;
  run.envelope.D_M = estimator_start(loop);
  run.envelope.initial_abs = (g.U * (c.theta_hat0 - c.theta_star)).cwiseAbs();
  TrajectoryRecorder recorder(csv, loop.n, stride);
  TrajectorySink sink{&recorder, g.feasible ? &run.envelope : nullptr, from};
  if (kernel.batched) {
    // The lanes kernel (one case in a batch of one), so that the trajectory compared with a
    // reference is the one the timed kernel computes.
    std::vector<TrajectorySink> sinks{sink};
    run.result = simulate_batched(loop, std::span<const Case>(&c, 1),
                                  std::span<TrajectorySink>(sinks), kernel.batched)
                     .front();
  } else {
    run.result = simulate(loop, c, sink);
  }
  run.rows = recorder.rows();
  return run;
}

StepHalving step_halving_error(const LoopSpec& loop, const Case& c, double spacing) {
  ErrorTrace coarse, fine;
  coarse.origin = fine.origin = estimator_start(loop);
  coarse.spacing = fine.spacing = spacing;
  simulate(loop, c, coarse);
  LoopSpec half = loop;
  half.dt = 0.5 * loop.dt;
  const SimResult r2 = simulate(half, c, fine);
  const TraceDifference d = compare_traces(coarse, fine, loop.dt);
  if (d.matched == 0) throw std::logic_error("audit: the two runs share no time");
  return {d.max_abs, static_cast<std::int64_t>(d.matched), r2.status};
}

nlohmann::json trajectory_json(const CampaignSpec& spec, const LoopSpec& loop, const Case& c,
                               const Guarantee& g, const TrajectoryRun& run,
                               const std::optional<CaseResult>& judged,
                               const std::string& kernel_name, std::optional<double> grid) {
  const EnvelopeRatio& env = run.envelope;
  const SimResult& result = run.result;
  // The figures the command prints, for readers of trajectory.json (the Python module's simulate).
  nlohmann::json figures;
  figures["status"] = to_string(result.status);
  if (g.feasible) {
    figures["max_envelope_ratio"] = env.worst;
    figures["max_envelope_ratio_at"] = env.worst_t;
  }
  nlohmann::json per = nlohmann::json::array();
  for (int i = 0; i < loop.n; ++i) {
    nlohmann::json ch;
    if (g.feasible) {
      ch["final_abs_vartheta_err"] = json_number(env.last.size() == g.n ? env.last(i) : NAN);
      ch["Omega"] = json_number(g.Omega(i));
      if (g.refined_B) ch["refined_B"] = json_number((*g.refined_B)(i));
    }
    if (judged && i < static_cast<int>(judged->amplitude_status.size())) {
      ch["amplitude_status"] = to_string(judged->amplitude_status[i]);
      ch["amplitude"] = json_number(
          judged->amplitude_status[i] == AmplitudeStatus::Converged ? judged->amplitude[i] : NAN);
    }
    per.push_back(ch);
  }
  figures["channels"] = per;

  nlohmann::json j;
  j["campaign"] = spec.name;
  j["figures"] = figures;
  j["theorem"] = to_string(spec.guarantee.theorem);
  j["loop"] = loop.kind == LoopKind::SampledSquare ? "sampled" : "continuous";
  j["n"] = loop.n;
  j["epsilon"] = loop.epsilon;
  j["dt"] = loop.dt;
  j["rho"] = loop.rho;
  j["D_M"] = estimator_start(loop);
  j["horizon"] = loop.horizon;
  j["theta_star"] = to_json(c.theta_star);
  j["U"] = to_json(loop.U);
  j["delay_profile"] = to_string(c.delay.kind);
  j["status"] = to_string(result.status);
  j["time"] = result.time;
  j["steps"] = result.steps;
  j["state_bytes"] = result.state_bytes;
  j["kernel"] = kernel_name;
  j["steps_per_period"] = spec.simulation.steps_per_period;
  j["stride"] = spec.simulation.stride;
  if (grid) j["grid"] = *grid;
  if (g.feasible) {
    nlohmann::json channels = nlohmann::json::array();
    for (int i = 0; i < g.n; ++i) {
      nlohmann::json env_pts = nlohmann::json::array();
      const int samples = 800;
      for (int s = 0; s <= samples; ++s) {
        const double t = env.D_M + (loop.horizon - env.D_M) * s / samples;
        env_pts.push_back({t, g.envelope(i, t, env.initial_abs(i))});
      }
      nlohmann::json ch;
      ch["envelope"] = env_pts;
      ch["ultimate"] = g.Omega(i);
      if (g.refined_B) ch["refined"] = (*g.refined_B)(i);
      channels.push_back(ch);
    }
    j["bounds"] = {{"channels", channels}, {"max_envelope_ratio", env.worst}};
  }
  return j;
}

}  // namespace esv
