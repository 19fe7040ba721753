// The paper's Tables 1-6 and (eq16), from the printed parameters (engine/bounds/paper_examples).
// Entries that follow are asserted at the printed precision; entries that differ are asserted at
// their computed value (so a change in either direction fails); REPRODUCTION.md gives the causes.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "bounds/guarantee.h"
#include "bounds/paper_examples.h"

using esv::compute_guarantee;
using esv::paper_example;

namespace {
// x rounded to `decimals` places, as a printed table would show it.
double printed(double x, int decimals) {
  const double s = std::pow(10.0, decimals);
  return std::round(x * s) / s;
}
// x rounded to `sig` significant digits (for entries printed as m·10^e).
double printed_sig(double x, int sig) {
  const double e = std::floor(std::log10(std::abs(x)));
  const double s = std::pow(10.0, sig - 1 - e);
  return std::round(x * s) / s;
}
double omega(double eps) { return 2.0 * std::numbers::pi / eps; }
}  // namespace

TEST_CASE("Table 1, Corollary 2 row (Example 3.1)", "[bounds][paper][table1]") {
  const auto g = compute_guarantee(paper_example("ex3_1_corollary2"));
  REQUIRE(g.feasible);
  CHECK(printed(g.delta(0), 3) == Approx(0.003));
  // Differs: ε* = 0.74759 is printed truncated as 0.74 (rounding gives 0.75).
  CHECK(*g.eps_star == Approx(0.7475912227850).epsilon(1e-10));
  CHECK(std::trunc(*g.eps_star * 100) / 100 == Approx(0.74));
  CHECK(printed(omega(0.74), 2) == Approx(8.49));  // ω* printed from the printed ε*
  // UB = .115 holds at the unrounded ε*; at ε = .74 (the file's ε) the bound is 0.1140.
  CHECK(printed((*compute_guarantee(paper_example("ex3_1_corollary2"), *g.eps_star).refined_B)(0),
                3) == Approx(0.115));
  CHECK((*g.refined_B)(0) == Approx(0.1140393196).epsilon(1e-8));
}

TEST_CASE("Table 1, Theorem 1 row (Example 3.1)", "[bounds][paper][table1]") {
  const auto g = compute_guarantee(paper_example("ex3_1_theorem1"));
  REQUIRE(g.feasible);
  CHECK(printed(g.delta(0), 3) == Approx(0.006));
  CHECK(*g.eps_star == Approx(0.1116337122203).epsilon(1e-10));  // printed 0.1 (one digit)
  CHECK(printed(*g.eps_star, 1) == Approx(0.1));
  CHECK(printed(omega(0.1), 2) == Approx(62.83));
  // Differs: printed UB 0.358; computed at ε = 0.1: 0.3478 (smaller: the printed one is looser).
  CHECK((*g.refined_B)(0) == Approx(0.3477716838).epsilon(1e-8));
}

TEST_CASE("Table 2 (Example 3.2)", "[bounds][paper][table2]") {
  const auto g = compute_guarantee(paper_example("ex3_2_theorem1"));
  REQUIRE(g.feasible);
  CHECK(g.multipliers == std::vector<int>{3, 4});
  CHECK(g.q == 2);  // ε = 1/4 = 1.5/(2·3)
  CHECK(printed(g.delta(0), 3) == Approx(0.006));
  CHECK(printed(g.delta(1), 3) == Approx(0.006));
  // Differs: ε* = 0.3152 (printed 0.30; 0.31 either rounded or truncated).
  CHECK(*g.eps_star == Approx(0.3152490804).epsilon(1e-9));
  CHECK(printed(omega(0.30), 2) == Approx(20.94));
  // Differs: B̄ printed 0.124/0.124; computed at ε = 1/4: 0.1200/0.1204.
  CHECK((*g.refined_B)(0) == Approx(0.1200175).epsilon(1e-6));
  CHECK((*g.refined_B)(1) == Approx(0.1203736).epsilon(1e-6));
}

TEST_CASE("Table 3 and eq16 (Example 3.3)", "[bounds][paper][table3]") {
  const auto k = compute_guarantee(paper_example("ex3_3_known"));
  REQUIRE(k.feasible);
  CHECK(printed(*k.eps_star, 2) == Approx(0.49));
  CHECK(printed(omega(printed(*k.eps_star, 2)), 2) == Approx(12.82));
  CHECK(printed(k.delta(0), 3) == Approx(0.001));
  CHECK(printed(k.delta(1), 3) == Approx(0.001));
  // U of the paper (up to the signs of its rows).
  CHECK(std::abs(k.U(0, 0)) == Approx(0.5257).margin(5e-5));
  CHECK(std::abs(k.U(0, 1)) == Approx(0.8507).margin(5e-5));
  CHECK(k.h_bar(0) == Approx(-5.2361).margin(5e-5));
  CHECK(k.h_bar(1) == Approx(-0.7639).margin(5e-5));
  // Differs: B̄ printed 0.023/0.16, computed 0.02196/0.1506 at ε = 1/4.
  CHECK((*k.refined_B)(0) == Approx(0.02195989).epsilon(1e-6));
  CHECK((*k.refined_B)(1) == Approx(0.1506148).epsilon(1e-6));
  // eq16: B = |U|^T B̄. Printed arithmetic from the printed B̄ is right: 0.1482/0.1037.
  CHECK(printed(0.5257 * 0.023 + 0.8507 * 0.16, 4) == Approx(0.1482));
  CHECK(printed(0.8507 * 0.023 + 0.5257 * 0.16, 4) == Approx(0.1037));
  CHECK((*k.refined_B_theta)(0) == Approx(0.1396656).epsilon(1e-5));
  CHECK((*k.refined_B_theta)(1) == Approx(0.0978631).epsilon(1e-5));

  const auto u = compute_guarantee(paper_example("ex3_3_uncertain"));
  REQUIRE(u.feasible);  // at ε = 1/8, which the text uses: feasible because ε* = 0.1618
  // Differs: printed ε* = 0.016 is a decimal slip for 0.16 (ω* = 392.70 = 2π/0.016 follows it).
  CHECK(*u.eps_star == Approx(0.1618007063).epsilon(1e-9));
  CHECK(printed(*u.eps_star, 2) == Approx(0.16));
  CHECK(printed(omega(0.016), 2) == Approx(392.70));
  CHECK((*u.refined_B)(0) == Approx(0.01745976).epsilon(1e-6));  // printed 0.019
  CHECK((*u.refined_B)(1) == Approx(0.1197655).epsilon(1e-6));   // printed 0.13
}

