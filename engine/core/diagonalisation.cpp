#include "core/diagonalisation.h"

#include <cmath>
#include <stdexcept>

namespace esv {

Diagonalisation diagonalise(const Eigen::MatrixXd& H_bar) {
  if (H_bar.rows() != H_bar.cols() || H_bar.rows() == 0)
    throw std::invalid_argument("H_bar must be a non-empty square matrix");
  const double scale = std::max(1.0, H_bar.cwiseAbs().maxCoeff());
  if ((H_bar - H_bar.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale)
    throw std::invalid_argument("H_bar must be symmetric");
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(H_bar);
  if (solver.info() != Eigen::Success) throw std::invalid_argument("H_bar eigensolver failed");
  Diagonalisation d;
  d.h_bar = solver.eigenvalues();
  d.U = solver.eigenvectors().transpose();
  for (Eigen::Index i = 0; i < d.U.rows(); ++i) {
    Eigen::Index arg = 0;
    for (Eigen::Index j = 1; j < d.U.cols(); ++j)
      if (std::abs(d.U(i, j)) > std::abs(d.U(i, arg)) + 1e-12) arg = j;
    if (d.U(i, arg) < 0) d.U.row(i) *= -1.0;
  }
  return d;
}

}  // namespace esv
