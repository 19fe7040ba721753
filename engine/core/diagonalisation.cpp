#include "core/diagonalisation.h"

#include <fmt/core.h>

#include <cmath>
#include <numeric>
#include <stdexcept>

#include "core/symmetric_eigen.h"

namespace esv {

namespace {

constexpr double kTie = 1e-12;

void require_symmetric(const Eigen::MatrixXd& H_bar) {
  if (H_bar.rows() != H_bar.cols() || H_bar.rows() == 0)
    throw std::invalid_argument("H_bar must be a non-empty square matrix");
  const double scale = std::max(1.0, H_bar.cwiseAbs().maxCoeff());
  if ((H_bar - H_bar.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale)
    throw std::invalid_argument("H_bar must be symmetric");
}

// Greedy assignment of rows to columns by largest |A(r, c)|; ties within kTie go to the lower
// row, then the lower column (the scan order). Returns the column of each row.
std::vector<int> greedy_columns(const Eigen::MatrixXd& A) {
  const int n = static_cast<int>(A.rows());
  std::vector<int> col(n, -1);
  std::vector<bool> col_used(n, false);
  for (int step = 0; step < n; ++step) {
    int br = -1, bc = -1;
    double best = -1.0;
    for (int r = 0; r < n; ++r) {
      if (col[r] >= 0) continue;
      for (int c = 0; c < n; ++c)
        if (!col_used[c] && std::abs(A(r, c)) > best + kTie)
          best = std::abs(A(r, c)), br = r, bc = c;
    }
    col[br] = bc;
    col_used[bc] = true;
  }
  return col;
}

void fix_signs(Eigen::MatrixXd& U) {
  for (Eigen::Index i = 0; i < U.rows(); ++i) {
    Eigen::Index arg = 0;
    for (Eigen::Index j = 1; j < U.cols(); ++j)
      if (std::abs(U(i, j)) > std::abs(U(i, arg)) + kTie) arg = j;
    if (U(i, arg) < 0) U.row(i) *= -1.0;
  }
}

SymmetricEigen solve(const Eigen::MatrixXd& H_bar) {
  SymmetricEigen solver = symmetric_eigen(H_bar);
  if (!solver.converged) throw std::invalid_argument("H_bar eigensolver failed");
  return solver;
}

std::vector<int> identity(int n) {
  std::vector<int> v(n);
  std::iota(v.begin(), v.end(), 0);
  return v;
}

}  // namespace

bool Diagonalisation::identity_pairing() const {
  for (std::size_t i = 0; i < coordinate.size(); ++i)
    if (coordinate[i] != static_cast<int>(i)) return false;
  return true;
}

bool is_diagonal(const Eigen::MatrixXd& H_bar) {
  const double scale = H_bar.cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i < H_bar.rows(); ++i)
    for (Eigen::Index j = 0; j < H_bar.cols(); ++j)
      if (i != j && std::abs(H_bar(i, j)) > kTie * scale) return false;
  return true;
}

std::vector<int> channel_pairing(const Eigen::MatrixXd& U) { return greedy_columns(U); }

Diagonalisation diagonalise(const Eigen::MatrixXd& H_bar, ChannelOrder order) {
  require_symmetric(H_bar);
  const int n = static_cast<int>(H_bar.rows());
  Diagonalisation d;
  if (order == ChannelOrder::Aligned && is_diagonal(H_bar)) {
    d.U = Eigen::MatrixXd::Identity(n, n);
    d.h_bar = H_bar.diagonal();
    d.coordinate = identity(n);
    d.rule = "diagonal H_bar: U = I";
    return d;
  }
  const auto solver = solve(H_bar);
  const Eigen::MatrixXd V = solver.vectors.transpose();  // rows, ascending h̄
  const Eigen::VectorXd& lambda = solver.values;
  d.U.resize(n, n);
  d.h_bar.resize(n);
  if (order == ChannelOrder::Aligned) {
    const std::vector<int> channel = greedy_columns(V);  // eigenvector k -> channel
    for (int k = 0; k < n; ++k) {
      d.U.row(channel[k]) = V.row(k);
      d.h_bar(channel[k]) = lambda(k);
    }
  } else {
    for (int i = 0; i < n; ++i) {
      const int k = order == ChannelOrder::Ascending ? i : n - 1 - i;
      d.U.row(i) = V.row(k);
      d.h_bar(i) = lambda(k);
    }
  }
  fix_signs(d.U);
  // `aligned` pairs by construction; recomputing could break a tie the other way.
  d.coordinate = order == ChannelOrder::Aligned ? identity(n) : channel_pairing(d.U);
  d.rule = fmt::format("channel_order = {}", to_string(order));
  return d;
}

Diagonalisation diagonalise_with(const Eigen::MatrixXd& H_bar, const Eigen::MatrixXd& Ug) {
  require_symmetric(H_bar);
  const int n = static_cast<int>(H_bar.rows());
  if (Ug.rows() != n || Ug.cols() != n)
    throw std::invalid_argument(
        fmt::format("is {}x{} but H_bar is {}x{}", Ug.rows(), Ug.cols(), n, n));
  if (!Ug.allFinite()) throw std::invalid_argument("must be finite");
  const double r_orth =
      (Ug * Ug.transpose() - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff();
  if (!(r_orth <= kExplicitUTolerance))
    throw std::invalid_argument(fmt::format("is not orthogonal: max |U U^T - I| = {:.3g} > {:g}",
                                            r_orth, kExplicitUTolerance));
  const auto solver = solve(H_bar);
  const Eigen::MatrixXd V = solver.vectors.transpose();
  const Eigen::VectorXd& lambda = solver.values;
  const double scale = lambda.cwiseAbs().maxCoeff();
  Eigen::MatrixXd D = Ug * H_bar * Ug.transpose();
  D.diagonal().setZero();
  const double r_diag = D.cwiseAbs().maxCoeff() / (scale > 0 ? scale : 1.0);
  if (!(r_diag <= kExplicitUTolerance))
    throw std::invalid_argument(fmt::format(
        "does not diagonalise H_bar: max off-diagonal |U H_bar U^T| / max |h_bar| = {:.3g} > {:g}",
        r_diag, kExplicitUTolerance));

  // Eigenspaces: runs of eigenvalues equal to 1e-9 of the largest |h̄|.
  std::vector<int> cluster_of(n);
  std::vector<std::vector<int>> members;  // eigenvector indices per cluster
  for (int k = 0; k < n; ++k) {
    if (k == 0 || lambda(k) - lambda(k - 1) > 1e-9 * scale) members.emplace_back();
    members.back().push_back(k);
    cluster_of[k] = static_cast<int>(members.size()) - 1;
  }
  const Eigen::MatrixXd W = Ug * V.transpose();  // W_ik = u_i · v_k
  std::vector<std::vector<int>> rows(members.size());
  for (int i = 0; i < n; ++i) {
    std::vector<double> mass(members.size(), 0.0);
    for (int k = 0; k < n; ++k) mass[cluster_of[k]] += W(i, k) * W(i, k);
    int best = 0;
    for (int c = 1; c < static_cast<int>(mass.size()); ++c)
      if (mass[c] > mass[best]) best = c;
    rows[best].push_back(i);
    if (rows[best].size() > members[best].size())
      throw std::invalid_argument(fmt::format(
          "row {} is nearest the eigenvalue h_bar = {:.6g}, which already has its {} row(s)", i + 1,
          lambda(members[best][0]), members[best].size()));
  }
  Diagonalisation d;
  d.U.resize(n, n);
  d.h_bar.resize(n);
  for (std::size_t c = 0; c < members.size(); ++c) {
    const auto& K = members[c];
    const auto& R = rows[c];
    const int m = static_cast<int>(K.size());
    Eigen::MatrixXd B(m, m);
    for (int r = 0; r < m; ++r)
      for (int k = 0; k < m; ++k) B(r, k) = W(R[r], K[k]);
    Eigen::MatrixXd P(m, m);
    if (m == 1) {
      P(0, 0) = B(0, 0) < 0 ? -1.0 : 1.0;  // the given sign, exactly
    } else {  // orthogonal polar factor: the orthonormal basis nearest the given rows
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(B, Eigen::ComputeFullU | Eigen::ComputeFullV);
      P = svd.matrixU() * svd.matrixV().transpose();
    }
    for (int r = 0; r < m; ++r) {
      Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(n);
      if (m == 1)
        row = P(0, 0) * V.row(K[0]);
      else
        for (int k = 0; k < m; ++k) row += P(r, k) * V.row(K[k]);
      d.U.row(R[r]) = row;
      d.h_bar(R[r]) = m == 1 ? lambda(K[0]) : (row * H_bar * row.transpose())(0, 0);
    }
  }
  for (int i = 0; i < n; ++i) {
    const double dist = (d.U.row(i) - Ug.row(i)).cwiseAbs().maxCoeff();
    if (!(dist <= kExplicitUSnap))
      throw std::invalid_argument(fmt::format(
          "row {} is {:.3g} from the nearest eigenvector of H_bar (> {:g}): eigenvalues too close "
          "to tell apart at the precision U is given to",
          i + 1, dist, kExplicitUSnap));
  }
  d.coordinate = channel_pairing(d.U);
  d.rule = "plant.U";
  return d;
}

Diagonalisation plant_diagonalisation(const PlantBounds& plant) {
  if (plant.U) return diagonalise_with(plant.H_bar, *plant.U);
  return diagonalise(plant.H_bar, plant.channel_order);
}

}  // namespace esv
