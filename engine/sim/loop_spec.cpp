#include "sim/loop_spec.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/delay_profile.h"
#include "core/diagonalisation.h"
#include "core/input_error.h"

namespace esv {

namespace {

bool all_finite(const Eigen::MatrixXd& m) { return m.allFinite(); }

}  // namespace

LoopSpec make_loop_spec(const CampaignSpec& spec, double epsilon) {
  const std::string& file = spec.source_file;
  LoopSpec loop;
  loop.file = file;
  const Theorem th = spec.guarantee.theorem;
  const bool sampled = is_sampled(th);
  if (sampled != (spec.algorithm.dither == Dither::Square))
    throw InputError(file, "algorithm.dither",
                     fmt::format("{} dither does not fit guarantee.theorem = {}",
                                 to_string(spec.algorithm.dither), to_string(th)));
  loop.kind = sampled ? LoopKind::SampledSquare : LoopKind::ContinuousSine;
  loop.phase_shifted = th == Theorem::Corollary2;
  loop.n = static_cast<int>(spec.algorithm.gains.size());
  if (is_one_dimensional(th) && loop.n != 1)
    throw InputError(file, "algorithm.gains", "corollaries 2 and 3 are one-dimensional");
  if (!std::isfinite(epsilon) || epsilon <= 0)
    throw InputError(file, "algorithm.epsilon", "epsilon must be finite and > 0");
  loop.epsilon = epsilon;
  if (spec.plant.H_bar.size() == 0) {
    loop.U = Eigen::MatrixXd::Identity(loop.n, loop.n);
  } else {
    try {
      loop.U = plant_diagonalisation(spec.plant).U;  // the bounds' U: same channel pairing
    } catch (const std::invalid_argument& e) {
      throw InputError(file, spec.plant.U ? "plant.U" : "plant.H_bar", e.what());
    }
  }
  loop.gains = spec.algorithm.gains;
  loop.amplitudes = spec.algorithm.amplitudes;
  loop.output_delay = spec.plant.output_delay;
  loop.input_delays = spec.plant.input_delays;
  loop.rho = spec.plant.mu * epsilon;
  loop.horizon = spec.simulation.horizon;
  loop.blowup = spec.simulation.blowup;
  if (sampled) {
    if (loop.output_delay != 0.0 || spec.plant.mu != 0.0)
      throw InputError(file, "plant.output_delay",
                       "the sampled-data loop has no output delay (output_delay = mu = 0)");
    loop.dt = sample_period(loop);
  } else if (spec.simulation.dt) {
    loop.dt = *spec.simulation.dt;
  } else {
    if (spec.simulation.steps_per_period < 1)
      throw InputError(file, "simulation.steps_per_period", "must be >= 1");
    loop.dt = epsilon / (loop.n * static_cast<double>(spec.simulation.steps_per_period));
  }
  loop.dwell_step = loop.dt;
  return loop;
}

Case nominal_case(const CampaignSpec& spec) {
  Case c;
  c.id = -1;
  c.tag = "nominal";
  c.theta_star = spec.simulation.theta_star;
  c.Q_star = spec.simulation.Q_star;
  c.H = spec.simulation.H ? *spec.simulation.H : spec.plant.H_bar;
  if (c.H.size() == 0)
    throw InputError(spec.source_file, "simulation.H",
                     "needed when plant.H_bar is not given (corollaries): the true [[h]]");
  c.theta_hat0 = spec.simulation.theta_hat0;
  c.delay = spec.simulation.delay;
  return c;
}

double estimator_start(const LoopSpec& loop) {
  const double din = loop.input_delays.size() ? loop.input_delays.maxCoeff() : 0.0;
  if (loop.kind == LoopKind::SampledSquare) return din;
  return din + loop.output_delay + loop.rho;
}

SharedOutput shared_output(const LoopSpec& loop) {
  SharedOutput out;
  const Eigen::Index n = loop.input_delays.size();
  if (loop.kind != LoopKind::ContinuousSine || n < 2 || !(loop.dt > 0)) return out;
  Eigen::Index first = 0;
  loop.input_delays.minCoeff(&first);
  out.first = static_cast<int>(first);
  out.lag.assign(static_cast<std::size_t>(n), 0);
  // The stage times themselves carry the rounding of t (a few ulps of the horizon).
  const double slack = 4 * std::numeric_limits<double>::epsilon() *
                       std::max(std::abs(loop.horizon), loop.input_delays.cwiseAbs().maxCoeff());
  for (Eigen::Index j = 0; j < n; ++j) {
    const double gap = loop.input_delays(j) - loop.input_delays(first);
    const double whole = std::nearbyint(gap * 2.0 / loop.dt);
    if (!(std::abs(gap - whole * 0.5 * loop.dt) <= slack)) return SharedOutput{};
    out.lag[static_cast<std::size_t>(j)] = static_cast<std::int64_t>(whole);
    out.deepest = std::max(out.deepest, static_cast<std::int64_t>(whole));
  }
  out.slots = 1;
  while (out.slots <= out.deepest) out.slots *= 2;
  out.shared = true;
  return out;
}

double smallest_delay(const LoopSpec& loop) {
  const double din = loop.input_delays.size() ? loop.input_delays.minCoeff() : 0.0;
  return din + loop.output_delay - loop.rho;
}

void validate(const LoopSpec& loop, const Case& c) {
  const std::string& f = loop.file;
  const int n = loop.n;
  if (n < 1) throw InputError(f, "algorithm.gains", "need at least one gain");
  auto need_len = [&](const Eigen::VectorXd& v, const char* key) {
    if (v.size() != n) throw InputError(f, key, fmt::format("has {} entries, n = {}", v.size(), n));
    if (!v.allFinite()) throw InputError(f, key, "must be finite");
  };
  need_len(loop.gains, "algorithm.gains");
  need_len(loop.amplitudes, "algorithm.amplitudes");
  need_len(loop.input_delays, "plant.input_delays");
  for (int i = 0; i < n; ++i) {
    if (loop.amplitudes(i) == 0.0)
      throw InputError(f, "algorithm.amplitudes", fmt::format("a_{} = 0: no dither", i + 1));
    if (loop.input_delays(i) < 0.0)
      throw InputError(f, "plant.input_delays", "delays must be >= 0");
  }
  if (loop.U.rows() != n || loop.U.cols() != n || !all_finite(loop.U))
    throw InputError(f, "plant.H_bar", "U must be a finite n x n matrix");
  if (!std::isfinite(loop.epsilon) || loop.epsilon <= 0)
    throw InputError(f, "algorithm.epsilon", "epsilon must be finite and > 0");
  if (!std::isfinite(loop.horizon) || loop.horizon <= 0)
    throw InputError(f, "simulation.horizon", "must be finite and > 0");
  if (!(loop.blowup > 0)) throw InputError(f, "simulation.blowup", "must be > 0");
  if (!std::isfinite(loop.output_delay) || loop.output_delay < 0)
    throw InputError(f, "plant.output_delay", "must be finite and >= 0");
  if (!std::isfinite(loop.rho) || loop.rho < 0)
    throw InputError(f, "plant.mu", "rho = mu*epsilon must be finite and >= 0");
  if (loop.kind == LoopKind::SampledSquare) {
    if (n > 30) throw InputError(f, "algorithm.gains", "sampled loop: n <= 30");
    if (loop.output_delay != 0.0 || loop.rho != 0.0)
      throw InputError(f, "plant.output_delay", "the sampled-data loop has no output delay");
  } else {
    if (!std::isfinite(loop.dt) || loop.dt <= 0)
      throw InputError(f, "simulation.dt", "must be finite and > 0");
    const double dmin = smallest_delay(loop);
    if (!(loop.dt < dmin))
      throw InputError(f, "simulation.dt",
                       fmt::format("step {} is not below the smallest delay min D_in + D - rho = "
                                   "{}: the explicit scheme needs every delay longer than a step",
                                   loop.dt, dmin));
    if (loop.horizon / loop.dt > 9e15) throw InputError(f, "simulation.horizon", "too many steps");
    // At least 4 steps per period of the fastest dither (ω_n = 2π n/ε, eq34a), the least that
    // [simulation].steps_per_period accepts: a coarser step aliases the dither it must average.
    const double fastest_period = loop.epsilon / n;
    if (loop.dt > fastest_period / 4 * (1 + 1e-12))
      throw InputError(
          f, "simulation.dt",
          fmt::format("step {:g} s is more than a quarter of the fastest dither period "
                      "epsilon/n = {:g} s (at least 4 steps per period)",
                      loop.dt, fastest_period));
  }
  // The estimator starts at D_M (eq67): a horizon that ends before one step past it simulates
  // nothing the theorem speaks of.
  const double step = loop.kind == LoopKind::SampledSquare ? sample_period(loop) : loop.dt;
  if (!(loop.horizon >= estimator_start(loop) + step))
    throw InputError(f, "simulation.horizon",
                     fmt::format("{:g} s ends before D_M + one step = {:g} s (the estimator starts "
                                 "at D_M)",
                                 loop.horizon, estimator_start(loop) + step));
  need_len(c.theta_star, "simulation.theta_star");
  need_len(c.theta_hat0, "simulation.theta_hat0");
  if (c.H.rows() != n || c.H.cols() != n || !all_finite(c.H))
    throw InputError(f, "simulation.H", fmt::format("must be a finite {0} x {0} matrix", n));
  if (!std::isfinite(c.Q_star)) throw InputError(f, "simulation.Q_star", "must be finite");
  check_delay_resolution(c.delay, loop.horizon, f, "simulation.delay.");
}

}  // namespace esv
