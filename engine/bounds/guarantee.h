// Guarantee: everything Theorems 1/2 and Corollaries 2/3 promise for one campaign file, computed
// by compute_guarantee (pure: no global state, safe to call from many threads).
//
// Coordinates: every per-channel vector is in ϑ = U θ (eq32a); *_theta fields are the θ-coordinate
// bounds of part (ii): B^θ_i = Σ_j |b_ji| B_j with U = [b_ij].
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "bounds/formula_inputs.h"
#include "bounds/refined_bound.h"
#include "core/campaign_spec.h"

namespace esv {

struct Guarantee {
  Theorem theorem = Theorem::Theorem1;
  FormulaVariant variant = FormulaVariant::Proof;
  int n = 0;
  FormulaInputs inputs;          // what the formulas read (ϑ-coordinates)
  Eigen::MatrixXd U;             // rows: eigenvectors of H̄ (identity for the corollaries)
  Eigen::VectorXd h_bar;         // h̄_i of channel i
  std::vector<int> pairing;      // channel i <-> θ_(pairing[i]) (0-based, core/diagonalisation.h)
  std::string channel_rule;      // how U was obtained ("plant.U", "channel_order = aligned", ...)
  std::string pairing_warning;   // non-empty: diagonal H̄, channels not θ's coordinates
  std::vector<int> multipliers;  // A1
  std::string epsilon_rule;      // A5 / eq85, or "any epsilon"

  double epsilon = 0.0;        // ε the bounds below are for
  std::string epsilon_source;  // "argument", "algorithm.epsilon", "algorithm.q", "epsilon*", ...
  std::optional<long long> q;  // ε = D̄_j/(q m_j) when A5 applies
  std::optional<double> eps_star;             // none: infeasible as ε -> 0
  std::optional<double> eps_star_admissible;  // largest admissible ε <= ε* (A5), when ε* exists

  bool feasible = false;  // the conditions hold at `epsilon` (then every bound below is valid)
  std::string reason;     // why not, when !feasible

  Eigen::VectorXd sigma0, sigma;  // σ̄0, σ̄ of the file
  double D_M = 0.0;
  Eigen::VectorXd delta;        // decay rate δ_i (|k| h_m for the corollaries)
  Eigen::VectorXd growth_rate;  // rate in Φ1/Φ2's exponentials (δ_i, or |k| h_M)
  Eigen::VectorXd D_iM, g, W, Omega, Phi1, Phi2;  // at `epsilon`, σ̄0, σ̄ (W: theorem form)
  Eigen::VectorXd Omega_theta;

  // Remark 3 at `epsilon` (only when feasible).
  std::optional<Eigen::VectorXd> refined_B, refined_B_theta;
  std::vector<RefinementStep> trace;
  std::string refinement_stop;

  // Remark 2 with ΔΩ_i = guarantee.finite_time_margin × Ω_i (0 in the file means 0.1).
  Eigen::VectorXd finite_time_T;

  std::vector<std::string> warnings;

  // Envelope B_i(t) of eq65a (Theorem 1), eq81 (Corollary 2), Theorem 2/Corollary 3 forms: bound
  // on |ϑ̃_i(t)| for a solution with |ϑ̃_i(D_M)| = initial_abs <= σ̄0_i. Before D_M the estimate is
  // frozen, so the first window's value applies. +inf when there is no guarantee (infeasible, or
  // initial_abs > σ̄0_i): never a made-up number.
  double envelope(int i, double t, double initial_abs) const;
  // Same in θ-coordinates: Σ_j |b_ji| B_j(t) with |ϑ̃_j(D_M)| = initial_abs(j).
  double envelope_theta(int i, double t, const Eigen::VectorXd& initial_abs) const;
  // Remark 2: |ϑ̃_i(t)| < Ω_i + ΔΩ_i for t >= T_i, with Ξ_i = σ̄0_i + 3 g_i. Never earlier than the
  // start of the third window, D_M + D_iM + ε, where that form of the bound begins.
  double finite_time(int i, double delta_omega) const;
};

// Main entry point. `epsilon` overrides the file's ε/q; `variant` overrides guarantee.variant.
// When neither the argument nor the file fixes ε, the bounds are evaluated at ε* (or the largest
// admissible ε <= ε* where A5 restricts ε). Throws InputError for a broken assumption.
Guarantee compute_guarantee(const CampaignSpec& spec, std::optional<double> epsilon = std::nullopt,
                            std::optional<FormulaVariant> variant = std::nullopt);

}  // namespace esv
