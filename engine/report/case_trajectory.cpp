#include "report/case_trajectory.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "judge/checks.h"
#include "sim/simulate.h"

namespace esv {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// NaN-ignoring min/max that keep NaN only while nothing was seen.
void lower(double& slot, double v) {
  if (std::isnan(slot) || v < slot) slot = v;
}
void raise(double& slot, double v) {
  if (std::isnan(slot) || v > slot) slot = v;
}

struct EnvelopeOfCase {
  const Guarantee& g;
  Eigen::VectorXd initial;  // |ϑ̃(D_M)| = |U (θ̂0 - θ*)| (θ̂ frozen until D_M)
  double scale;
  double operator()(int i, double t) const { return scale * g.envelope(i, t, initial(i)); }
};

std::size_t bucket_of(double t, double width, std::size_t count) {
  const double k = std::floor(t / width);
  if (!(k >= 0)) return 0;
  return std::min(static_cast<std::size_t>(k), count - 1);
}

// Coarse run: fills the buckets and the worst ratio, keeps ϑ̃ at every step for the comparison.
struct CoarseObserver {
  CaseTrajectory& tr;
  const EnvelopeOfCase& env;
  double width;
  std::vector<double> t, v;  // times and ϑ̃ (n per step)
  void operator()(const StepView& s) {
    const int n = tr.n;
    t.push_back(s.t);
    v.insert(v.end(), s.vartheta_err.begin(), s.vartheta_err.end());
    TrajectoryBucket& b = tr.buckets[bucket_of(s.t, width, tr.buckets.size())];
    ++b.steps;
    const bool zoom = s.t >= tr.zoom_begin && s.t <= tr.zoom_end;
    if (zoom) tr.zoom_t.push_back(s.t);
    for (int i = 0; i < n; ++i) {
      const double e = s.vartheta_err[i], a = std::abs(e);
      raise(b.max_abs[i], std::isnan(a) ? kInf : a);
      lower(b.min_abs[i], std::isnan(a) ? kInf : a);
      const double bound = s.t < tr.D_M ? kNaN : env(i, s.t);
      if (zoom) {
        tr.zoom_abs.push_back(a);
        tr.zoom_bound.push_back(bound);
      }
      if (s.t < tr.D_M) continue;
      lower(b.min_bound[i], bound);
      const double margin = std::isfinite(e) ? bound - a : -kInf;
      lower(b.min_margin[i], margin);
      if (margin < tr.min_margin) tr.min_margin = margin;
      const double r = std::isfinite(e) ? detail::bound_ratio(e, bound) : kInf;
      if (r > tr.worst_ratio || tr.worst_coordinate < 0) {
        tr.worst_ratio = r;
        tr.worst_coordinate = i;
        tr.worst_time = s.t;
      }
    }
  }
};

// Half-step run: compares with the coarse run at the shared times; its own worst ratio.
struct FineObserver {
  CaseTrajectory& tr;
  const EnvelopeOfCase& env;
  const CoarseObserver& coarse;
  double width, tol;
  std::size_t k = 0;
  void operator()(const StepView& s) {
    const int n = tr.n;
    if (s.t >= tr.D_M)
      for (int i = 0; i < n; ++i) {
        const double e = s.vartheta_err[i];
        const double bound = env(i, s.t);
        const double r = std::isfinite(e) ? detail::bound_ratio(e, bound) : kInf;
        tr.worst_ratio_half_step = std::max(tr.worst_ratio_half_step, r);
        tr.min_margin_half_step =
            std::min(tr.min_margin_half_step, std::isfinite(e) ? bound - std::abs(e) : -kInf);
      }
    while (k < coarse.t.size() && coarse.t[k] < s.t - tol) ++k;
    if (k >= coarse.t.size() || std::abs(coarse.t[k] - s.t) > tol) return;
    TrajectoryBucket& b = tr.buckets[bucket_of(s.t, width, tr.buckets.size())];
    for (int i = 0; i < n; ++i) {
      double d = std::abs(s.vartheta_err[i] - coarse.v[k * n + i]);
      if (std::isnan(d)) d = kInf;
      raise(b.halving_diff[i], d);
      tr.halving_max[i] = std::max(tr.halving_max[i], d);
      if (s.t >= tr.tail_start[i]) tr.halving_tail_max[i] = std::max(tr.halving_tail_max[i], d);
    }
  }
};

}  // namespace

