#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "core/symmetric_eigen.h"
#include "sample/permutation.h"
#include "sample/sampler.h"
#include "test_mc_specs.h"

using namespace esv;

namespace {
bool same_case(const Case& a, const Case& b) {
  return a.id == b.id && a.theta_star == b.theta_star && a.Q_star == b.Q_star && a.H == b.H &&
         a.theta_hat0 == b.theta_hat0 && a.delay.kind == b.delay.kind &&
         a.delay.amplitude == b.delay.amplitude && a.delay.nu == b.delay.nu &&
         a.delay.phi == b.delay.phi && a.delay.min_dwell == b.delay.min_dwell &&
         a.delay.max_dwell == b.delay.max_dwell && a.delay.seed == b.delay.seed && a.tag == b.tag;
}
}  // namespace

TEST_CASE("index permutation is a bijection of [0, m) for awkward sizes", "[mc][sampler]") {
  for (std::uint64_t m : {1ULL, 2ULL, 3ULL, 5ULL, 7ULL, 16ULL, 17ULL, 64ULL, 65ULL, 1000ULL}) {
    const IndexPermutation p(m, 11, 2000);
    std::set<std::uint64_t> seen;
    for (std::uint64_t i = 0; i < m; ++i) {
      const auto v = p(i);
      REQUIRE(v < m);
      seen.insert(v);
    }
    CHECK(seen.size() == m);
  }
  // Not the identity, and different streams give different permutations.
  const IndexPermutation a(1000, 11, 2000), b(1000, 11, 2001);
  int fixed = 0, equal = 0;
  for (std::uint64_t i = 0; i < 1000; ++i) {
    fixed += a(i) == i;
    equal += a(i) == b(i);
  }
  CHECK(fixed < 10);
  CHECK(equal < 10);
  CHECK_THROWS_AS(a(1000), std::out_of_range);
}

TEST_CASE("sampler: corners first, random cases inside the box, pure in the id", "[mc][sampler]") {
  const auto spec = test::example_3_2(200);
  CHECK(extreme_case_count(spec) == 4);  // 2^2 corners; Q_M = 0 and κ = 0 add no levels
  std::set<std::pair<double, double>> corners;
  for (int id = 0; id < 4; ++id) {
    const Case c = draw_case(spec, id, 0.25);
    CHECK(std::abs(c.theta_star(0)) == 0.5);
    CHECK(std::abs(c.theta_star(1)) == 0.5);
    corners.insert({c.theta_star(0), c.theta_star(1)});
    CHECK(c.tag.rfind("extreme", 0) == 0);
  }
  CHECK(corners.size() == 4);
  double mean0 = 0;
  for (int id = 4; id < 200; ++id) {
    const Case c = draw_case(spec, id, 0.25);
    CHECK(c.tag == "random");
    CHECK(c.theta_star(0) >= -0.5);
    CHECK(c.theta_star(0) < 0.5);
    CHECK(c.Q_star == 0.0);
    CHECK(c.H == spec.plant.H_bar);
    CHECK(c.theta_hat0 == spec.simulation.theta_hat0);
    CHECK(!assumption_violation(spec, c));
    mean0 += c.theta_star(0) / 196;
  }
  CHECK(std::abs(mean0) < 5 * std::sqrt(1.0 / 12 / 196));
  // Case 77 drawn alone, twice, equals itself; another seed moves it.
  CHECK(same_case(draw_case(spec, 77, 0.25), draw_case(spec, 77, 0.25)));
  auto other = spec;
  other.sampling.seed = 43;
  CHECK(draw_case(other, 77, 0.25).theta_star != draw_case(spec, 77, 0.25).theta_star);
  CHECK_THROWS_AS(draw_case(spec, 200, 0.25), std::out_of_range);
  CHECK_THROWS_AS(draw_case(spec, -1, 0.25), std::out_of_range);
  CHECK_THROWS_AS(draw_case(spec, 0, 0.0), std::invalid_argument);
  auto no_extremes = spec;
  no_extremes.sampling.include_extremes = false;
  CHECK(extreme_case_count(no_extremes) == 0);
  CHECK(draw_case(no_extremes, 0, 0.25).tag == "random");
}

