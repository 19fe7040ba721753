// A stand-in for simulate + check: a synthetic error trajectory per case, run through the real
// observers and judge_case, so the runner tests exercise the same path the simulator will.
#pragma once

#include <chrono>
#include <cmath>
#include <thread>

#include "core/diagonalisation.h"
#include "judge/case_result.h"
#include "judge/checks.h"
#include "sample/sampler.h"

namespace esv::test {

// ϑ̃_i(t) = (θ̂0 - θ*)_i e^(-0.01 t) + 0.01 sin(t) against B_i(t) = B0 e^(-0.008 t) + 0.02:
// cases with |θ̂0_i - θ*_i| above about B0 violate near t = D_M.
inline constexpr double kFakeB0 = 0.45;
inline CaseResult fake_evaluate(const CampaignSpec& spec, const Case& c, bool jitter = true) {
  const int n = static_cast<int>(c.theta_star.size());
  const double t_start = 2.0;
  const auto envelope = [](int, double t) { return kFakeB0 * std::exp(-0.008 * t) + 0.02; };
  const Eigen::MatrixXd U = Eigen::MatrixXd::Identity(n, n);
  EnvelopeCheck env(n, envelope, U, t_start, spec.checks.bound_scale);
  TailMax tail(std::vector<double>(n, 400.0));
  DecayFit decay(n, t_start, 20.0);
  auto all = observe_all(env, tail, decay);
  Eigen::VectorXd th(n), err(n);
  for (int k = 0; k <= 5000; ++k) {
    const double t = 0.1 * k;
    for (int i = 0; i < n; ++i)
      err(i) = (c.theta_hat0(i) - c.theta_star(i)) * std::exp(-0.01 * t) + 0.01 * std::sin(t);
    th = c.theta_hat0;
    all(t, th.data(), err.data(), err.data(), 0.0);
  }
  GuaranteeFigures g;
  g.delta.assign(n, 0.008);
  g.omega.assign(n, 0.05);
  g.tail_bound.assign(n, 0.055);
  g.tail_start.assign(n, 400.0);
  g.refined_ub.assign(n, 0.03);
  SimulationOutcome sim;
  if (is_audited(spec, c.id)) sim.audit_error = 1e-4 * static_cast<double>(c.id % 5);
  if (jitter)  // vary the run time so that two threads complete cases out of order
    std::this_thread::sleep_for(std::chrono::microseconds(50 * ((c.id * 7919) % 13)));
  return judge_case(c, g, env.record(), tail, decay, sim, spec.checks);
}

}  // namespace esv::test
