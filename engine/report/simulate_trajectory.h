// What `esv simulate` computes: one case simulated on the campaign's loop into trajectory.csv with
// its largest ratio to the theorem's envelope, the case rerun at half the step (the step-halving
// error), and the content of trajectory.json.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "bounds/guarantee.h"
#include "core/campaign_spec.h"
#include "core/case.h"
#include "judge/case_result.h"
#include "sim/batched_kernel.h"
#include "sim/loop_spec.h"
#include "sim/step_view.h"

namespace esv {

// Largest |ϑ̃_i(t)| / B_i(t) over t >= D_M (B_i: the theorem's envelope), and the final |ϑ̃_i|.
struct EnvelopeRatio {
  const Guarantee* g = nullptr;
  Eigen::VectorXd initial_abs;
  double D_M = 0.0, worst = 0.0, worst_t = 0.0;
  Eigen::VectorXd last;
  void operator()(const StepView& v);
};

struct TrajectoryRun {
  SimResult result;
  std::int64_t rows = 0;   // written to the CSV
  EnvelopeRatio envelope;  // D_M and initial_abs always; the ratios when g is feasible
};

// Simulates `c` on `loop` with `kernel` (its lanes, one case in a batch of one, or the scalar
// loop) and writes every `stride`-th step from t = `from` on to `csv` (TrajectoryRecorder).
TrajectoryRun simulate_trajectory(const LoopSpec& loop, const Case& c, const Guarantee& g,
                                  std::ostream& csv, int stride, double from,
                                  const KernelChoice& kernel);

// The continuous loop's step-halving error of `c`: max |theta_err(dt) - theta_err(dt/2)| at
// D_M + m·spacing (grid points of both runs), over `matched` such times.
struct StepHalving {
  double max_diff = 0.0;
  std::int64_t matched = 0;
  SimStatus half_step_status = SimStatus::Completed;
};
StepHalving step_halving_error(const LoopSpec& loop, const Case& c, double spacing);

// trajectory.json without the optional kernel timing and audit: the campaign, the loop, the run,
// "figures" (what the command prints) and, with a guarantee, "bounds" (the envelope sampled).
nlohmann::json trajectory_json(const CampaignSpec& spec, const LoopSpec& loop, const Case& c,
                               const Guarantee& g, const TrajectoryRun& run,
                               const std::optional<CaseResult>& judged,
                               const std::string& kernel_name, std::optional<double> grid);

}  // namespace esv