TEST_CASE("Table 4 (Example 4.1)", "[bounds][paper][table4]") {
  const auto c113 = compute_guarantee(paper_example("ex4_1_113_corollary3"));
  const auto t113 = compute_guarantee(paper_example("ex4_1_113_theorem2"));
  for (const auto* g : {&c113, &t113}) {
    REQUIRE(g->feasible);
    CHECK(printed(g->delta(0), 3) == Approx(0.026));
    CHECK(std::trunc(*g->eps_star * 1000) / 1000 == Approx(0.071));  // 0.07168, truncated
    CHECK(*g->eps_star == Approx(0.07167679497).epsilon(1e-9));
    CHECK(printed(omega(0.071), 2) == Approx(88.50));                // printed 88.49: truncated too
    CHECK((*g->refined_B)(0) == Approx(1.961975e-4).epsilon(1e-5));  // printed 2.7e-4
  }
  const auto c114 = compute_guarantee(paper_example("ex4_1_114_corollary3"));
  REQUIRE(c114.feasible);
  CHECK(printed(c114.delta(0), 4) == Approx(0.0247));
  CHECK(printed(*c114.eps_star, 3) == Approx(0.065));
  CHECK(printed(omega(0.065), 2) == Approx(96.66));
  CHECK(printed_sig((*c114.refined_B)(0), 2) == Approx(2.0e-3));
  const auto t114 = compute_guarantee(paper_example("ex4_1_114_theorem2"));
  REQUIRE(t114.feasible);
  CHECK(printed(t114.delta(0), 3) == Approx(0.026));
  CHECK(printed(*t114.eps_star, 3) == Approx(0.052));
  CHECK(printed(omega(0.052), 2) == Approx(120.83));
  CHECK(printed_sig((*t114.refined_B)(0), 2) == Approx(1.9e-3));
  const auto c115 = compute_guarantee(paper_example("ex4_1_115_corollary3"));
  REQUIRE(c115.feasible);
  CHECK(printed(c115.delta(0), 3) == Approx(0.013));
  CHECK(printed(*c115.eps_star, 3) == Approx(0.035));
  CHECK(printed(omega(0.035), 2) == Approx(179.52));
  CHECK(printed_sig((*c115.refined_B)(0), 2) == Approx(1.1e-2));
  // The "-" row: no ε > 0 works.
  const auto t115 = compute_guarantee(paper_example("ex4_1_115_theorem2"));
  CHECK_FALSE(t115.feasible);
  CHECK_FALSE(t115.eps_star.has_value());
  CHECK_FALSE(t115.refined_B.has_value());
  CHECK(t115.reason.find("no guarantee") != std::string::npos);
}

TEST_CASE("Table 5 (Example 4.2)", "[bounds][paper][table5]") {
  const auto g = compute_guarantee(paper_example("ex4_2_theorem2"));
  REQUIRE(g.feasible);
  CHECK(printed(g.delta(0), 2) == Approx(0.02));
  CHECK(printed(*g.eps_star, 1) == Approx(0.1));
  CHECK(printed(omega(0.1), 2) == Approx(62.83));
  // Differs: UB = |B̄| printed 1.6e-3, computed 1.546e-3 at ε = 0.1.
  CHECK(g.refined_B->norm() == Approx(1.5457555e-3).epsilon(1e-6));
}

TEST_CASE("Table 6 (Example 4.3)", "[bounds][paper][table6]") {
  const auto k = compute_guarantee(paper_example("ex4_3_known"));
  REQUIRE(k.feasible);
  CHECK(k.multipliers == std::vector<int>{3, 5});
  // Differs: δ printed 0.031 = 10 × the computed |k_i h̄_i| = 0.0031 (a decimal slip).
  CHECK(printed(k.delta(0), 4) == Approx(0.0031));
  CHECK(printed(k.delta(1), 4) == Approx(0.0031));
  // Differs: ε* printed 0.79, computed 1.2145 (cause not established).
  CHECK(*k.eps_star == Approx(1.214455722).epsilon(1e-9));
  CHECK(printed(omega(0.79), 2) == Approx(7.95));
  CHECK((*k.refined_B)(0) == Approx(3.46858e-3).epsilon(1e-5));  // printed 4.1e-3
  CHECK((*k.refined_B)(1) == Approx(2.35855e-2).epsilon(1e-5));  // printed 2.8e-2
  const auto u = compute_guarantee(paper_example("ex4_3_uncertain"));
  REQUIRE(u.feasible);
  CHECK(printed(*u.eps_star, 2) == Approx(0.36));
  CHECK(printed(omega(0.36), 2) == Approx(17.45));
  CHECK((*u.refined_B)(0) == Approx(4.67015e-3).epsilon(1e-5));  // printed 5.0e-3
  CHECK((*u.refined_B)(1) == Approx(3.19713e-2).epsilon(1e-5));  // printed 3.4e-2
}
