#include "bounds/refined_bound.h"

#include <fmt/core.h>

#include <cmath>

#include "bounds/conditions.h"

namespace esv {

namespace {
constexpr int kMaxFixedPointIterations = 1'000'000;
constexpr int kMaxRounds = 100'000;
}  // namespace

std::optional<Eigen::VectorXd> least_sigma(const FormulaInputs& in, double epsilon,
                                           const Eigen::VectorXd& sigma0, int* iterations) {
  Eigen::VectorXd s = sigma0;
  const double limit = 1e6 * std::max(1.0, sigma0.maxCoeff());
  for (int it = 1; it <= kMaxFixedPointIterations; ++it) {
    const ConditionValues v = evaluate_conditions(in, epsilon, sigma0, s);
    const Eigen::VectorXd next = s + v.Phi2;  // F(σ̄) >= σ̄0 and increasing: the sequence rises
    if (!next.allFinite() || next.maxCoeff() > limit) return std::nullopt;
    const double step = (next - s).cwiseAbs().maxCoeff();
    s = next;
    if (step <= 1e-15 * s.cwiseAbs().maxCoeff()) {
      if (iterations) *iterations = it;
      return s;
    }
  }
  return std::nullopt;  // no convergence in the budget: treat as no fixed point
}

RefinedBound refine_bound(const FormulaInputs& in, double epsilon, const Eigen::VectorXd& sigma0,
                          double beta, double gamma) {
  RefinedBound out;
  Eigen::VectorXd s0 = sigma0;
  for (int round = 0; round < kMaxRounds; ++round) {
    RefinementStep step;
    step.sigma0 = s0;
    const std::optional<Eigen::VectorXd> s =
        least_sigma(in, epsilon, s0, &step.fixed_point_iterations);
    if (!s) {
      out.stop_reason = fmt::format(
          "round {}: Phi2 = 0 has no solution above sigma0 (the "
          "fixed-point iteration diverges)",
          round + 1);
      // Round 1: no bound. Later rounds start from a smaller σ̄0, where F is smaller, so this
      // should not happen; if it does, keep the last bound that was established.
      if (!out.trace.empty()) out.B = out.trace.back().bound;
      return out;
    }
    step.sigma = *s;
    step.bound = evaluate_conditions(in, epsilon, s0, *s).Omega;
    out.trace.push_back(step);
    if (out.trace.size() >= 2) {
      const Eigen::VectorXd& prev = out.trace[out.trace.size() - 2].bound;
      if (((prev - step.bound).array() < gamma).all()) {
        out.B = step.bound;
        out.stop_reason =
            fmt::format("every B_i fell by less than gamma = {} in round {}", gamma, round + 1);
        return out;
      }
    }
    if (!((step.bound.array() < (s0.array() - beta))).all()) {
      out.B = step.bound;
      out.stop_reason =
          fmt::format("round {}: not every B_i < sigma0_i - beta (beta = {})", round + 1, beta);
      return out;
    }
    s0 = (step.bound.array() + beta).matrix();
  }
  out.B = out.trace.back().bound;
  out.stop_reason = "round limit reached";
  return out;
}

}  // namespace esv
