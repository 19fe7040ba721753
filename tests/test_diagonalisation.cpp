#include <catch2/catch.hpp>
#include <cmath>

#include "core/diagonalisation.h"

namespace {

Eigen::MatrixXd ex3_3_H() {
  Eigen::MatrixXd H(2, 2);
  H << -2, -2, -2, -4;  // Example 3.3: h̄ = (-5.2361, -0.7639)
  return H;
}

// A 3x3 rotation by small angles about each axis: non-diagonal but near I.
Eigen::MatrixXd small_rotation() {
  return (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

void check_diagonalises(const esv::Diagonalisation& d, const Eigen::MatrixXd& H) {
  const auto n = H.rows();
  CHECK((d.U * d.U.transpose() - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff() < 1e-12);
  const Eigen::MatrixXd D = d.U * H * d.U.transpose();
  CHECK((D - Eigen::MatrixXd(d.h_bar.asDiagonal())).cwiseAbs().maxCoeff() < 1e-12);
}

}  // namespace

TEST_CASE(
    "diagonalise ascending: U H U^T is diagonal, ascending, rows signed positive at their "
    "largest entry",
    "[core]") {
  const Eigen::MatrixXd H = ex3_3_H();
  const auto d = esv::diagonalise(H, esv::ChannelOrder::Ascending);
  CHECK(d.h_bar(0) == Approx(-3.0 - std::sqrt(5.0)).epsilon(1e-12));
  CHECK(d.h_bar(1) == Approx(-3.0 + std::sqrt(5.0)).epsilon(1e-12));
  check_diagonalises(d, H);
  for (int i = 0; i < 2; ++i) CHECK(d.U.row(i).maxCoeff() >= d.U.row(i).cwiseAbs().maxCoeff());
  // The paper's |b_ij| for this map (Table 6 text): 0.5257 / 0.8507.
  CHECK(std::abs(d.U(0, 0)) == Approx(0.5257).margin(1e-4));
  CHECK(std::abs(d.U(0, 1)) == Approx(0.8507).margin(1e-4));
  // Channel 1 (h̄ = -5.24) lies mostly along θ_2: the pairing says so.
  CHECK(d.coordinate == std::vector<int>{1, 0});
  const auto desc = esv::diagonalise(H, esv::ChannelOrder::Descending);
  CHECK(desc.h_bar(0) == d.h_bar(1));
  CHECK(desc.h_bar(1) == d.h_bar(0));
}

TEST_CASE("diagonalise aligned: a diagonal H_bar gives U = I in the order written", "[core]") {
  const Eigen::MatrixXd H = Eigen::Vector3d(3.0, 1.5, 0.8).asDiagonal();
  const auto d = esv::diagonalise(H, esv::ChannelOrder::Aligned);
  CHECK(d.U.isIdentity(0.0));
  CHECK(d.h_bar == Eigen::Vector3d(3.0, 1.5, 0.8));
  CHECK(d.identity_pairing());
  // The eigenvalue orders do reorder it (what the user tripped over).
  const auto asc = esv::diagonalise(H, esv::ChannelOrder::Ascending);
  CHECK(asc.h_bar == Eigen::Vector3d(0.8, 1.5, 3.0));
  CHECK(asc.coordinate == std::vector<int>{2, 1, 0});
  CHECK_FALSE(asc.identity_pairing());
  CHECK(esv::diagonalise(H, esv::ChannelOrder::Descending).identity_pairing());
  // A repeated eigenvalue (Ex 3.2: H̄ = 2I): any basis of the eigenspace works; aligned takes I.
  const auto rep =
      esv::diagonalise(2.0 * Eigen::MatrixXd::Identity(2, 2), esv::ChannelOrder::Aligned);
  CHECK(rep.U.isIdentity(0.0));
  CHECK(rep.h_bar == Eigen::Vector2d(2.0, 2.0));
}

TEST_CASE("diagonalise aligned: each eigenvector goes to the coordinate it is most aligned with",
          "[core]") {
  const Eigen::MatrixXd R = small_rotation();
  const Eigen::Vector3d h(0.8, 3.0, 1.5);                        // deliberately unsorted
  const Eigen::MatrixXd H = R.transpose() * h.asDiagonal() * R;  // rows of R diagonalise it
  const auto d = esv::diagonalise(H, esv::ChannelOrder::Aligned);
  check_diagonalises(d, H);
  CHECK(d.identity_pairing());
  for (int i = 0; i < 3; ++i) {
    CHECK(d.h_bar(i) == Approx(h(i)).epsilon(1e-12));  // channel i keeps the eigenvalue of θ_i
    Eigen::Index arg;
    d.U.row(i).cwiseAbs().maxCoeff(&arg);
    CHECK(arg == i);
    CHECK(d.U(i, i) > 0);  // signed positive at its largest entry
    CHECK(std::abs(std::abs(d.U.row(i).dot(R.row(i))) - 1.0) < 1e-12);
  }
  CHECK(d.coordinate == esv::channel_pairing(d.U));
  // Ex 3.3: the eigenvector of -5.24 is mostly θ_2, so it is channel 2 under `aligned`.
  const auto e = esv::diagonalise(ex3_3_H(), esv::ChannelOrder::Aligned);
  CHECK(e.h_bar(1) == Approx(-3.0 - std::sqrt(5.0)).epsilon(1e-12));
}

TEST_CASE("diagonalise_with: the paper's four-digit U keeps its rows and signs, used exactly",
          "[core]") {
  Eigen::MatrixXd U(2, 2);
  U << 0.5257, 0.8507, -0.8507, 0.5257;  // after eq82b
  const auto d = esv::diagonalise_with(ex3_3_H(), U);
  check_diagonalises(d, ex3_3_H());
  CHECK((d.U - U).cwiseAbs().maxCoeff() < 1e-4);  // same rows, same signs (row 2 negative first)
  CHECK(d.U(1, 0) < 0);
  CHECK(d.h_bar(0) == Approx(-5.2361).margin(1e-4));
  const auto asc = esv::diagonalise(ex3_3_H(), esv::ChannelOrder::Ascending);
  CHECK(d.h_bar == asc.h_bar);  // the paper's channel order is the ascending one here
  CHECK(d.U.cwiseAbs() == asc.U.cwiseAbs());
  // Rows swapped: the channels swap with them.
  const Eigen::MatrixXd Us = (Eigen::MatrixXd(2, 2) << U.row(1), U.row(0)).finished();
  const auto s = esv::diagonalise_with(ex3_3_H(), Us);
  CHECK(s.h_bar(0) == d.h_bar(1));
  CHECK(s.h_bar(1) == d.h_bar(0));
}

TEST_CASE("diagonalise_with: a repeated eigenvalue takes the given basis of its eigenspace",
          "[core]") {
  const Eigen::MatrixXd H = 2.0 * Eigen::MatrixXd::Identity(2, 2);
  const double c = std::cos(0.4), s = std::sin(0.4);
  Eigen::MatrixXd U(2, 2);
  U << c, s, -s, c;
  const auto d = esv::diagonalise_with(H, U);
  CHECK((d.U - U).cwiseAbs().maxCoeff() < 1e-14);
  CHECK(d.h_bar.isApprox(Eigen::Vector2d(2.0, 2.0), 1e-14));
}

TEST_CASE("diagonalise_with rejects a U that is not orthogonal or does not diagonalise H_bar",
          "[core]") {
  Eigen::MatrixXd U(2, 2);
  U << 0.5257, 0.8507, -0.8507, 0.5257;
  Eigen::MatrixXd bad = U;
  bad(0, 0) = 0.53;  // |U U^T - I| ~ 5e-3
  CHECK_THROWS_WITH(esv::diagonalise_with(ex3_3_H(), bad),
                    Catch::Contains("not orthogonal") && Catch::Contains("max |U U^T - I| = 0.00"));
  CHECK_THROWS_WITH(esv::diagonalise_with(ex3_3_H(), Eigen::MatrixXd::Identity(2, 2)),
                    Catch::Contains("does not diagonalise H_bar") && Catch::Contains("= 0.382"));
  CHECK_THROWS_WITH(esv::diagonalise_with(ex3_3_H(), Eigen::MatrixXd::Identity(3, 3)),
                    Catch::Contains("is 3x3 but H_bar is 2x2"));
}

TEST_CASE("diagonalise rejects non-symmetric input", "[core]") {
  Eigen::MatrixXd H(2, 2);
  H << 1, 2, 0, 1;
  CHECK_THROWS_AS(esv::diagonalise(H, esv::ChannelOrder::Aligned), std::invalid_argument);
  CHECK_THROWS_AS(esv::diagonalise_with(H, Eigen::MatrixXd::Identity(2, 2)), std::invalid_argument);
}
