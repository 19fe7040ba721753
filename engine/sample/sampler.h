// Sampler: case id -> the true plant and ΔD(t) of that case, drawn inside the campaign's assumed
// bounds (A2-A4, |ΔD| <= ρ). A pure function of (spec, id, ε): any case can be recomputed alone,
// on any thread, in any split of the range.
//
// Case ids 0 .. E-1 are the extreme cases (when sampling.include_extremes): the full factorial of
//   θ* at each corner of the A2 box                        (2^n levels, bit i of c: 0 = lo, 1 = hi)
//   Q* at -Q_M and +Q_M                                    (2 levels; 1 when Q_M = 0: Q* = 0)
//   curvature: theorems: ΔH eigenvalues at ±κ             (2^n sign patterns; 1 when κ = 0)
//              corollaries: |h| at h_m and h_M            (2 levels; 1 when h_m = h_M)
// in mixed radix id = c + 2^n (q + Q_levels * k). If sampling.cases < E only the first `cases`
// extremes run. Their ΔH eigenvectors and ΔD(t) profile are drawn as for a random case.
// Ids E .. N-1 are random cases: every scalar uniform (plain Monte Carlo), or Latin hypercube
// over the N-E random cases (one Feistel permutation per scalar dimension; see permutation.h).
//
// ΔH = V diag(λ) V^T with V Haar-distributed (QR of a Gaussian matrix, signs fixed by diag(R) > 0)
// and λ_j uniform in [-κ, κ], so ||ΔH||_2 = max|λ_j| <= κ (A4). 1-D corollaries: H = [[±h]],
// |h| uniform in [h_m, h_M], sign from plant.extremum.
// ΔD(t): a family drawn uniformly from sampling.profiles (empty: the nominal simulation.delay for
// every case), with its parameters drawn too (see draw_delay_profile in sampler.cpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/campaign_spec.h"
#include "core/case.h"

namespace esv {

struct ExtremeCaseCounts {
  std::int64_t corners = 1;           // θ* corners
  std::int64_t q_levels = 1;          // Q* ends
  std::int64_t curvature_levels = 1;  // ΔH eigenvalue sign patterns, or h_m/h_M
  std::int64_t total() const { return corners * q_levels * curvature_levels; }
};

// The factorial above; all ones (total 1) is never returned when include_extremes is false:
// then extreme_case_count() is 0.
ExtremeCaseCounts extreme_case_levels(const CampaignSpec& spec);
// Number of ids (from 0) that are extreme cases: min(levels.total(), sampling.cases), or 0.
std::int64_t extreme_case_count(const CampaignSpec& spec);

// Case `id` in [0, sampling.cases) of the campaign, at dither period ε (needed for the ΔD(t)
// frequencies near the dither's). θ̂0 = simulation.theta_hat0. Throws std::out_of_range for an id
// outside the campaign and std::invalid_argument for ε <= 0.
Case draw_case(const CampaignSpec& spec, std::int64_t id, double epsilon);

// Why a drawn case lies outside the theorem's assumptions (H = H̄ + ΔH not definite with the sign
// of H̄, or h = 0), or nullopt when it is covered. Such cases are counted, never checked.
std::optional<std::string> assumption_violation(const CampaignSpec& spec, const Case& c);

// Dither frequencies and their interactions, rad/s, ascending, duplicates removed:
// ω_i, 2ω_i, ω_i + ω_j, |ω_i - ω_j| (i < j); ω_i = 2π l_i/ε with l_i = i (sine dither, eq55) or
// 2^(i-1) (square dither, eq93). 1-D: ω = 2π/ε and 2ω.
std::vector<double> dither_resonances(const CampaignSpec& spec, double epsilon);

// Whether case `id` is in the audit subset (rerun at half the step): a pure draw with
// probability checks.audit_fraction.
bool is_audited(const CampaignSpec& spec, std::int64_t id);

}  // namespace esv
