// One sampled case of a map point: simulated through the engine (sim/simulate.h) whether or not
// the theorem certifies the point, and classified by its tail (TailWindows, tail_windows.h).
//
// Classification, per channel i, with e0_i = |ϑ̃_i(D_M)| (θ̂ is frozen until D_M, so
// ϑ̃(D_M) = U(θ̂0 - θ*)), m1_i, m2_i the previous and last window maxima, σ̄_i the a priori box
// and g = kGrowthTolerance; the first rule that matches wins:
//   diverged   the simulator stopped (|θ̂| > simulation.blowup), a non-finite error, or some
//              channel grows: m2_i > (1 + g) m1_i and m2_i > e0_i;
//   left_box   some channel ends outside the a priori box: m2_i >= σ̄_i;
//   undecided  some channel grows but is still below its start: m2_i > (1 + g) m1_i, m2_i <= e0_i
//              (the horizon is too short to tell);
//   converged  otherwise: every channel's last-window peak is no more than (1 + g) times the
//              previous one's (decaying, or a steady ripple of the dither) and inside the box.
// An exponential mode e^(λt) is called growing once e^(λw) > 1 + g: with w the window, the
// classification cannot resolve λ < ln(1 + g)/w (a frontier a little beyond the true one).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/campaign_spec.h"
#include "core/case.h"
#include "sim/batched_kernel.h"
#include "sim/loop_spec.h"

namespace esv::map {

inline constexpr double kGrowthTolerance = 0.05;

enum class CaseOutcome { Converged, Diverged, LeftBox, Undecided };
const char* to_string(CaseOutcome o);

struct MapCaseResult {
  CaseOutcome outcome = CaseOutcome::Converged;
  double tail = 0.0;            // max_i m2_i: the worst |ϑ̃_i| over the last window
  double tail_ratio = 0.0;      // max_i m2_i / m1_i (> 1: growing)
  double peak = 0.0;            // max_i max_{t >= D_M} |ϑ̃_i|
  bool box_exit = false;        // some |ϑ̃_i(t)| >= σ̄_i after D_M (even if it came back)
  bool outside_sigma0 = false;  // e0_i > σ̄0_i: outside eq65a's hypothesis
  // The tail is stationary: on every channel m2_i >= m1_i / (1 + g) (no longer decaying by more
  // than the tolerance), so `tail` estimates the asymptotic amplitude, not a transient.
  bool settled = false;
};

// Inputs of classify_case, so that the rule can be tested without a simulation.
struct TailFigures {
  bool blew_up = false;
  bool nonfinite = false;
  std::vector<double> initial, previous, last, peak;  // e0, m1, m2, peak per channel
};
MapCaseResult classify_case(const TailFigures& f, const Eigen::VectorXd& sigma);

// Simulates case `c` of the point's campaign `spec` on `loop` and classifies it.
MapCaseResult evaluate_map_case(const CampaignSpec& spec, const LoopSpec& loop, const Case& c);

// The same for cases of one point at once, in the SIMD lanes of `kernel` (sim/batched_kernel.h):
// results[c] for cases[c], equal to evaluate_map_case's to rounding. For bitwise reproducible
// rows, the caller batches cases of one batched_kernel_class in a fixed order.
std::vector<MapCaseResult> evaluate_map_cases(const CampaignSpec& spec, const LoopSpec& loop,
                                              std::span<const Case> cases,
                                              const BatchedKernel& kernel);

}  // namespace esv::map
