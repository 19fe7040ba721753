// Diagonalisation of the nominal Hessian (eq32a): U H̄ U^T = diag(h̄_1..h̄_n), U orthogonal,
// ϑ = U θ. Fixed convention so that every part of esv (bounds, simulator, sampler) uses the same U:
// eigenvalues in ascending order (Eigen's self-adjoint solver), each row of U signed so that its
// entry of largest magnitude is positive (the first such entry on a tie within 1e-12).
#pragma once

#include <Eigen/Dense>

namespace esv {

struct Diagonalisation {
  Eigen::MatrixXd U;      // rows are the eigenvectors: U = [b_ij]
  Eigen::VectorXd h_bar;  // h̄_i, ascending
};

// Throws std::invalid_argument if H_bar is not square and symmetric (to 1e-12 relative).
Diagonalisation diagonalise(const Eigen::MatrixXd& H_bar);

}  // namespace esv