TEST_CASE("sampler: ΔH within κ, extremes at ±κ, Haar eigenvectors, Q* ends", "[mc][sampler]") {
  const auto spec = test::example_3_3_uncertain(2032);
  const auto levels = extreme_case_levels(spec);
  CHECK(levels.corners == 4);
  CHECK(levels.q_levels == 2);
  CHECK(levels.curvature_levels == 4);
  REQUIRE(extreme_case_count(spec) == 32);
  const double kappa = spec.plant.kappa;
  std::set<std::pair<double, double>> patterns;
  std::set<double> q_ends;
  for (int id = 0; id < 32; ++id) {
    const Case c = draw_case(spec, id, 0.25);
    const Eigen::MatrixXd dH = c.H - spec.plant.H_bar;
    const Eigen::Vector2d lam = esv::symmetric_eigenvalues(dH);
    CHECK(std::abs(std::abs(lam(0)) - kappa) < 1e-12);
    CHECK(std::abs(std::abs(lam(1)) - kappa) < 1e-12);
    patterns.insert({std::round(lam(0) / kappa), std::round(lam(1) / kappa)});
    q_ends.insert(c.Q_star);
  }
  CHECK(patterns.size() == 3);  // {-,-}, {-,+}, {+,+} (sorted eigenvalues)
  CHECK(q_ends == std::set<double>{-1.0, 1.0});
  // Random cases: ||ΔH||_2 <= κ, eigenvector angle of ΔH uniform (Haar): E cos² = 1/2,
  // E cos⁴ = 3/8; |Q*| <= Q_M with mean ≈ 0.
  double c2 = 0, c4 = 0, qmean = 0;
  const int N = 2000;
  for (int id = 32; id < 32 + N; ++id) {
    const Case c = draw_case(spec, id, 0.25);
    const Eigen::MatrixXd dH = c.H - spec.plant.H_bar;
    CHECK((dH - dH.transpose()).norm() == 0.0);
    const esv::SymmetricEigen es = esv::symmetric_eigen(dH);
    CHECK(es.values.cwiseAbs().maxCoeff() <= kappa * (1 + 1e-12));
    const double cs = es.vectors(0, 1);  // eigenvector of the larger eigenvalue
    c2 += cs * cs / N;
    c4 += cs * cs * cs * cs / N;
    CHECK(std::abs(c.Q_star) <= 1.0);
    qmean += c.Q_star / N;
  }
  // sd(cos²) = sqrt(3/8 - 1/4) ≈ 0.354, sd(cos⁴) = sqrt(35/128 - 9/64) ≈ 0.366
  CHECK(std::abs(c2 - 0.5) < 5 * 0.354 / std::sqrt(N));
  CHECK(std::abs(c4 - 0.375) < 5 * 0.366 / std::sqrt(N));
  CHECK(std::abs(qmean) < 5 * std::sqrt(1.0 / 3 / N));
}

TEST_CASE("sampler: non-definite H is flagged outside the assumptions", "[mc][sampler]") {
  auto spec = test::example_3_2(400);
  spec.plant.H_bar = Eigen::Matrix2d{{2.0, 0.0}, {0.0, 0.1}};
  spec.plant.kappa = 0.5;  // eigenvalue 0.1 - 0.5 < 0 possible
  int outside = 0, inside = 0;
  for (int id = 0; id < 400; ++id) {
    const Case c = draw_case(spec, id, 0.25);
    const double lmin = esv::symmetric_eigenvalues(c.H)(0);
    const auto why = assumption_violation(spec, c);
    CHECK(bool(why) == !(lmin > 0));
    (why ? outside : inside)++;
  }
  CHECK(outside > 0);
  CHECK(inside > 0);
  // A maximum (negative definite H̄): a positive-definite H is outside.
  auto mx = test::example_3_3_uncertain(10);
  Case c = draw_case(mx, 5, 0.25);
  CHECK(!assumption_violation(mx, c));
  c.H = -c.H;
  CHECK(assumption_violation(mx, c));
}

TEST_CASE("sampler: 1-D corollary draws h in [h_m, h_M] with the extremum's sign",
          "[mc][sampler]") {
  auto spec = test::example_3_1_corollary2(300);
  CHECK(extreme_case_count(spec) == 8);  // 2 corners x 2 Q ends x {h_m, h_M}
  std::set<double> hs;
  for (int id = 0; id < 8; ++id) hs.insert(draw_case(spec, id, 0.74).H(0, 0));
  CHECK(hs == std::set<double>{1.0, 3.0});
  for (int id = 8; id < 300; ++id) {
    const double h = draw_case(spec, id, 0.74).H(0, 0);
    CHECK(h >= 1.0);
    CHECK(h <= 3.0);
  }
  spec.plant.extremum = Extremum::Maximum;
  for (int id = 0; id < 50; ++id) {
    const Case c = draw_case(spec, id, 0.74);
    CHECK(c.H(0, 0) <= -1.0);
    CHECK(!assumption_violation(spec, c));
  }
}

