#include <catch2/catch.hpp>

#include "core/diagonalisation.h"

TEST_CASE("diagonalise: U H U^T is diagonal, ascending, rows signed positive at their largest entry",
          "[core]") {
  Eigen::MatrixXd H(2, 2);
  H << -2, -2, -2, -4;  // Example 3.3: h̄ = (-5.2361, -0.7639)
  const auto d = esv::diagonalise(H);
  CHECK(d.h_bar(0) == Approx(-3.0 - std::sqrt(5.0)).epsilon(1e-12));
  CHECK(d.h_bar(1) == Approx(-3.0 + std::sqrt(5.0)).epsilon(1e-12));
  const Eigen::MatrixXd D = d.U * H * d.U.transpose();
  CHECK(std::abs(D(0, 1)) < 1e-12);
  CHECK((d.U * d.U.transpose() - Eigen::MatrixXd::Identity(2, 2)).norm() < 1e-12);
  for (int i = 0; i < 2; ++i) CHECK(d.U.row(i).maxCoeff() >= d.U.row(i).cwiseAbs().maxCoeff());
  // The paper's |b_ij| for this map (Table 6 text): 0.5257 / 0.8507.
  CHECK(std::abs(d.U(0, 0)) == Approx(0.5257).margin(1e-4));
  CHECK(std::abs(d.U(0, 1)) == Approx(0.8507).margin(1e-4));
}

TEST_CASE("diagonalise rejects non-symmetric input", "[core]") {
  Eigen::MatrixXd H(2, 2);
  H << 1, 2, 0, 1;
  CHECK_THROWS_AS(esv::diagonalise(H), std::invalid_argument);
}
