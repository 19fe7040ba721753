#include "search/worst_delay.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "judge/case_checks.h"
#include "search/cmaes.h"
#include "search/parallel_evaluate.h"
#include "sim/batched_simulate.h"
#include "sim/simulate.h"

namespace esv {

namespace {

// One run of ΔD*_i: on the campaign's loop (judged and recorded), at 2ρ, or at dt/2.
enum class Run { Judged, Double, Half };

struct RunOutcome {
  std::vector<double> last;  // LastPeriodRecorder values
  std::vector<double> period_max;
  CaseResult judged;  // Run::Judged only
};

RunOutcome run_worst(const CampaignContext& ctx, const Case& c, Run kind, int phases) {
  LoopSpec loop = kind == Run::Half ? ctx.audit_loop : ctx.loop;
  if (kind == Run::Double) loop.rho *= 2.0;
  const int p = kind == Run::Half ? 2 * phases : phases;
  LastPeriodRecorder rec = last_period_recorder(loop, p);
  RunOutcome out;
  if (kind == Run::Judged) {
    CaseChecks checks = make_case_checks(ctx, c);
    const auto both = [&](const StepView& s) {
      checks(s);
      rec(s);
    };
    const SimResult sim = simulate(loop, c, both);
    out.judged = judge_checks(ctx, c, checks, sim, NAN);
  } else {
    const SimResult sim = simulate(loop, c, rec);
    if (sim.status != SimStatus::Completed)
      throw std::runtime_error("worst ΔD: the run at 2ρ or dt/2 diverged");
  }
  if (kind == Run::Half) {  // the nodes of the coarse grid: every other fine node
    std::vector<double> coarse(static_cast<std::size_t>(loop.n * phases));
    for (int i = 0; i < loop.n; ++i)
      for (int m = 0; m < phases; ++m)
        coarse[static_cast<std::size_t>(i * phases + m)] =
            rec.values[static_cast<std::size_t>(i * p + 2 * m)];
    out.last = std::move(coarse);
  } else {
    out.last = std::move(rec.values);
  }
  out.period_max = std::move(rec.period_max);
  return out;
}

// The mean level of pieces profile p on each of `bins` equal bins of its period.
std::vector<double> bin_means(const DelayProfileSpec& p, int bins) {
  const std::size_t k = p.breaks.size();
  std::vector<double> mean(static_cast<std::size_t>(bins), 0.0);
  for (std::size_t q = 0; q < k; ++q) {
    // Piece q covers [breaks[q], breaks[q + 1]) (the last wraps to breaks[0] + 1).
    const double lo = p.breaks[q], hi = q + 1 < k ? p.breaks[q + 1] : p.breaks[0] + 1.0;
    for (int j = 0; j < 2 * bins; ++j) {  // bins of [0, 2): the wrapped piece's part too
      const double a = static_cast<double>(j) / bins, b = static_cast<double>(j + 1) / bins;
      const double overlap = std::min(hi, b) - std::max(lo, a);
      if (overlap > 0)
        mean[static_cast<std::size_t>(j % bins)] += p.piece_levels[q] * overlap * bins;
    }
  }
  return mean;
}

// ΔD*'s switches shifted by up to one bin each (u_k in [0, 1] -> (2 u_k - 1) / bins of the
// period), in their cyclic order; nullopt when two would cross (another profile's structure).
std::optional<DelayProfileSpec> shifted(const DelayProfileSpec& p, const Eigen::VectorXd& u,
                                        int bins) {
  const std::size_t k = p.breaks.size();
  std::vector<std::pair<double, std::size_t>> at(k);
  for (std::size_t q = 0; q < k; ++q) {
    double b = p.breaks[q] + (2.0 * u(static_cast<Eigen::Index>(q)) - 1.0) / bins;
    b -= std::floor(b);
    at[q] = {b, q};
  }
  std::sort(at.begin(), at.end());
  for (std::size_t q = 0; q < k; ++q)  // a rotation of 0..k-1: no two switches crossed
    if (at[q].second != (at[0].second + q) % k || (q > 0 && !(at[q].first > at[q - 1].first)))
      return std::nullopt;
  DelayProfileSpec out = p;
  for (std::size_t q = 0; q < k; ++q) {
    out.breaks[q] = at[q].first;
    out.piece_levels[q] = p.piece_levels[at[q].second];
  }
  return out;
}

// max |ϑ̃_i| over the last whole period of each case on ctx.loop (+inf: diverged), on the lanes
// as the response's pulses (one kernel class: pieces profiles), whole SIMD batches per thread.
std::vector<double> last_period_maxima(const CampaignContext& ctx, const std::vector<Case>& cases,
                                       int i, int phases, const LinearResponseSettings& s) {
  const LoopSpec& loop = ctx.loop;
  const auto top = [&](const LastPeriodRecorder& rec, const SimResult& sim) {
    if (sim.status != SimStatus::Completed) return std::numeric_limits<double>::infinity();
    double t = 0.0;
    for (int m = 0; m < phases; ++m)
      t = std::max(t, std::abs(rec.values[static_cast<std::size_t>(i * phases + m)]));
    return t;
  };
  if (s.scalar || loop.n > kMaxBatchedDimension)
    return evaluate_in_parallel(cases, s.threads, [&](const Case& c) {
      LastPeriodRecorder rec = last_period_recorder(loop, phases);
      const SimResult sim = simulate(loop, c, rec);
      return top(rec, sim);
    });
  const BatchedKernel* kernel = s.kernel ? s.kernel : &default_batched_kernel();
  std::vector<std::size_t> firsts;
  for (std::size_t q = 0; q < cases.size(); q += static_cast<std::size_t>(kernel->lanes))
    firsts.push_back(q);
  const auto parts = evaluate_in_parallel(firsts, s.threads, [&](std::size_t q0) {
    const std::size_t count = std::min(cases.size() - q0, static_cast<std::size_t>(kernel->lanes));
    const std::span<const Case> chunk(cases.data() + q0, count);
    std::vector<LastPeriodRecorder> recs(count, last_period_recorder(loop, phases));
    const std::vector<SimResult> sims =
        simulate_batched(loop, chunk, std::span<LastPeriodRecorder>(recs), kernel);
    std::vector<double> out(count);
    for (std::size_t k = 0; k < count; ++k) out[k] = top(recs[k], sims[k]);
    return out;
  });
  std::vector<double> out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

}  // namespace

// CMA-ES over ΔD*_i's switching times (each within a bin of where the kernel put it), maximising
// the full loop's last-period max of |ϑ̃_i|: the second-order part the first-order maximiser
// cannot see. Starts from (and keeps) ΔD*_i itself; `budget` runs, whole generations.
DelayProfileSpec polish_worst(const CampaignContext& ctx, const Case& at, int i,
                              const DelayProfileSpec& start, int bins, int phases, int budget,
                              const LinearResponseSettings& settings, std::uint64_t seed,
                              std::int64_t& simulations) {
  const auto k = static_cast<int>(start.breaks.size());
  if (budget <= 0 || k < 2) return start;
  DelayProfileSpec best_profile = start;
  double best = -std::numeric_limits<double>::infinity();
  Cmaes es(Eigen::VectorXd::Constant(k, 0.5), 0.15, seed);
  // The first generation carries ΔD*_i itself beside CMA-ES's points (one batch of lanes).
  bool first = true;
  for (int used = 0; used + es.lambda() + 1 <= budget && !es.stalled();) {
    const std::vector<Eigen::VectorXd>& xs = es.ask();
    std::vector<std::optional<DelayProfileSpec>> profiles;
    for (const Eigen::VectorXd& x : xs) profiles.push_back(shifted(start, x, bins));
    std::vector<Case> cases;
    if (first) {
      cases.push_back(at);
      cases.back().delay = start;
    }
    for (const auto& p : profiles)
      if (p) {
        cases.push_back(at);
        cases.back().delay = *p;
      }
    const std::vector<double> values = last_period_maxima(ctx, cases, i, phases, settings);
    simulations += static_cast<std::int64_t>(cases.size());
    used += static_cast<int>(cases.size());
    std::size_t v = 0;
    if (first) {
      best = values[v++];
      first = false;
    }
    std::vector<double> minimise(profiles.size());
    for (std::size_t q = 0; q < profiles.size(); ++q) {
      minimise[q] = std::numeric_limits<double>::infinity();
      if (!profiles[q]) continue;
      const double value = values[v++];
      minimise[q] = -value;
      if (value > best) best = value, best_profile = *profiles[q];
    }
    es.tell(minimise);
  }
  return best_profile;
}

namespace {

// Case `at` with ΔD = p, started at the kernel's prediction of its steady state instead of θ*:
// θ̂0 = θ* + U^T v, v_k the mean over the period of ϑ̃⁰_k + scale·L_k (L_k the first-order
// response of ϑ̃_k to p). The lim sup does not depend on the start; what is left of the transient
// is the prediction's error (its second-order part), a hundredth of the offset ΔD builds up,
// so the runs settle in a few time constants of the loop instead of many.
Case warm_start(const Case& at, const LinearResponse& r, const Eigen::MatrixXd& U,
                const DelayProfileSpec& p, double scale) {
  const std::vector<double> levels = bin_means(p, r.bins);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(r.n);
  for (int k = 0; k < r.n; ++k)
    for (int m = 0; m < r.phases; ++m) {
      double l = 0.0;
      for (int j = 0; j < r.bins; ++j) l += levels[static_cast<std::size_t>(j)] * r.g(k, m, j);
      v(k) += (r.at(r.base, k, m) + scale * l) / r.phases;
    }
  Case c = at;
  c.delay = p;
  c.theta_hat0 = at.theta_star + U.transpose() * v;
  return c;
}

int jumps_per_period(const DelayProfileSpec& p) {
  const auto k = static_cast<int>(p.piece_levels.size());
  if (k <= 1) return 0;
  int jumps = 0;
  for (int j = 0; j < k; ++j)
    if (p.piece_levels[static_cast<std::size_t>(j)] !=
        p.piece_levels[static_cast<std::size_t>((j + 1) % k)])
      ++jumps;
  return jumps;
}

}  // namespace

int worst_phase(const LinearResponse& r, int i) {
  int phase = 0;
  double best = -1.0;
  for (int m = 0; m < r.phases; ++m) {
    double v = std::abs(r.at(r.base, i, m));
    for (int j = 0; j < r.bins; ++j) v += std::abs(r.g(i, m, j));
    if (v > best) best = v, phase = m;
  }
  return phase;
}

DelayProfileSpec worst_delay_profile(const LinearResponse& r, int i, int phase, double sigma) {
  const int M = r.bins;
  const auto g = [&](int j) { return r.g(i, phase, (j % M + M) % M); };
  const auto level = [&](int j) { return g(j) < 0 ? -sigma : sigma; };
  std::vector<std::pair<double, double>> switches;  // (fraction, level after)
  for (int j = 0; j < M; ++j) {
    if (level(j) == level(j + 1)) continue;
    const double a = g(j), b = g(j + 1);
    double at = (j + 0.5 + a / (a - b)) / M;  // between the centres of bins j and j + 1
    at -= std::floor(at);
    switches.emplace_back(at, level(j + 1));
  }
  std::sort(switches.begin(), switches.end());
  std::vector<double> breaks, levels;
  for (const auto& [at, after] : switches)
    if (breaks.empty() || at > breaks.back()) breaks.push_back(at), levels.push_back(after);
  if (breaks.empty()) breaks = {0.0}, levels = {level(0)};
  return periodic_profile(r, std::move(breaks), std::move(levels));
}

WorstDelayBracket worst_delay_bracket(const CampaignContext& ctx, const Case& c,
                                      const LinearResponseSettings& settings, bool remainders,
                                      int polish) {
  WorstDelayBracket out;
  out.at = c;
  out.at.theta_hat0 = c.theta_star;
  out.at.delay = DelayProfileSpec{};
  out.at.delay.kind = DelayProfileKind::None;
  out.at.delay.amplitude = 0.0;
  out.at.tag = "worst-delay";
  out.response = compute_linear_response(ctx.loop, out.at, settings);
  const LinearResponse& r = out.response;
  const int n = r.n, P = r.phases, M = r.bins;

  // ΔD*_i and its first-order prediction L_i(m) = Σ_j c_j g_ij(m).
  std::vector<Case> worst(static_cast<std::size_t>(n), out.at), doubled = worst;
  std::vector<std::vector<double>> prediction(static_cast<std::size_t>(n));
  out.coordinates.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    CoordinateBracket& cb = out.coordinates[static_cast<std::size_t>(i)];
    cb.coordinate = i;
    cb.phase = worst_phase(r, i);
    cb.base = cb.first_order = cb.binning = cb.truncation = 0.0;
    for (int m = 0; m < P; ++m) {
      cb.base = std::max(cb.base, std::abs(r.at(r.base, i, m)));
      cb.binning = std::max(cb.binning, r.at(r.l1, i, m) - r.at(r.l1_half, i, m));
      cb.truncation = std::max(cb.truncation, r.at(r.truncation, i, m));
    }
    const double sigma = r.at(r.base, i, cb.phase) < 0 ? -1.0 : 1.0;
    cb.computed = worst_delay_profile(r, i, cb.phase, sigma);
    cb.worst = polish_worst(ctx, warm_start(out.at, r, ctx.loop.U, cb.computed, 1.0), i,
                            cb.computed, M, P, remainders ? polish : 0, settings,
                            0x57444c50u + static_cast<std::uint64_t>(i), out.polish_simulations);
    cb.switches = jumps_per_period(cb.worst);
    worst[static_cast<std::size_t>(i)] = warm_start(out.at, r, ctx.loop.U, cb.worst, 1.0);
    doubled[static_cast<std::size_t>(i)] = warm_start(out.at, r, ctx.loop.U, cb.worst, 2.0);
    const std::vector<double> levels = bin_means(cb.worst, M);
    std::vector<double>& L = prediction[static_cast<std::size_t>(i)];
    L.assign(static_cast<std::size_t>(P), 0.0);
    cb.predicted = 0.0;
    for (int m = 0; m < P; ++m) {
      for (int j = 0; j < M; ++j)
        L[static_cast<std::size_t>(m)] += levels[static_cast<std::size_t>(j)] * r.g(i, m, j);
      cb.predicted =
          std::max(cb.predicted, std::abs(r.at(r.base, i, m) + L[static_cast<std::size_t>(m)]));
    }
  }

