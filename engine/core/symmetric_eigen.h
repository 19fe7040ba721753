// Eigenvalues (ascending) and eigenvectors (columns) of a symmetric matrix: Eigen's
// SelfAdjointEigenSolver, compiled once here instead of in every file that needs it (each such
// file paid ~5-8 s of a fresh build for its own copy).
#pragma once

#include <Eigen/Core>

namespace esv {

struct SymmetricEigen {
  Eigen::VectorXd values;   // ascending
  Eigen::MatrixXd vectors;  // column k belongs to values(k); empty when not asked for
  bool converged = true;
};

SymmetricEigen symmetric_eigen(const Eigen::MatrixXd& a);
Eigen::VectorXd symmetric_eigenvalues(const Eigen::MatrixXd& a);

}  // namespace esv
