// The loop's linear response to the measurement delay's variation ΔD, in steady state
// (docs/falsify.md "The computed worst ΔD"). ρ is tiny against the delays, so to first order
//   ϑ̃_i(t) = ϑ̃⁰_i(t) + ∫ G_i(t, s) ΔD(s) ds,
// ϑ̃⁰ the trajectory with ΔD = 0. In steady state the loop is periodic with the dither's
// common period T = ε, so G_i(t + T, s + T) = G_i(t, s).
//
// How G is computed: pulse responses of the full nonlinear loop. The period after a warm-up is
// cut into `bins` bins of profile time s; pulse j is ΔD = η on bin j and 0 elsewhere
// (η = kPulseHeight·ρ), simulated on the SIMD lanes at the campaign's step (base and pulses
// of one kernel class, so one code path), and
// δ_j(t) = (ϑ̃(pulse j)(t) - ϑ̃⁰(t)) ρ / η is the response to ΔD = ρ on the bin to first order
// (G integrated over the bin, times ρ). Why pulses and not an adjoint: they reuse the verified
// simulator as it is (its delays, its Hermite history, its jump splitting), so there is no
// second, linearised implementation to keep consistent with it; the cost is bins + 1
// simulations, which run in parallel. Why η << ρ: a pulse of height ρ is not in the linear
// regime on every bin (Example 3.2 with ten times its gains: on a bin where G is small the
// response per unit height of a ±ρ pulse differs by a factor 2.4 between the signs); at
// η = ρ / 1024 that part is ~1e-3 of it, while the difference of two runs that agree bit for bit
// before the pulse stays ~1e-12 of itself. tests/test_search_worst_delay.cpp checks both: the
// factor above 2 at ρ, and the superposition of pulses against the full loop.
//
// With t = s0 + m·dt + r·T (phase m of the period, r whole periods after the pulses' period):
//   first-order worst over every |ΔD| <= ρ:  l1_i(m)  = Σ_j Σ_r |δ_ij(s0 + m dt + r T)|
//     (by periodicity, Σ_r over later outputs of one pulse is Σ over earlier pulses at one output)
//   periodic response to ΔD = ρ on bin j of every period:  g_ij(m) = Σ_r δ_ij(s0 + m dt + r T)
// The sums stop at the horizon: `truncation` is what the last tenth of the periods held (the
// response decays with the loop; an estimate of what lies beyond), and `l1_half` is l1 on
// bins / 2 (pairs of bins merged): l1 - l1_half estimates what a finer binning would add.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/case.h"
#include "sim/batched_kernel.h"
#include "sim/loop_spec.h"
#include "sim/step_view.h"

namespace esv {

inline constexpr double kPulseHeight = 1.0 / 1024.0;  // η / ρ

struct LinearResponseSettings {
  int bins = 64;                  // ΔD bins per period (even, 2..DelayProfile::kMaxPieces)
  double warmup_fraction = 0.25;  // the pulses' period starts after this share of the horizon
  int threads = 1;
  // The batched implementation the pulses run on (null: default_batched_kernel()); the scalar
  // loop when `scalar` or n above kMaxBatchedDimension.
  const BatchedKernel* kernel = nullptr;
  bool scalar = false;
};

struct LinearResponse {
  int n = 0;
  int bins = 0;
  int phases = 0;                  // P: steps per period T
  double period = 0.0;             // T = ε (s)
  double dt = 0.0;                 // the step (s)
  double rho = 0.0;                // ρ
  double pulse_start = 0.0;        // s0: the pulses' period [s0, s0 + T), on the step grid
  std::int64_t periods_after = 0;  // whole periods from s0 to the horizon (the sums over r)
  // Indexed [i * phases + m]: ϑ̃⁰_i at phase m of the last whole period, and the figures above.
  std::vector<double> base, l1, l1_half, truncation;
  std::vector<double> periodic;  // g_ij(m) at [(i * phases + m) * bins + j]
  // max_m |ϑ̃⁰_i(m) in the last whole period - ϑ̃⁰_i(m) in the pulses' period| (per coordinate):
  // how far the base is from periodic where the kernel assumes it is.
  std::vector<double> periodicity_defect;
  std::int64_t simulations = 0;
  std::string kernel;  // what the pulses ran on ("avx512", ..., "scalar")

  double at(const std::vector<double>& v, int i, int m) const {
    return v[static_cast<std::size_t>(i * phases + m)];
  }
  double g(int i, int m, int j) const {
    return periodic[static_cast<std::size_t>((i * phases + m) * bins + j)];
  }
};

// The linear response at case c (its ΔD is ignored: the base is ΔD = 0) on `loop` (a
// campaign's CampaignContext::loop).
// Throws InputError for the sampled-data loop (no ΔD), for a step that does not divide ε, or
// for bins outside the range; std::runtime_error when a run diverges.
LinearResponse compute_linear_response(const LoopSpec& loop, const Case& c,
                                       const LinearResponseSettings& settings = {});

// ΔD on bin j of the pulses' period only (η there: amplitude kPulseHeight): a pieces profile
// whose period outlasts the horizon.
DelayProfileSpec pulse_profile(const LinearResponse& r, int j, double horizon);

// The periodic profile ρ·levels[j] on bin j of every period (levels in [-1, 1]), as pieces with
// runs of equal levels merged (at most bins pieces).
DelayProfileSpec periodic_bins_profile(const LinearResponse& r, const std::vector<double>& levels);
// The periodic pieces profile with breaks (fractions of the period in [0, 1), ascending; bin j
// starts at j / bins) and the levels after them: ΔD = ρ·levels[k] on [breaks[k], breaks[k+1]).
DelayProfileSpec periodic_profile(const LinearResponse& r, std::vector<double> breaks,
                                  std::vector<double> levels);

// ϑ̃_i at phase m of the last whole period of a run on a loop's grid ([i * phases + m]), and
// max |ϑ̃_i| over each whole period from D_M on ([period * n + i]): how settled the run is.
struct LastPeriodRecorder {
  int n = 0, phases = 0;
  double origin = 0.0, inv_dt = 0.0;
  std::int64_t first = 0;  // the step where the last whole period starts
  std::vector<double> values;
  std::vector<double> period_max;
  void operator()(const StepView& s);
};
LastPeriodRecorder last_period_recorder(const LoopSpec& loop, int phases);

}  // namespace esv
