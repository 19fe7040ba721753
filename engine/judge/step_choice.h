// steps_per_period = "auto": the coarsest integration step whose measured step-halving error is at
// most kAutoStepFraction of the smallest margin on a pilot — the campaign's nominal case and its
// first kAutoPilotCases drawn cases (the nominal case alone, with its smooth ΔD, said 4 steps per
// period where a drawn case with a fast ΔD had 12% of its margin as error) — chosen once before the
// run (prepare_campaign) and written into the results. The per-case dt/2 audit still guards every
// verdict: an audited case whose error is not small next to its own margin is inconclusive,
// never pass.
#pragma once

#include <cstdint>
#include <vector>

#include "core/campaign_spec.h"

namespace esv {

// The stated fraction: the nominal case's dt-vs-dt/2 error must be <= 1% of its smallest margin,
// ten times below the default audit_tolerance (0.1), so that the cases around the nominal one
// keep room before their own audit calls them inconclusive.
inline constexpr double kAutoStepFraction = 0.01;
// The candidates: 4, 8, 16, ... up to this (the finest auto takes; 4 is the least validate()
// accepts, dt <= ε/(4n)).
inline constexpr int kAutoStepsMax = 4096;
inline constexpr int kAutoPilotCases = 32;  // ids 0..31 (those inside the hypothesis)

struct StepTrial {
  int steps_per_period = 0;
  double dt = 0.0;
  // Of the pilot case with the largest error / margin: max |ϑ̃(dt) - ϑ̃(dt/2)| (inf: diverged) and
  // its smallest margin (min B - |ϑ̃|, tail bound - tail max); worst_case its id (-1: nominal).
  double error = 0.0;
  double margin = 0.0;
  std::int64_t worst_case = -1;
  int pilot_cases = 0;
  bool accepted = false;
};

struct StepChoice {
  int steps_per_period = 0;  // the chosen one
  double dt = 0.0;
  double error = 0.0, margin = 0.0;  // of the accepted trial's worst pilot case
  std::int64_t worst_case = -1;
  int pilot_cases = 0;
  double fraction = kAutoStepFraction;
  std::vector<StepTrial> trials;  // in the order tried (coarsest first), the last accepted
};

// For a campaign with simulation.auto_steps on the continuous loop: tries 4, 8, ... steps per
// period on the pilot (the nominal case: simulation.theta_star, Q_star, H, theta_hat0, delay; and
// the drawn cases 0..kAutoPilotCases-1 inside the hypothesis; each with its dt/2 rerun: the nominal
// case on the scalar loop, the drawn ones in the widest kernel's lanes) and returns the first whose
// error <= fraction · margin on every pilot case with a positive margin. A step that validate()
// refuses (not below the smallest delay) is skipped. Throws InputError (file,
// simulation.steps_per_period, reason) when the nominal case is outside the hypothesis or has no
// positive margin, or when no candidate passes. fraction: kAutoStepFraction (a test plants a larger
// one to show the audit still guards).
StepChoice choose_steps(const CampaignSpec& spec, double fraction = kAutoStepFraction);

}  // namespace esv
