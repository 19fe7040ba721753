#include "judge/map_case.h"

#include <algorithm>
#include <cmath>

#include "judge/tail_windows.h"
#include "sim/batched_simulate.h"
#include "sim/simulate.h"

namespace esv::map {

const char* to_string(CaseOutcome o) {
  switch (o) {
    case CaseOutcome::Converged:
      return "converged";
    case CaseOutcome::Diverged:
      return "diverged";
    case CaseOutcome::LeftBox:
      return "left_box";
    case CaseOutcome::Undecided:
      return "undecided";
  }
  return "?";
}

MapCaseResult classify_case(const TailFigures& f, const Eigen::VectorXd& sigma) {
  MapCaseResult r;
  bool growing_above = false, growing_below = false, outside = false;
  r.settled = true;
  const auto n = f.last.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double m1 = f.previous[i], m2 = f.last[i], e0 = f.initial[i];
    r.tail = std::max(r.tail, m2);
    r.peak = std::max(r.peak, f.peak[i]);
    r.tail_ratio = std::max(r.tail_ratio, m1 > 0 ? m2 / m1 : (m2 > 0 ? INFINITY : 1.0));
    const bool growing = m2 > (1.0 + kGrowthTolerance) * m1;
    r.settled &= m2 * (1.0 + kGrowthTolerance) >= m1;
    growing_above |= growing && m2 > e0;
    growing_below |= growing && m2 <= e0;
    outside |= m2 >= sigma(static_cast<Eigen::Index>(i));
    r.box_exit |= f.peak[i] >= sigma(static_cast<Eigen::Index>(i));
  }
  if (f.blew_up || f.nonfinite || growing_above)
    r.outcome = CaseOutcome::Diverged;
  else if (outside)
    r.outcome = CaseOutcome::LeftBox;
  else if (growing_below)
    r.outcome = CaseOutcome::Undecided;
  else
    r.outcome = CaseOutcome::Converged;
  if (f.blew_up || f.nonfinite) r.tail = r.peak = INFINITY, r.box_exit = true, r.settled = false;
  return r;
}

namespace {

MapCaseResult judge(const CampaignSpec& spec, const LoopSpec& loop, const Case& c,
                    const SimResult& sim, const TailWindows& obs) {
  TailFigures f;
  f.blew_up = sim.status == SimStatus::Diverged;
  f.nonfinite = obs.saw_nonfinite();
  const Eigen::VectorXd e0 = (loop.U * (c.theta_hat0 - c.theta_star)).cwiseAbs();
  f.initial.assign(e0.data(), e0.data() + e0.size());
  f.previous = obs.previous();
  f.last = obs.last();
  f.peak = obs.peak();
  MapCaseResult r = classify_case(f, spec.guarantee.sigma);
  for (Eigen::Index i = 0; i < e0.size(); ++i) r.outside_sigma0 |= e0(i) > spec.guarantee.sigma0(i);
  return r;
}

}  // namespace

MapCaseResult evaluate_map_case(const CampaignSpec& spec, const LoopSpec& loop, const Case& c) {
  TailWindows obs(loop.n, estimator_start(loop), loop.horizon);
  const SimResult sim = simulate(loop, c, obs);
  return judge(spec, loop, c, sim, obs);
}

std::vector<MapCaseResult> evaluate_map_cases(const CampaignSpec& spec, const LoopSpec& loop,
                                              std::span<const Case> cases,
                                              const BatchedKernel& kernel) {
  std::vector<TailWindows> obs(cases.size(),
                               TailWindows(loop.n, estimator_start(loop), loop.horizon));
  const std::vector<SimResult> sims =
      simulate_batched(loop, cases, std::span<TailWindows>(obs), &kernel);
  std::vector<MapCaseResult> out;
  for (std::size_t c = 0; c < cases.size(); ++c)
    out.push_back(judge(spec, loop, cases[c], sims[c], obs[c]));
  return out;
}

}  // namespace esv::map
