#include "search/linear_response.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/delay_profile.h"
#include "core/input_error.h"
#include "search/parallel_evaluate.h"
#include "sim/simulate.h"
#include "sim/step_grid.h"

namespace esv {

namespace {

// ϑ̃ at every node from step `first` on ([k - first][i]), the rest ignored.
struct TailRecorder {
  int n = 0;
  double origin = 0.0, inv_dt = 0.0;
  std::int64_t first = 0;
  std::vector<double> values;  // [(k - first) * n + i]
  void operator()(const StepView& s) {
    const auto k = static_cast<std::int64_t>(std::llround((s.t - origin) * inv_dt));
    if (k < first) return;
    const auto at = static_cast<std::size_t>((k - first) * n);
    if (values.size() < at + static_cast<std::size_t>(n)) values.resize(at + n, NAN);
    for (int i = 0; i < n; ++i) values[at + i] = s.vartheta_err[i];
  }
};

std::vector<double> run_tail(const LoopSpec& loop, const Case& c, std::int64_t first,
                             std::int64_t nodes) {
  TailRecorder rec{static_cast<int>(loop.n), estimator_start(loop), 1.0 / loop.dt, first, {}};
  rec.values.reserve(static_cast<std::size_t>(nodes * loop.n));
  const SimResult r = simulate(loop, c, rec);
  if (r.status != SimStatus::Completed ||
      rec.values.size() != static_cast<std::size_t>(nodes * loop.n))
    throw std::runtime_error(fmt::format(
        "linear response: a run {} at t = {:.6g} s", to_string(r.status), r.time));
  return rec.values;
}

// One pair of pulses' share of the sums (pairs make l1_half without storing every response).
struct PairSums {
  std::vector<double> l1, l1_half, truncation, periodic;
};

}  // namespace

void LastPeriodRecorder::operator()(const StepView& s) {
  const auto k = static_cast<std::int64_t>(std::llround((s.t - origin) * inv_dt));
  if (k < 0 || k >= first + phases) return;
  const auto period = static_cast<std::size_t>(k / phases);
  for (int i = 0; i < n; ++i) {
    double& top = period_max[period * static_cast<std::size_t>(n) + i];
    top = std::max(top, std::abs(s.vartheta_err[i]));
  }
  if (k < first) return;
  const int m = static_cast<int>(k - first);
  for (int i = 0; i < n; ++i) values[static_cast<std::size_t>(i * phases + m)] = s.vartheta_err[i];
}

LastPeriodRecorder last_period_recorder(const LoopSpec& loop, int phases) {
  const double origin = estimator_start(loop);
  const StepGrid grid{origin, loop.dt, 1.0 / loop.dt, loop.horizon};
  const std::int64_t steps = grid.steps();
  LastPeriodRecorder rec;
  rec.n = loop.n;
  rec.phases = phases;
  rec.origin = origin;
  rec.inv_dt = 1.0 / loop.dt;
  rec.first = (steps / phases - 1) * phases;  // the last whole period [first, first + P)
  rec.values.assign(static_cast<std::size_t>(loop.n * phases), NAN);
  rec.period_max.assign(static_cast<std::size_t>((steps / phases) * loop.n), 0.0);
  return rec;
}

DelayProfileSpec pulse_profile(const LinearResponse& r, int j, double horizon) {
  DelayProfileSpec p;
  p.kind = DelayProfileKind::Pieces;
  p.amplitude = 1.0;
  p.phi = 0.0;
  p.period = 4.0 * std::max(horizon, r.pulse_start + r.period);
  const double width = r.period / r.bins;
  p.breaks = {(r.pulse_start + j * width) / p.period, (r.pulse_start + (j + 1) * width) / p.period};
  p.piece_levels = {1.0, 0.0};
  p.amplitude = kPulseHeight;
  return p;
}

DelayProfileSpec periodic_profile(const LinearResponse& r, std::vector<double> breaks,
                                  std::vector<double> levels) {
  DelayProfileSpec p;
  p.kind = DelayProfileKind::Pieces;
  p.amplitude = 1.0;
  p.period = r.period;
  // Fraction 0 of the period at s0: frac(s / T + φ / 2π) = 0 at s = s0.
  const double turns = r.pulse_start / r.period;
  p.phi = -2.0 * 3.141592653589793238462643 * (turns - std::floor(turns));
  p.breaks = std::move(breaks);
  p.piece_levels = std::move(levels);
  return p;
}

DelayProfileSpec periodic_bins_profile(const LinearResponse& r, const std::vector<double>& levels) {
  if (static_cast<int>(levels.size()) != r.bins)
    throw std::invalid_argument("periodic_bins_profile: one level per bin");
  std::vector<double> breaks, values;
  for (int j = 0; j < r.bins; ++j)
    if (j == 0 || levels[static_cast<std::size_t>(j)] != levels[static_cast<std::size_t>(j - 1)]) {
      breaks.push_back(static_cast<double>(j) / r.bins);
      values.push_back(levels[static_cast<std::size_t>(j)]);
    }
  return periodic_profile(r, std::move(breaks), std::move(values));
}

LinearResponse compute_linear_response(const LoopSpec& loop, const Case& c,
                                       const LinearResponseSettings& settings) {
  const std::string cmd = "<linear response>";
  if (loop.kind != LoopKind::ContinuousSine)
    throw InputError(loop.file, "guarantee.theorem",
                     "the linear response to ΔD needs the continuous loop (the sampled-data loop "
                     "has no ΔD)");
  if (settings.bins < 2 || settings.bins % 2 != 0 ||
      settings.bins > static_cast<int>(DelayProfile::kMaxPieces))
    throw InputError(cmd, "bins",
                     fmt::format("must be even and in [2, {}], got {}", DelayProfile::kMaxPieces,
                                 settings.bins));
  LinearResponse r;
  r.n = loop.n;
  r.bins = settings.bins;
  r.period = loop.epsilon;
  r.dt = loop.dt;
  r.rho = loop.rho;
  const double p = loop.epsilon / loop.dt;
  r.phases = static_cast<int>(std::llround(p));
  if (r.phases < 2 || std::abs(p - r.phases) > 1e-9 * p)
    throw InputError(loop.file, "simulation.steps_per_period",
                     fmt::format("the linear response needs whole steps per period ε; ε / dt = "
                                 "{:.17g}",
                                 p));
  const double origin = estimator_start(loop);
  const StepGrid grid{origin, loop.dt, 1.0 / loop.dt, loop.horizon};
  const std::int64_t steps = grid.steps();
  const std::int64_t periods = steps / r.phases;
  const auto warm = static_cast<std::int64_t>(
      std::ceil(settings.warmup_fraction * static_cast<double>(periods)));
  if (periods - warm < 8)
    throw InputError(loop.file, "simulation.horizon",
                     fmt::format("the linear response needs at least 8 periods after its warm-up "
                                 "of {} periods; the horizon holds {}",
                                 warm, periods));
  const std::int64_t first = warm * r.phases;  // node of s0
  r.pulse_start = grid.time(static_cast<double>(first));
  r.periods_after = periods - warm;
  const std::int64_t nodes = steps - first + 1;
  const int n = r.n, P = r.phases, M = r.bins;

  Case base = c;
  base.delay = DelayProfileSpec{};
  base.delay.kind = DelayProfileKind::None;
  base.delay.amplitude = 0.0;
  const std::vector<double> b = run_tail(loop, base, first, nodes);

  // Periods from the end whose outputs count as the truncation estimate (the last tenth).
  const std::int64_t late = std::max<std::int64_t>(1, r.periods_after / 10);
  const std::int64_t late_from = (r.periods_after - late) * P;
  std::vector<int> pairs(static_cast<std::size_t>(M / 2));
  for (int q = 0; q < M / 2; ++q) pairs[static_cast<std::size_t>(q)] = q;
  const std::vector<PairSums> parts =
      evaluate_in_parallel(pairs, settings.threads, [&](int q) {
        PairSums s;
        s.l1.assign(static_cast<std::size_t>(n * P), 0.0);
        s.l1_half = s.truncation = s.l1;
        s.periodic.assign(static_cast<std::size_t>(n * P * 2), 0.0);  // [(i P + m) 2 + side]
        std::vector<double> d[2];
        for (int side = 0; side < 2; ++side) {
          Case pc = base;
          pc.delay = pulse_profile(r, 2 * q + side, loop.horizon);
          d[side] = run_tail(loop, pc, first, nodes);
        }
        for (std::int64_t k = 0; k < nodes; ++k) {
          const int m = static_cast<int>(k % P);
          for (int i = 0; i < n; ++i) {
            const auto at = static_cast<std::size_t>(k * n + i);
            const double da = (d[0][at] - b[at]) / kPulseHeight;  // per ρ on the bin
            const double db = (d[1][at] - b[at]) / kPulseHeight;
            const auto cell = static_cast<std::size_t>(i * P + m);
            s.l1[cell] += std::abs(da) + std::abs(db);
            s.l1_half[cell] += std::abs(da + db);
            if (k >= late_from) s.truncation[cell] += std::abs(da) + std::abs(db);
            s.periodic[cell * 2] += da;
            s.periodic[cell * 2 + 1] += db;
          }
        }
        return s;
      });
  // Summed in pair order: the same bits for any thread count.
  r.l1.assign(static_cast<std::size_t>(n * P), 0.0);
  r.l1_half = r.truncation = r.l1;
  r.periodic.assign(static_cast<std::size_t>(n * P * M), 0.0);
  for (int q = 0; q < M / 2; ++q) {
    const PairSums& s = parts[static_cast<std::size_t>(q)];
    for (std::size_t cell = 0; cell < r.l1.size(); ++cell) {
      r.l1[cell] += s.l1[cell];
      r.l1_half[cell] += s.l1_half[cell];
      r.truncation[cell] += s.truncation[cell];
      for (int side = 0; side < 2; ++side)
        r.periodic[cell * M + 2 * q + side] = s.periodic[cell * 2 + side];
    }
  }
  r.base.assign(static_cast<std::size_t>(n * P), 0.0);
  r.periodicity_defect.assign(static_cast<std::size_t>(n), 0.0);
  const std::int64_t last = (r.periods_after - 1) * P;  // the last whole period's first node
  for (int i = 0; i < n; ++i)
    for (int m = 0; m < P; ++m) {
      const double end = b[static_cast<std::size_t>((last + m) * n + i)];
      const double start = b[static_cast<std::size_t>(m * n + i)];
      r.base[static_cast<std::size_t>(i * P + m)] = end;
      r.periodicity_defect[static_cast<std::size_t>(i)] =
          std::max(r.periodicity_defect[static_cast<std::size_t>(i)], std::abs(end - start));
    }
  r.simulations = 1 + M;
  return r;
}

}  // namespace esv
