// Properties of the bounds engine that hold whatever the inputs (docs/theory.md §2-4).
#include <catch2/catch.hpp>
#include <cmath>

#include "bounds/assumptions.h"
#include "bounds/conditions.h"
#include "bounds/epsilon_star.h"
#include "bounds/guarantee.h"
#include "bounds/paper_examples.h"
#include "bounds/refined_bound.h"

using namespace esv;

namespace {
FormulaInputs inputs_of(const std::string& name, FormulaVariant v = FormulaVariant::Printed) {
  return check_assumptions(paper_example(name), v).formula;
}
}  // namespace

TEST_CASE("Phi2 increases with epsilon", "[bounds][properties]") {
  for (const auto& name : paper_example_names()) {
    const CampaignSpec s = paper_example(name);
    const FormulaInputs in = inputs_of(name);
    Eigen::VectorXd prev;
    for (double eps = 1e-4; eps < 2.0; eps *= 1.3) {
      const Eigen::VectorXd phi2 =
          evaluate_conditions(in, eps, s.guarantee.sigma0, s.guarantee.sigma).Phi2;
      if (prev.size()) CHECK((phi2.array() > prev.array()).all());
      prev = phi2;
    }
  }
}

TEST_CASE("the conditions flip at epsilon*", "[bounds][properties]") {
  for (const auto& name : paper_example_names()) {
    const CampaignSpec s = paper_example(name);
    const FormulaInputs in = inputs_of(name);
    const EpsilonStar es = epsilon_star(in, s.guarantee.sigma0, s.guarantee.sigma);
    if (!es.value) continue;
    INFO(name << " eps* = " << *es.value);
    CHECK(evaluate_conditions(in, *es.value * (1 - 1e-9), s.guarantee.sigma0, s.guarantee.sigma)
              .holds());
    CHECK(evaluate_conditions(in, *es.value, s.guarantee.sigma0, s.guarantee.sigma).holds());
    CHECK_FALSE(
        evaluate_conditions(in, *es.value * (1 + 1e-9), s.guarantee.sigma0, s.guarantee.sigma)
            .holds());
  }
}

TEST_CASE("refined UB never exceeds the one-shot Omega", "[bounds][properties]") {
  for (const auto& name : paper_example_names()) {
    for (auto v : {FormulaVariant::Printed, FormulaVariant::Proof}) {
      const Guarantee g = compute_guarantee(paper_example(name), std::nullopt, v);
      if (!g.feasible) continue;
      INFO(name);
      REQUIRE(g.refined_B.has_value());
      CHECK((g.refined_B->array() <= g.Omega.array()).all());
      // and every round of the trace improves on the one before
      for (std::size_t r = 1; r < g.trace.size(); ++r)
        CHECK((g.trace[r].bound.array() < g.trace[r - 1].bound.array()).all());
      // Φ2 = 0 at each round's σ̄ (step 1 of docs/theory.md §4)
      for (const auto& step : g.trace) {
        const auto c = evaluate_conditions(g.inputs, g.epsilon, step.sigma0, step.sigma);
        CHECK(c.Phi2.cwiseAbs().maxCoeff() < 1e-12);
      }
    }
  }
}

TEST_CASE("a deliberately small sigma is caught", "[bounds][properties]") {
  // Ex 3.2 at ε = 1/4 needs σ̄ >= the least fixed point (about 0.88): 0.6 must fail.
  CampaignSpec s = paper_example("ex3_2_theorem1");
  s.guarantee.sigma = Eigen::VectorXd::Constant(2, 0.6);
  const Guarantee g = compute_guarantee(s);
  CHECK_FALSE(g.feasible);
  CHECK(g.reason.find("Phi2") != std::string::npos);
  CHECK(std::isinf(g.envelope(0, 100.0, 0.5)));
}

