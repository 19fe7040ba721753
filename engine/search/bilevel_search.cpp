#include "search/bilevel_search.h"

#include <algorithm>
#include <cmath>

#include "search/cmaes.h"
#include "search/parameter_space.h"
#include "sim/loop_spec.h"

namespace esv {

namespace {

// max_i simulated_i / UB_i: the outer score (the last-period max, which needs no convergence
// test to rank candidates).
double outer_score(const WorstDelayBracket& b) {
  double s = -INFINITY;
  for (const CoordinateBracket& c : b.coordinates)
    if (std::isfinite(c.simulated / c.bound)) s = std::max(s, c.simulated / c.bound);
  return s;
}

}  // namespace

double bracket_value(const WorstDelayBracket& b) {
  double v = NAN;
  for (const CoordinateBracket& c : b.coordinates) {
    const double r = c.lower / c.bound;
    if (!std::isnan(r) && !(r <= v)) v = r;
  }
  return v;
}

BilevelOutcome bilevel_search(const CampaignContext& ctx, const BilevelOptions& o) {
  const SearchSpace space(ctx.spec, ctx.guarantee, ctx.loop.horizon, ctx.loop.rho);
  const int n = ctx.guarantee.n;
  const int plant = space.dimension(DelayFamily::None);
  const int d = plant - 2 * n;  // without θ* (first n) and θ̂0 (last n)
  const auto stopped = [&] { return o.stop && o.stop->load(); };
  BilevelOutcome out;
  LinearResponseSettings cheap, full;
  cheap.bins = o.outer_bins;
  full.bins = o.bins;
  cheap.threads = full.threads = o.threads;
  cheap.kernel = full.kernel = o.kernel.batched;
  cheap.scalar = full.scalar = o.kernel.batched == nullptr;

  const auto plant_case = [&](const Eigen::VectorXd& x, std::int64_t id) {
    std::vector<double> u(static_cast<std::size_t>(plant), 0.5);
    for (int k = 0; k < d; ++k) u[static_cast<std::size_t>(n + k)] = x(k);
    return space.decode(u, DelayFamily::None, id);
  };
  double best_score = -INFINITY;
  Case best = nominal_case(ctx.spec);
  const auto consider = [&](const Case& c) {
    const WorstDelayBracket b = worst_delay_bracket(ctx, c, cheap, false, 0);
    out.simulations += b.simulations;
    ++out.outer_candidates;
    const double s = outer_score(b);
    if (s > best_score) {
      best_score = s;
      best = c;
      out.trace.push_back({out.simulations, s});
    }
    if (o.tick) o.tick(b.simulations);
    return s;
  };
  // The nominal plant costs what any candidate does: one cheap kernel.
  const std::int64_t cost = 1 + cheap.bins + n;
  consider(nominal_case(ctx.spec));
  if (d > 0 && d <= 3)
    for (int corner = 0; corner < (1 << d) && out.simulations + cost <= o.budget && !stopped();
         ++corner) {
      Eigen::VectorXd x(d);
      for (int k = 0; k < d; ++k) x(k) = (corner >> k) & 1 ? 1.0 : 0.0;
      consider(plant_case(x, out.outer_candidates));
    }
  if (d > 0) {
    Cmaes es(Eigen::VectorXd::Constant(d, 0.5), 0.3, o.seed ^ 0x42494c56u);
    while (!es.stalled() && !stopped() && out.simulations + cost * es.lambda() <= o.budget) {
      const std::vector<Eigen::VectorXd>& xs = es.ask();
      std::vector<double> f;
      for (const Eigen::VectorXd& x : xs)
        f.push_back(-consider(plant_case(x, out.outer_candidates)));
      es.tell(f);
    }
  }
  out.interrupted = stopped();
  if (out.interrupted) return out;
  out.bracket = worst_delay_bracket(ctx, best, full, true, o.polish);
  out.simulations += out.bracket.simulations;
  if (o.tick) o.tick(out.bracket.simulations);
  out.best_value = bracket_value(out.bracket);
  out.found = !std::isnan(out.best_value);
  return out;
}

}  // namespace esv