  // Per coordinate: judged at ρ, at 2ρ, at dt/2: 3n runs in parallel, placed by index.
  struct Job {
    int i;
    Run kind;
  };
  std::vector<Job> jobs;
  for (int i = 0; i < n; ++i)
    for (Run k : {Run::Judged, Run::Double, Run::Half})
      if (remainders || k == Run::Judged) jobs.push_back({i, k});
  const int per = remainders ? 3 : 1;
  const std::vector<RunOutcome> runs = evaluate_in_parallel(jobs, settings.threads, [&](Job j) {
    const auto i = static_cast<std::size_t>(j.i);
    return run_worst(ctx, j.kind == Run::Double ? doubled[i] : worst[i], j.kind, P);
  });
  out.simulations = r.simulations + out.polish_simulations + static_cast<std::int64_t>(jobs.size());

  for (int i = 0; i < n; ++i) {
    CoordinateBracket& cb = out.coordinates[static_cast<std::size_t>(i)];
    const RunOutcome& at1 = runs[static_cast<std::size_t>(per * i)];
    const RunOutcome* at2 = remainders ? &runs[static_cast<std::size_t>(per * i + 1)] : nullptr;
    const RunOutcome* half = remainders ? &runs[static_cast<std::size_t>(per * i + 2)] : nullptr;
    const std::vector<double>& L = prediction[static_cast<std::size_t>(i)];
    double e1 = 0.0, e2 = 0.0, sim1 = 0.0, simh = 0.0, up = 0.0;
    for (int m = 0; m < P; ++m) {
      const auto cell = static_cast<std::size_t>(i * P + m);
      const double b = r.base[cell], l = L[static_cast<std::size_t>(m)];
      e1 = std::max(e1, std::abs(at1.last[cell] - b - l));
      if (at2) e2 = std::max(e2, std::abs(at2->last[cell] - b - 2.0 * l));
      sim1 = std::max(sim1, std::abs(at1.last[cell]));
      if (half) simh = std::max(simh, std::abs(half->last[cell]));
      up = std::max(up,
                    std::abs(b) + r.l1[cell] + (r.l1[cell] - r.l1_half[cell]) + r.truncation[cell]);
      cb.first_order = std::max(cb.first_order, std::abs(b) + r.l1[cell]);
    }
    cb.second_order = remainders ? std::max(e1, e2 / 4.0) : NAN;
    cb.upper = remainders ? up + cb.second_order : up;
    cb.simulated = sim1;
    cb.step_error = remainders ? std::abs(sim1 - simh) : NAN;
    const auto periods = static_cast<std::int64_t>(at1.period_max.size()) / n;
    const std::int64_t back = std::max<std::int64_t>(1, periods / 8);
    const double then = at1.period_max[static_cast<std::size_t>((periods - 1 - back) * n + i)];
    cb.settle_change = std::abs(sim1 - then) / sim1;
    cb.settled = cb.settle_change <= kSettled;
    const CaseResult& row = at1.judged;
    out.judged.push_back(row);
    if (static_cast<std::size_t>(i) < row.amplitude.size()) {
      cb.judged = row.amplitude[static_cast<std::size_t>(i)];
      cb.judged_status = row.amplitude_status[static_cast<std::size_t>(i)];
    }
    cb.lower = cb.judged_status == AmplitudeStatus::Converged ? cb.judged
               : cb.settled                                   ? cb.simulated
                                                              : NAN;
    const bool refined = static_cast<std::size_t>(i) < row.refined_ub.size() &&
                         !std::isnan(row.refined_ub[static_cast<std::size_t>(i)]);
    if (refined)
      cb.bound = row.refined_ub[static_cast<std::size_t>(i)];
    else if (static_cast<std::size_t>(i) < row.omega.size())
      cb.bound = row.omega[static_cast<std::size_t>(i)];
  }
  return out;
}

}  // namespace esv