TEST_CASE("1-D Theorem 1 with kappa = 0 equals Corollary 2 with h_m = h_M",
          "[bounds][properties]") {
  CampaignSpec t = paper_example("ex3_1_theorem1");
  t.plant.kappa = 0.0;
  CampaignSpec c = paper_example("ex3_1_corollary2");
  c.plant.h_m = c.plant.h_M = 2.0;
  for (double eps : {0.02, 0.1, 0.5}) {
    const auto a = evaluate_conditions(check_assumptions(t, FormulaVariant::Proof).formula, eps,
                                       t.guarantee.sigma0, t.guarantee.sigma);
    const auto b = evaluate_conditions(check_assumptions(c, FormulaVariant::Proof).formula, eps,
                                       c.guarantee.sigma0, c.guarantee.sigma);
    CHECK(a.Phi1(0) == Approx(b.Phi1(0)).epsilon(1e-12));
    CHECK(a.Phi2(0) == Approx(b.Phi2(0)).epsilon(1e-12));
    CHECK(a.Omega(0) == Approx(b.Omega(0)).epsilon(1e-12));
    CHECK(a.W(0) == Approx(b.W(0)).epsilon(1e-12));
    CHECK(a.g(0) == Approx(b.g(0)).epsilon(1e-12));
  }
  // Same for Theorem 2 vs Corollary 3 (sampled-data, 1-D).
  CampaignSpec t2 = paper_example("ex4_1_113_theorem2");
  CampaignSpec c3 = paper_example("ex4_1_113_corollary3");
  for (double eps : {0.01, 0.07}) {
    const auto a = evaluate_conditions(check_assumptions(t2, FormulaVariant::Proof).formula, eps,
                                       t2.guarantee.sigma0, t2.guarantee.sigma);
    const auto b = evaluate_conditions(check_assumptions(c3, FormulaVariant::Proof).formula, eps,
                                       c3.guarantee.sigma0, c3.guarantee.sigma);
    CHECK(a.Phi2(0) == Approx(b.Phi2(0)).epsilon(1e-12));
    CHECK(a.Omega(0) == Approx(b.Omega(0)).epsilon(1e-12));
  }
}

TEST_CASE("printed and proof variants agree when kappa = 0 and differ otherwise",
          "[bounds][properties]") {
  for (const auto& name : paper_example_names()) {
    const CampaignSpec s = paper_example(name);
    const Guarantee p = compute_guarantee(s, std::nullopt, FormulaVariant::Printed);
    const Guarantee q = compute_guarantee(s, std::nullopt, FormulaVariant::Proof);
    const bool theorem = !is_one_dimensional(s.guarantee.theorem);
    INFO(name);
    if (!theorem || s.plant.kappa == 0.0) {
      CHECK(p.eps_star == q.eps_star);
      if (p.refined_B) CHECK(*p.refined_B == *q.refined_B);
    } else if (p.eps_star && q.eps_star) {
      // ||σ̄|| vs ||a||: here ||σ̄|| > ||a||, so the proof form is the smaller (larger ε*).
      CHECK(*q.eps_star > *p.eps_star);
    }
  }
}

TEST_CASE("envelope: three windows, continuity, decay to Omega", "[bounds][envelope]") {
  const Guarantee g = compute_guarantee(paper_example("ex3_2_theorem1"));
  REQUIRE(g.feasible);
  const double x = 0.5;
  for (int i = 0; i < 2; ++i) {
    const double t1 = g.D_M + g.epsilon, t2 = g.D_M + g.D_iM(i) + g.epsilon;
    CHECK(g.envelope(i, g.D_M, x) == Approx(x + 2 * g.g(i)));
    CHECK(g.envelope(i, 0.0, x) == Approx(x + 2 * g.g(i)));
    // eq65a: every window's bound is below σ̄_i
    for (double t = 0; t < 5000; t += 0.5) CHECK(g.envelope(i, t, x) < g.sigma(i));
    // third window at its start: e^(δ D_iM) Ξ + Ω, >= the second window's value
    const double Xi = x + 3 * g.g(i);
    CHECK(g.envelope(i, t2 + 1e-9, x) ==
          Approx(std::exp(g.delta(i) * g.D_iM(i)) * Xi + g.Omega(i)).epsilon(1e-9));
    CHECK(g.envelope(i, t1 + 1e-9, x) > g.envelope(i, t1 - 1e-9, x));
    CHECK(g.envelope(i, 1e7, x) == Approx(g.Omega(i)).epsilon(1e-12));
    // larger initial error, larger bound; outside σ̄0: no guarantee
    CHECK(g.envelope(i, 300.0, 0.4) < g.envelope(i, 300.0, 0.5));
    CHECK(std::isinf(g.envelope(i, 300.0, 0.51)));
    // Remark 2
    const double dO = 0.1 * g.Omega(i);
    const double T = g.finite_time(i, dO);
    CHECK(g.envelope(i, T, g.sigma0(i)) == Approx(g.Omega(i) + dO).epsilon(1e-9));
    CHECK(g.envelope(i, T + 1.0, g.sigma0(i)) < g.Omega(i) + dO);
    CHECK(g.envelope(i, T - 1.0, g.sigma0(i)) > g.Omega(i) + dO);
  }
}

