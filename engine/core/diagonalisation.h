// Diagonalisation of the nominal Hessian (eq32a): U H̄ U^T = diag(h̄_1..h̄_n), U orthogonal,
// ϑ = U θ. Channel i is row i of U (docs/theory.md §1): k_i, a_i, D_i^in, σ̄0_i, σ̄_i, ω_i belong to
// it, so the order of U's rows is part of the design. Every part of esv (bounds, simulator,
// sampler) takes U from plant_diagonalisation(), so they all pair channels the same way.
//
// Rules, without an explicit plant.U:
// - diagonal H̄ (off-diagonal entries within 1e-12 of the largest |entry|), `aligned`: U = I and
//   h̄_i = H̄_ii, whatever their order (channel i is θ_i).
// - otherwise `aligned`: the eigenvectors (Eigen's self-adjoint solver, ascending h̄) are given to
//   coordinates greedily: the largest |v_kj| among unpaired eigenvectors k and coordinates j
//   pairs eigenvector k with channel j; ties within 1e-12 go to the lower k, then the lower j.
//   Eigenvectors of a repeated eigenvalue are any orthonormal basis of its eigenspace.
// - `ascending` / `descending`: channel i is the eigenvector of the i-th smallest / largest h̄.
// Signs: each row is signed so that its entry of largest magnitude is positive (the first such
// entry on a tie within 1e-12).
//
// With plant.U: U must be orthogonal (max |U U^T - I| <= kExplicitUTolerance) and diagonalise H̄
// (max off-diagonal |U H̄ U^T| <= kExplicitUTolerance · max |h̄|). The engine then uses the exact
// eigenvectors nearest the given rows (same order, same signs; inside a repeated eigenvalue the
// orthogonal polar factor of the rows' projection), which must lie within kExplicitUSnap of the
// given entries. So U may be typed to the paper's four digits.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "core/campaign_spec.h"

namespace esv {

inline constexpr double kExplicitUTolerance = 1e-3;
inline constexpr double kExplicitUSnap = 1e-2;

struct Diagonalisation {
  Eigen::MatrixXd U;      // rows are the eigenvectors: U = [b_ij], row i = channel i
  Eigen::VectorXd h_bar;  // h̄_i, channel i's eigenvalue
  // channel i <-> θ_(coordinate[i]) (0-based): a permutation, by the greedy rule above applied
  // to |U| (rows in channel order), so `aligned` gives the identity.
  std::vector<int> coordinate;
  std::string rule;  // how U was obtained: "plant.U", "diagonal H_bar", "aligned", ...
  bool identity_pairing() const;
};

// True when every off-diagonal entry is within 1e-12 of the largest |entry|.
bool is_diagonal(const Eigen::MatrixXd& H_bar);

// Throws std::invalid_argument if H_bar is not square and symmetric (to 1e-12 relative).
Diagonalisation diagonalise(const Eigen::MatrixXd& H_bar, ChannelOrder order);

// U as the user gave it (rows = channels). Throws std::invalid_argument with the residual when a
// check above fails.
Diagonalisation diagonalise_with(const Eigen::MatrixXd& H_bar, const Eigen::MatrixXd& U);

// The plant's channels: plant.U if given, otherwise diagonalise(H_bar, channel_order).
Diagonalisation plant_diagonalisation(const PlantBounds& plant);

// The greedy channel <-> coordinate pairing of an orthogonal U (see `coordinate`).
std::vector<int> channel_pairing(const Eigen::MatrixXd& U);

}  // namespace esv