TEST_CASE("sampler: Latin hypercube hits each stratum of each scalar once", "[mc][sampler]") {
  auto spec = test::example_3_3_uncertain(32 + 97);
  spec.sampling.design = SamplingDesign::LatinHypercube;
  const int R = 97;
  std::set<int> strata0, strata1, strataq;
  for (int id = 32; id < 32 + R; ++id) {
    const Case c = draw_case(spec, id, 0.25);
    CHECK(c.tag == "lhs");
    const auto stratum = [&](double v, double lo, double hi) {
      return static_cast<int>(std::floor((v - lo) / (hi - lo) * R));
    };
    strata0.insert(stratum(c.theta_star(0), -0.3, 0.3));
    strata1.insert(stratum(c.theta_star(1), 0.7, 1.3));
    strataq.insert(stratum(c.Q_star, -1.0, 1.0));
  }
  CHECK(strata0.size() == R);
  CHECK(strata1.size() == R);
  CHECK(strataq.size() == R);
  // Plain Monte Carlo with the same seed does not stratify (birthday: collisions are certain).
  spec.sampling.design = SamplingDesign::MonteCarlo;
  std::set<int> mc;
  for (int id = 32; id < 32 + R; ++id)
    mc.insert(
        static_cast<int>(std::floor((draw_case(spec, id, 0.25).theta_star(0) + 0.3) / 0.6 * R)));
  CHECK(mc.size() < R);
}

TEST_CASE("sampler: dither resonances and ΔD(t) profile families", "[mc][sampler]") {
  auto spec = test::example_3_3_uncertain(2000);
  const double pi = std::numbers::pi;
  const auto res = dither_resonances(spec, 0.25);  // ω1 = 8π, ω2 = 16π
  REQUIRE(res.size() == 4);
  CHECK(res[0] == Approx(8 * pi));
  CHECK(res[1] == Approx(16 * pi));
  CHECK(res[2] == Approx(24 * pi));
  CHECK(res[3] == Approx(32 * pi));
  std::map<DelayProfileKind, int> kinds;
  int exact = 0, near = 0;
  for (int id = 0; id < 2000; ++id) {
    const Case c = draw_case(spec, id, 0.25);
    const auto& p = c.delay;
    kinds[p.kind]++;
    CHECK(std::abs(p.amplitude) <= 1.0);
    if (p.kind == DelayProfileKind::Sine || p.kind == DelayProfileKind::Square) {
      CHECK(p.nu > 0);
      CHECK(p.phi >= 0);
      CHECK(p.phi < 2 * pi);
      bool is_exact = false, is_near = false;
      for (double r : res) {
        is_exact |= p.nu == r;
        is_near |= std::abs(p.nu / r - 1) <= 0.05 && p.nu != r;
      }
      exact += is_exact;
      near += is_near;
    }
    if (p.kind == DelayProfileKind::Switching) {
      CHECK(p.min_dwell >= 0.025 * (1 - 1e-12));
      CHECK(p.min_dwell <= 2.5);
      CHECK(p.max_dwell >= p.min_dwell);
    }
    if (p.kind == DelayProfileKind::None) CHECK(p.amplitude == 0.0);
  }
  CHECK(kinds.size() == 5);
  for (auto [k, count] : kinds) CHECK(count > 300);
  CHECK(exact > 100);
  CHECK(near > 100);
  // No families listed: every case uses the nominal profile.
  auto nominal = test::example_3_2(10);
  nominal.simulation.delay.nu = 1.0;
  nominal.simulation.delay.amplitude = 1.0;
  CHECK(draw_case(nominal, 7, 0.25).delay.nu == 1.0);
  CHECK(draw_case(nominal, 7, 0.25).delay.amplitude == 1.0);
}

TEST_CASE("sampler: the audit subset has the configured share", "[mc][sampler]") {
  auto spec = test::example_3_2(10000);
  spec.checks.audit_fraction = 0.1;
  int audited = 0;
  for (int id = 0; id < 10000; ++id) audited += is_audited(spec, id);
  CHECK(std::abs(audited - 1000) < 5 * std::sqrt(900.0));
  spec.checks.audit_fraction = 0.0;
  CHECK(!is_audited(spec, 3));
}
