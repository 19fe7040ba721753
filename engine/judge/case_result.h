// CaseResult: what one case of a campaign produced, and judge_case(): the verdict from the
// checks' records and the analytic guarantee.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/campaign_spec.h"
#include "core/case.h"
#include "judge/asymptotic_amplitude.h"
#include "judge/checks.h"

namespace esv {

enum class CaseStatus { Pass, Violation, Diverged, Inconclusive, OutsideAssumptions };
const char* to_string(
    CaseStatus s);  // pass, violation, diverged, inconclusive, outside-assumptions
std::optional<CaseStatus> parse_case_status(const std::string& s);

struct CaseResult {
  std::int64_t id = -1;
  Case drawn;  // the sampled truth (θ*, Q*, H, θ̂0, ΔD(t), tag); filled by the runner
  CaseStatus status = CaseStatus::Inconclusive;
  // Envelope (ϑ-coordinates, from D_M on) and part (ii)'s θ box.
  double worst_ratio = NAN;   // max |ϑ̃_i| / B_i(t); >= 1 is a violation
  int worst_coordinate = -1;  // 0-based
  double worst_time = NAN;
  double worst_theta_ratio = NAN;
  double min_margin = NAN;  // min over t, i of B_i(t) - |ϑ̃_i(t)| (and of the tail margins)
  // Per coordinate i (length n).
  std::vector<double> tail_max;              // max |ϑ̃_i| over [T_i, T_end]
  std::vector<double> omega;                 // Ω_i (Θ_i), scaled by checks.bound_scale
  std::vector<double> tail_bound;            // Ω_i + ΔΩ_i: Remark 2's bound for t >= T_i, scaled
  std::vector<double> refined_ub;            // Remark 3's B_i (NaN if not computed), scaled
  std::vector<double> conservatism;          // Ω_i / tail_max_i
  std::vector<double> conservatism_refined;  // refined_ub_i / tail_max_i
  std::vector<double> decay_rate;            // fitted empirical rate (1/s)
  std::vector<double> delta;                 // δ_i, the theorem's rate
  // Asymptotic amplitude (judge/asymptotic_amplitude.h): A_i = lim sup |ϑ̃_i|, NaN unless converged.
  std::vector<double> amplitude;
  std::vector<double> refined_over_amplitude;  // refined_ub_i / A_i
  std::vector<double> omega_over_amplitude;    // Ω_i / A_i
  std::vector<AmplitudeStatus> amplitude_status;
  double audit_error = NAN;  // max |ϑ̃(dt) - ϑ̃(dt/2)| of the audit rerun; NaN = not audited
  std::string note;          // why (outside assumptions, inconclusive, diverged), free text
};

// A result with every figure NaN, sized for dimension n, for `c` (its id and drawn truth).
CaseResult blank_case_result(const Case& c, int n);

// The analytic side of one campaign, from the bounds engine (unscaled; judge_case applies
// checks.bound_scale). All vectors have length n; refined_ub may be empty.
struct GuaranteeFigures {
  std::vector<double> delta;       // δ_i
  std::vector<double> omega;       // Ω_i (Theorem 1 / Cor 2) or Θ_i (Theorem 2 / Cor 3)
  std::vector<double> tail_bound;  // Ω_i + ΔΩ_i, valid for t >= T_i (Remark 2)
  std::vector<double> tail_start;  // T_i
  std::vector<double> refined_ub;  // Remark 3 refined B_i, or empty
  double dither_period = 0.0;      // the slowest dither period (ε): for the amplitude's window
};

// What the simulator reports beside the observers.
struct SimulationOutcome {
  bool diverged = false;     // |θ̂| passed simulation.blowup, or the state became non-finite
  double audit_error = NAN;  // NaN when the case was not audited
  std::string note;
};

// Verdict, in this order:
//   diverged                     -> Diverged
//   envelope ratio >= 1, θ-box ratio >= 1, non-finite error, or tail_max_i >= tail_bound_i
//                                -> Violation (the theorem's bounds are strict: |ϑ̃| < B)
//   a tail with no step          -> Inconclusive (horizon shorter than T_i)
//   audit_error > audit_tolerance · min margin -> Inconclusive (numerical error not small next
//                                   to the margin, so "pass" would not be earned)
//   otherwise                    -> Pass.
// The asymptotic amplitude is a figure, not part of the verdict: its window follows from
// g.dither_period, the case's slowest ΔD period and δ_i (judge/asymptotic_amplitude.h).
CaseResult judge_case(const Case& c, const GuaranteeFigures& g, const EnvelopeRecord& envelope,
                      const TailMax& tail, const DecayFit& decay, const SimulationOutcome& sim,
                      const CheckSpec& checks);

}  // namespace esv
