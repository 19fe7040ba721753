#include "core/symmetric_eigen.h"

#include <Eigen/Eigenvalues>

namespace esv {

SymmetricEigen symmetric_eigen(const Eigen::MatrixXd& a) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(a);
  SymmetricEigen e;
  e.converged = solver.info() == Eigen::Success;
  e.values = solver.eigenvalues();
  e.vectors = solver.eigenvectors();
  return e;
}

Eigen::VectorXd symmetric_eigenvalues(const Eigen::MatrixXd& a) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a, Eigen::EigenvaluesOnly).eigenvalues();
}

}  // namespace esv
