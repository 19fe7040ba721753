// LoopSpec: everything the simulator needs about the ES loop, resolved (ε chosen, U computed,
// step fixed). Built from a CampaignSpec and the ε at which to run (the bounds engine picks ε
// from q or ε*; the simulator does not). Notation: docs/theory.md §1.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "core/campaign_spec.h"
#include "core/case.h"

namespace esv {

enum class LoopKind {
  ContinuousSine,  // Section 3: Theorem 1, Corollary 2 (sine dither, output delay D + ΔD(t))
  SampledSquare,   // Section 4: Theorem 2, Corollary 3 (square dither, samples every ε/2^n)
};

struct LoopSpec {
  LoopKind kind = LoopKind::ContinuousSine;
  int n = 0;
  // Corollary 2: S(t) = a sin(ω(t + D^in + D)) (the phase shift replaces Lemma 2).
  bool phase_shifted = false;
  double epsilon = 0.0;          // dither period ε; ω_i = 2π i/ε (eq34a), l_i = 2^(i-1) (eq93)
  Eigen::MatrixXd U;             // ϑ = U θ (eq32a), θ = θ̂ + U^T S
  Eigen::VectorXd gains;         // k_i
  Eigen::VectorXd amplitudes;    // a_i
  double output_delay = 0.0;     // D (continuous); 0 for sampled
  Eigen::VectorXd input_delays;  // D_i^in (continuous) or D_i (sampled)
  double rho = 0.0;              // ρ = μ ε (eq21a)
  double dt = 0.0;               // continuous: integration step; sampled: unused (exact)
  // The step a switching ΔD's "min_dwell = 0" (one step) refers to. make_loop_spec sets it to
  // dt; an audit that halves dt keeps it, so both runs see the same ΔD(t). 0 = use dt.
  double dwell_step = 0.0;
  double horizon = 0.0;  // simulate t ∈ [0, horizon]
  double blowup = 1e6;   // |θ̂| beyond this: diverged
  std::string file;      // for error messages
};

// Resolves spec at the given ε (finite, > 0). dt: spec.simulation.dt, else the fastest dither
// period / steps_per_period (continuous: ε/(n·spp)). Throws InputError on a bad spec.
LoopSpec make_loop_spec(const CampaignSpec& spec, double epsilon);

// The campaign's nominal case ([simulation]): θ*, Q*, H (default H̄), θ̂0, ΔD profile.
Case nominal_case(const CampaignSpec& spec);

// Throws InputError if loop or c cannot be simulated: a_i = 0, non-positive horizon, dt not
// below the smallest delay (D - ρ + min D_i^in), dimension mismatch, non-finite values.
void validate(const LoopSpec& loop, const Case& c);

// D_M: where the estimator switches on. Continuous: max D_i^in + D + ρ (eq67); sampled: max D_i.
double estimator_start(const LoopSpec& loop);

// Smallest delay any stage of a continuous step reads through: min D_i^in + D - ρ.
double smallest_delay(const LoopSpec& loop);

// Channel j of a continuous loop sees y_j(t) = y(t - D_j^in), y the measured output (eq1 with
// its delay D + ΔD): one function of the profile time for every channel. Where the input delays
// differ from the shortest (channel `first`) by whole half steps (lag[j] of them, to a few ulps
// of the horizon: the stage times' own rounding), y can be evaluated once per half step
// and shared (the batched kernel's outputs ring); else shared is false. n = 1: never shared.
struct SharedOutput {
  bool shared = false;
  int first = 0;
  std::vector<std::int64_t> lag;  // per channel, in half steps (0 for first)
  std::int64_t deepest = 0;       // max of lag
  std::int64_t slots = 0;         // the ring's length: the least power of two > deepest
};
SharedOutput shared_output(const LoopSpec& loop);

// U is exactly the identity (every diagonal H̄): then ϑ̃ = θ̃ and U^T v = v bit for bit for
// finite values (1 x + 0 y = x), which the batched kernels use to skip those products.
inline bool u_is_identity(const LoopSpec& loop) {
  if (loop.U.rows() != loop.U.cols()) return false;
  for (Eigen::Index i = 0; i < loop.U.rows(); ++i)
    for (Eigen::Index j = 0; j < loop.U.cols(); ++j)
      if (loop.U(i, j) != (i == j ? 1.0 : 0.0)) return false;
  return true;
}

// The sampled loop's sample period ε / 2^n.
inline double sample_period(const LoopSpec& loop) {
  return loop.epsilon / static_cast<double>(1 << loop.n);
}

}  // namespace esv