TEST_CASE("corollary envelope: decay at |k| h_m, factor e^(|k| h_M D_M)", "[bounds][envelope]") {
  const Guarantee g = compute_guarantee(paper_example("ex3_1_corollary2"));
  REQUIRE(g.feasible);
  CHECK(g.delta(0) == Approx(0.003));
  CHECK(g.growth_rate(0) == Approx(0.009));
  const double D = g.D_M, e = g.epsilon, x = 0.5, t = 800.0;
  const double Delta = 2 * 0.003 / 0.3 * (0.5 + 3.0 / 2 * 1.3 * 1.3);  // eq109
  const double W = e * (0.3 + (2 + 8 * 0.01) * 1.3) * Delta / 0.6 +
                   0.01 * 4 * M_PI * (0.3 + 0.01 * M_PI * 0.3 + 1.0);
  // eq81, third window
  const double expect =
      std::exp(-0.003 * (t - 2 * D - e)) * std::exp(0.009 * D) * (x + 1.5 * e * Delta) +
      std::exp(0.009 * D) * W + e * Delta / 2;
  CHECK(g.envelope(0, t, x) == Approx(expect).epsilon(1e-12));
  // eq81, second window
  const double t2 = D + e + 1.0;
  const double expect2 = (1 + 0.009 * D) * (x + 1.5 * e * Delta) + 0.009 * D * W + e * Delta / 2;
  CHECK(g.envelope(0, t2, x) == Approx(expect2).epsilon(1e-12));
}

TEST_CASE("theta-coordinate bounds use |b_ji|", "[bounds][envelope]") {
  const Guarantee g = compute_guarantee(paper_example("ex3_3_known"));
  REQUIRE(g.refined_B_theta);
  for (int i = 0; i < 2; ++i) {
    double s = 0;
    for (int j = 0; j < 2; ++j) s += std::abs(g.U(j, i)) * (*g.refined_B)(j);
    CHECK((*g.refined_B_theta)(i) == Approx(s));
  }
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(2, 0.5);
  CHECK(g.envelope_theta(0, 1e8, x) == Approx(g.Omega_theta(0)).epsilon(1e-9));
}

TEST_CASE("epsilon from q, admissibility and the default epsilon", "[bounds][epsilon]") {
  CampaignSpec s = paper_example("ex3_2_theorem1");
  s.algorithm.epsilon.reset();
  s.algorithm.q = 3;
  const Guarantee g = compute_guarantee(s);
  CHECK(g.epsilon == Approx(1.0 / 6.0));
  CHECK(g.epsilon_source == "algorithm.q");
  s.algorithm.q.reset();
  const Guarantee d = compute_guarantee(s);  // neither: largest admissible ε <= ε* = 0.315
  CHECK(d.epsilon == Approx(0.25));
  CHECK(d.feasible);
  // Corollary 2: any ε, so the default is ε* itself.
  CampaignSpec c = paper_example("ex3_1_corollary2");
  c.algorithm.epsilon.reset();
  const Guarantee cg = compute_guarantee(c);
  CHECK(cg.epsilon == *cg.eps_star);
  CHECK(cg.feasible);
  // ε above ε* is not an input error but "no guarantee".
  const Guarantee big = compute_guarantee(paper_example("ex3_2_theorem1"), 0.5);
  CHECK_FALSE(big.feasible);
  CHECK(big.eps_star.has_value());
}

TEST_CASE("Remark 3 step 1 reports divergence instead of a number", "[bounds][properties]") {
  const CampaignSpec s = paper_example("ex4_1_115_theorem2");
  const FormulaInputs in = check_assumptions(s, FormulaVariant::Printed).formula;
  CHECK_FALSE(least_sigma(in, 0.01, s.guarantee.sigma0).has_value());
  const RefinedBound r = refine_bound(in, 0.01, s.guarantee.sigma0, 1e-3, 1e-3);
  CHECK_FALSE(r.B.has_value());
  CHECK(r.stop_reason.find("no solution") != std::string::npos);
}

TEST_CASE("finite time of Remark 2 with the file's margin", "[bounds][envelope]") {
  CampaignSpec s = paper_example("ex3_3_known");
  const Guarantee g = compute_guarantee(s);
  REQUIRE(g.finite_time_T.size() == 2);
  for (int i = 0; i < 2; ++i)
    CHECK(g.finite_time_T(i) == Approx(g.finite_time(i, 0.1 * g.Omega(i))));
  s.guarantee.finite_time_margin = 0.5;
  const Guarantee h = compute_guarantee(s);
  CHECK(h.finite_time_T(0) < g.finite_time_T(0));
}
