// The worst ΔD computed from the linear response (search/linear_response.h), and the two-sided
// bracket of the worst asymptotic amplitude over every |ΔD| <= ρ at one case (docs/falsify.md
// "The computed worst ΔD").
//
// Per coordinate i, with the phase m* = argmax_m |ϑ̃⁰_i(m)| + Σ_j |g_ij(m)| (the periodic worst)
// and σ = sign ϑ̃⁰_i(m*):
//   ΔD*_i    ρ σ sign(g_i(m*, s)): the maximiser of the first-order effect at m* (bang-bang: a
//            linear functional's maximiser over the L∞ ball), its switches at the zeros of g
//            interpolated between bin centres, then each moved within a bin by a small CMA-ES
//            on the full loop (the second-order part); a periodic pieces profile with
//            |ΔD*_i| <= ρ, i.e. a case of the assumed set;
//   lower    A_i of ΔD*_i simulated in the full nonlinear loop: judged as `esv run` judges
//            (judge/asymptotic_amplitude.h) when that converges, else its last period's max
//            once settled (a centred start leaves only the switch-on transient, and the
//            theorem's δ_i, which the estimator's convergence test uses, can be far slower than
//            the loop): reality reaches it;
//   upper    max_m (|ϑ̃⁰_i(m)| + l1_i(m) + (l1_i - l1_half_i)(m) + truncation_i(m)) + R2_i: the
//            first-order worst over every |ΔD| <= ρ, periodic or not, plus the estimated
//            binning and horizon remainders and the second-order remainder
//            R2_i = max(e_i(ρ), e_i(2ρ) / 4), e_i(λ) = max_m |ϑ̃_i(λ ΔD*_i)(m) - ϑ̃⁰_i(m) - λ L_i(m)|
//            the measured departure from the first-order prediction L_i along ΔD*_i, at ρ and
//            at 2ρ (quadratic: e(2ρ) / 4 = e(ρ)).
// The upper end is a first-order estimate with estimated remainders, not a proof: the report
// says so. The simulated figures come with their step-halving difference.
#pragma once

#include <vector>

#include "core/case.h"
#include "judge/case_result.h"
#include "judge/evaluate_case.h"
#include "search/linear_response.h"

namespace esv {

struct CoordinateBracket {
  int coordinate = 0;
  int phase = 0;              // m*
  DelayProfileSpec computed;  // ρ σ sign(g_i(m*, ·)), switches interpolated between bins
  DelayProfileSpec worst;     // ΔD*_i: `computed` with its switching times polished
                              // (amplitude 1: |ΔD| <= ρ)
  int switches = 0;           // jumps of ΔD*_i per period
  double base = NAN;          // max_m |ϑ̃⁰_i(m)|: A_i at ΔD = 0
  double predicted = NAN;     // first-order A_i of ΔD*_i: max_m |ϑ̃⁰_i(m) + L_i(m)|
  double first_order = NAN;   // max_m (|ϑ̃⁰_i| + l1_i)
  double binning = NAN;       // max_m (l1_i - l1_half_i)
  double truncation = NAN;    // max_m truncation_i
  double second_order = NAN;  // R2_i
  double simulated = NAN;     // ΔD*_i's last-period max |ϑ̃_i| (full loop)
  double step_error = NAN;    // |simulated at dt - simulated at dt/2|
  // |last period's max - the max an eighth of the run earlier| / simulated: what is left of the
  // transient; settled when <= kSettled.
  double settle_change = NAN;
  bool settled = false;
  AmplitudeStatus judged_status = AmplitudeStatus::None;  // `esv run`'s estimator on ΔD*_i
  double judged = NAN;                                    // its A_i (NaN unless converged)
  // The lower end: the judged A_i when converged, else the settled last-period max (NaN when
  // neither: then the bracket has no lower end).
  double lower = NAN;
  double upper = NAN;
  double bound = NAN;                                   // refined UB_i (Ω_i without one)
  double width() const { return upper / lower - 1.0; }  // relative gap of the bracket
};

inline constexpr double kSettled = 1e-3;

struct WorstDelayBracket {
  Case at;  // the plant (θ*, Q*, H; θ̂0 = θ*, ΔD = 0)
  LinearResponse response;
  std::vector<CoordinateBracket> coordinates;
  std::vector<CaseResult> judged;  // ΔD*_i's judged rows, per coordinate
  std::int64_t polish_simulations = 0;
  std::int64_t simulations = 0;  // all of them, the response's and the polish's included
};

// The periodic worst phase m* of coordinate i: argmax_m |ϑ̃⁰_i(m)| + Σ_j |g_ij(m)|.
int worst_phase(const LinearResponse& r, int i);
// ρ σ sign(g_i(m*, ·)) with its switches at the zeros of g interpolated between bin centres
// (sigma = ±1; bins alone would put every switch on a bin edge, up to half a bin away).
DelayProfileSpec worst_delay_profile(const LinearResponse& r, int i, int phase, double sigma);

// The bracket at case c's plant (θ*, Q*, H): the response from θ̂0 = θ*, the runs of ΔD*_i from
// the response's prediction of their steady state (the lim sup does not depend on the start;
// these starts leave the least transient). Throws as compute_linear_response.
// polish: runs of the local search over ΔD*_i's switching times per coordinate (0: none).
// remainders = false: no polish, no runs at 2ρ and dt/2 (second_order, step_error NaN; upper
// without R2): the bilevel search's cheap inner step.
WorstDelayBracket worst_delay_bracket(const CampaignContext& ctx, const Case& c,
                                      const LinearResponseSettings& settings = {},
                                      bool remainders = true, int polish = 48);

}  // namespace esv