CaseTrajectory trace_case(const CampaignContext& ctx, const Case& c, int buckets,
                          double zoom_center, double zoom_half_width) {
  if (buckets < 1) throw std::invalid_argument("trace_case: buckets must be >= 1");
  const Guarantee& g = ctx.guarantee;
  const int n = g.n;
  CaseTrajectory tr;
  tr.id = c.id;
  tr.n = n;
  tr.dt = ctx.loop.dt;
  tr.D_M = g.D_M;
  tr.horizon = ctx.loop.horizon;
  tr.bound_scale = ctx.spec.checks.bound_scale;
  for (int i = 0; i < n; ++i) tr.omega.push_back(tr.bound_scale * g.Omega(i));
  tr.tail_start = ctx.figures.tail_start;
  tr.min_margin = kInf;
  tr.min_margin_half_step = kInf;
  tr.halving_max.assign(n, 0.0);
  tr.halving_tail_max.assign(n, 0.0);
  if (std::isfinite(zoom_center)) {
    tr.zoom_begin = std::max(0.0, zoom_center - zoom_half_width);
    tr.zoom_end = std::min(tr.horizon, zoom_center + zoom_half_width);
  } else {
    tr.zoom_begin = kInf;  // empty window
    tr.zoom_end = -kInf;
  }
  const double width = tr.horizon / buckets;
  tr.buckets.resize(buckets);
  for (int k = 0; k < buckets; ++k) {
    auto& b = tr.buckets[k];
    b.t_begin = k * width;
    b.t_end = (k + 1) * width;
    for (auto* v : {&b.max_abs, &b.min_abs, &b.min_bound, &b.min_margin, &b.halving_diff})
      v->assign(n, kNaN);
  }
  const EnvelopeOfCase env{g, (g.U * (c.theta_hat0 - c.theta_star)).cwiseAbs(), tr.bound_scale};

  CoarseObserver coarse{tr, env, width, {}, {}};
  const SimResult sim = simulate(ctx.loop, c, coarse);
  tr.diverged = sim.status == SimStatus::Diverged;
  tr.half_step_run = ctx.loop.kind == LoopKind::ContinuousSine && !tr.diverged;
  if (tr.half_step_run) {
    FineObserver fine{tr, env, coarse, width, 1e-9 * ctx.loop.dt};
    const SimResult half = simulate(ctx.audit_loop, c, fine);
    if (half.status == SimStatus::Diverged) {
      std::fill(tr.halving_max.begin(), tr.halving_max.end(), kInf);
      std::fill(tr.halving_tail_max.begin(), tr.halving_tail_max.end(), kInf);
    }
  } else {
    tr.worst_ratio_half_step = kNaN;
    tr.min_margin_half_step = kNaN;
    std::fill(tr.halving_max.begin(), tr.halving_max.end(), kNaN);
    std::fill(tr.halving_tail_max.begin(), tr.halving_tail_max.end(), kNaN);
  }
  return tr;
}

void write_trajectory_csv(const std::string& path, const CaseTrajectory& tr) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  fmt::print(f,
             "# case {}: per time bucket, extremes over the steps in it (dt = {:.17g} s); "
             "bounds and margins from D_M = {:.17g} s on; halving_diff = max |vartheta(dt) - "
             "vartheta(dt/2)| (nan: no half-step run); bound_scale = {:.17g}\n",
             tr.id, tr.dt, tr.D_M, tr.bound_scale);
  fmt::print(f, "t_begin,t_end,steps");
  for (int i = 1; i <= tr.n; ++i)
    fmt::print(
        f, ",abs_max_{0},abs_min_{0},bound_min_{0},omega_{0},margin_min_{0},halving_diff_{0}", i);
  fmt::print(f, "\n");
  for (const auto& b : tr.buckets) {
    fmt::print(f, "{:.17g},{:.17g},{}", b.t_begin, b.t_end, b.steps);
    for (int i = 0; i < tr.n; ++i)
      fmt::print(f, ",{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}", b.max_abs[i], b.min_abs[i],
                 b.min_bound[i], tr.omega[i], b.min_margin[i], b.halving_diff[i]);
    fmt::print(f, "\n");
  }
  if (std::fclose(f) != 0) throw std::runtime_error("cannot write " + path);
}

void write_zoom_csv(const std::string& path, const CaseTrajectory& tr) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  fmt::print(f, "# case {}: every step in [{:.17g}, {:.17g}] s; bound_i nan before D_M\n", tr.id,
             tr.zoom_begin, tr.zoom_end);
  fmt::print(f, "t");
  for (int i = 1; i <= tr.n; ++i) fmt::print(f, ",abs_{0},bound_{0}", i);
  fmt::print(f, "\n");
  for (std::size_t k = 0; k < tr.zoom_t.size(); ++k) {
    fmt::print(f, "{:.17g}", tr.zoom_t[k]);
    for (int i = 0; i < tr.n; ++i)
      fmt::print(f, ",{:.17g},{:.17g}", tr.zoom_abs[k * tr.n + i], tr.zoom_bound[k * tr.n + i]);
    fmt::print(f, "\n");
  }
  if (std::fclose(f) != 0) throw std::runtime_error("cannot write " + path);
}

}  // namespace esv
