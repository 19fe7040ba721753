// The set Theorems 1/2 and Corollaries 2/3 quantify over, as a map from the unit box [0, 1]^d
// onto cases that lie inside the assumptions BY CONSTRUCTION: every point of the box
// is a case the theorem covers, and every case the search may report is one of them.
//
//   θ*      lo + u (hi - lo)                                   (A2)
//   Q*      Q_M (2u - 1)                                       (A3; absent when Q_M = 0)
//   ΔH      V diag(λ) V^T, λ_j = κ (2u - 1)(1 - 1e-12), V a product of Givens rotations of
//           angles π u: symmetric, ||ΔH||_2 = max |λ_j| <= κ   (A4; absent when κ = 0)
//   h       h_m + u (h_M - h_m), sign of the extremum          (Corollaries 2/3)
//   θ̂0      θ* + U^T (σ̄0 ∘ (2u - 1)(1 - 1e-12)): |ϑ̃_i(D_M)| <= σ̄0_i   (eq65a; θ̂ frozen to D_M)
//   ΔD(t)   |ΔD| <= ρ, one family per point (continuous loops only; the sampled loop has none):
//     multisine  ρ Σ_k c_k sin(ν_k t + φ_k), k < kSines, c = (2u - 1) / max(1, Σ|2u - 1|);
//     bangbang   ±ρ periodic: frequency ν, duty in [0.05, 0.95], phase;
//     switching  kSwitches free switching times in [0, T_end] and kSwitches + 1 free levels in
//                [-ρ, ρ] (held-constant pieces; ±ρ where the search pushes them, bang-bang).
//   A frequency takes two coordinates (u_a, u_b): for u_a < 0.7 a dither resonance ω_r (each
//   ω_i, 2ω_i, 3ω_i, ω_i ± ω_j: sampler.h dither_resonances, plus 3ω_i) picked by u_a, exactly
//   locked for |u_b - 0.5| <= 1/4 and detuned by up to ±2% (quadratically) beyond; else
//   log-uniform in [2π / T_end, 4 max ω_r] with u_b. Why locked on a set of positive measure: a
//   ΔD at ω_i or 3ω_i in the right phase biases channel i's gradient estimate by a constant
//   (the dither's sin(2ω_i t) sin(ω_i t) product has a mean against cos(ω_i t) and cos(3ω_i t)),
//   which the loop integrates to an offset ~ a_i ω_i ρ / 4, more than an order of magnitude above
//   ΔD = ρ sin t; detuned by Δν > δ_i the offset beats and averages out. The peak is only δ_i /
//   ω_i wide in relative frequency (~1e-4): a continuous detuning would make it a needle.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "bounds/guarantee.h"
#include "core/campaign_spec.h"
#include "core/case.h"

namespace esv {

enum class DelayFamily { None, MultiSine, BangBang, Switching };
const char* to_string(DelayFamily f);

class SearchSpace {
 public:
  static constexpr int kSines = 3;
  static constexpr int kSwitches = 6;
  // horizon: the simulation's T_end; rho: ρ (0: no ΔD family, e.g. the sampled-data loop).
  SearchSpace(const CampaignSpec& spec, const Guarantee& g, double horizon, double rho);

  // The families a search may use (one when ρ = 0: None).
  const std::vector<DelayFamily>& families() const { return families_; }
  // Coordinates of a point with ΔD family f.
  int dimension(DelayFamily f) const;
  // The case of point u in [0, 1]^dimension(f) (values outside are clamped into the box).
  Case decode(std::span<const double> u, DelayFamily f, std::int64_t id) const;

 private:
  double frequency(double ua, double ub) const;
  int plant_dims_ = 0;
  int n_ = 0;
  CampaignSpec spec_;
  Eigen::MatrixXd U_;
  Eigen::VectorXd sigma0_;
  double horizon_, rho_;
  std::vector<double> resonances_;
  double nu_lo_ = 0, nu_hi_ = 0;
  std::vector<DelayFamily> families_;
};

// Why case c lies outside what the theorem assumes of campaign spec (A2-A4, |ΔD| <= ρ,
// |ϑ̃(D_M)| <= σ̄0), checked independently of SearchSpace (for its test); nullopt inside.
std::optional<std::string> outside_theorem(const CampaignSpec& spec, const Guarantee& g,
                                           const Case& c, double rho, double horizon);

}  // namespace esv
