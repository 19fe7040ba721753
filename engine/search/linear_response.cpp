#include "search/linear_response.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/delay_profile.h"
#include "core/input_error.h"
#include "search/parallel_evaluate.h"
#include "sim/batched_simulate.h"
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
    throw std::runtime_error(
        fmt::format("linear response: a run {} at t = {:.6g} s", to_string(r.status), r.time));
  return rec.values;
}

// One chunk of pulses' share of the sums: l1, l1_half and truncation over (i, m); periodic over
// (i, m, pulse of the chunk). A chunk holds whole pairs of pulses (2q, 2q + 1), so l1_half needs
// no response stored.
struct ChunkSums {
  std::vector<double> l1, l1_half, truncation, periodic;
  int pulses = 0;
  ChunkSums() = default;
  ChunkSums(int n, int P, int pulses_in_chunk)
      : l1(static_cast<std::size_t>(n * P), 0.0),
        l1_half(l1),
        truncation(l1),
        periodic(static_cast<std::size_t>(n * P * pulses_in_chunk), 0.0),
        pulses(pulses_in_chunk) {}
  // The responses d[p][i] (per ρ on the bin) of the chunk's pulses at node k of the tail.
  void add(std::int64_t k, const double* d, int n, int P, std::int64_t late_from) {
    const int m = static_cast<int>(k % P);
    for (int i = 0; i < n; ++i) {
      const auto cell = static_cast<std::size_t>(i * P + m);
      for (int p = 0; p + 1 < pulses; p += 2) {
        const double da = d[p * n + i], db = d[(p + 1) * n + i];
        l1[cell] += std::abs(da) + std::abs(db);
        l1_half[cell] += std::abs(da + db);
        if (k >= late_from) truncation[cell] += std::abs(da) + std::abs(db);
      }
      for (int p = 0; p < pulses; ++p) periodic[cell * pulses + p] += d[p * n + i];
    }
  }
};

// The lanes' observer of one chunk of pulses: each step's response against the stored base.
class ChunkObserver final : public BatchObserver {
 public:
  ChunkObserver(ChunkSums& sums, const std::vector<double>& base, int n, int P, double origin,
                double inv_dt, std::int64_t first, std::int64_t late_from)
      : sums_(sums),
        base_(base),
        n_(n),
        P_(P),
        origin_(origin),
        inv_dt_(inv_dt),
        first_(first),
        late_from_(late_from),
        d_(static_cast<std::size_t>(n * sums.pulses)) {}
  void observe(std::span<const BatchedStepView> steps) override {
    for (const BatchedStepView& b : steps) {
      const auto k = static_cast<std::int64_t>(std::llround((b.t - origin_) * inv_dt_)) - first_;
      if (k < 0) continue;
      if (b.first_case != 0 && !failed_) failed_ = true;  // one batch per chunk
      for (int p = 0; p < sums_.pulses; ++p) {
        if (!b.is_live(p)) {
          failed_ = true;
          return;
        }
        for (int i = 0; i < n_; ++i)
          d_[static_cast<std::size_t>(p * n_ + i)] =
              (b.at(b.vartheta_err, i, p) - base_[static_cast<std::size_t>(k * n_ + i)]) /
              kPulseHeight;
      }
      sums_.add(k, d_.data(), n_, P_, late_from_);
      last_ = k;
    }
  }
  bool failed() const { return failed_; }
  std::int64_t last() const { return last_; }

 private:
  ChunkSums& sums_;
  const std::vector<double>& base_;
  int n_, P_;
  double origin_, inv_dt_;
  std::int64_t first_, late_from_;
  std::vector<double> d_;
  bool failed_ = false;
  std::int64_t last_ = -1;
};

// ϑ̃ of one case on the lanes from node `first` on, as TailRecorder.
class TailLaneRecorder final : public BatchObserver {
 public:
  TailLaneRecorder(int n, double origin, double inv_dt, std::int64_t first, std::int64_t nodes)
      : n_(n), origin_(origin), inv_dt_(inv_dt), first_(first) {
    values.reserve(static_cast<std::size_t>(nodes * n));
  }
  void observe(std::span<const BatchedStepView> steps) override {
    for (const BatchedStepView& b : steps) {
      const auto k = static_cast<std::int64_t>(std::llround((b.t - origin_) * inv_dt_)) - first_;
      if (k < 0 || !b.is_live(0)) continue;
      if (static_cast<std::size_t>(k * n_) != values.size()) continue;  // each node once
      for (int i = 0; i < n_; ++i) values.push_back(b.at(b.vartheta_err, i, 0));
    }
  }
  std::vector<double> values;

 private:
  int n_;
  double origin_, inv_dt_;
  std::int64_t first_;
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
  p.amplitude = kPulseHeight;
  p.phi = 0.0;
  p.period = 4.0 * std::max(horizon, r.pulse_start + r.period);
  const double width = r.period / r.bins;
  p.breaks = {(r.pulse_start + j * width) / p.period, (r.pulse_start + (j + 1) * width) / p.period};
  p.piece_levels = {1.0, 0.0};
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
  const double per = loop.epsilon / loop.dt;
  r.phases = static_cast<int>(std::llround(per));
  if (r.phases < 2 || std::abs(per - r.phases) > 1e-9 * per)
    throw InputError(loop.file, "simulation.steps_per_period",
                     fmt::format("the linear response needs whole steps per period ε; ε / dt = "
                                 "{:.17g}",
                                 per));
  const double origin = estimator_start(loop);
  const StepGrid grid{origin, loop.dt, 1.0 / loop.dt, loop.horizon};
  const std::int64_t steps = grid.steps();
  const std::int64_t periods = steps / r.phases;
  const auto warm =
      static_cast<std::int64_t>(std::ceil(settings.warmup_fraction * static_cast<double>(periods)));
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

  // The base is a pieces profile at height 0 (ΔD = 0): the pulses' kernel class, so on the lanes
  // base and pulses take one code path and differ only by the pulse.
  Case base = c;
  base.delay = pulse_profile(r, 0, loop.horizon);
  base.delay.amplitude = 0.0;
  const double inv_dt = 1.0 / loop.dt;
  const std::int64_t late = std::max<std::int64_t>(1, r.periods_after / 10);
  const std::int64_t late_from = (r.periods_after - late) * P;  // the last tenth's first node
  const bool lanes = !settings.scalar && loop.n <= kMaxBatchedDimension;
  const BatchedKernel* kernel = settings.kernel;
  if (lanes && !kernel) kernel = &default_batched_kernel();
  r.kernel = lanes ? kernel->name : "scalar";
  // Chunks of whole pairs of pulses: one SIMD batch each on the lanes.
  const int chunk = lanes ? std::max(2, kernel->lanes - kernel->lanes % 2) : 2;

  std::vector<double> b;
  if (lanes) {
    TailLaneRecorder rec(n, origin, inv_dt, first, nodes);
    const std::vector<Case> one{base};
    simulate_batched_view(loop, one, rec, kernel);
    b = std::move(rec.values);
    if (b.size() != static_cast<std::size_t>(nodes * n))
      throw std::runtime_error("linear response: the base run diverged");
  } else {
    b = run_tail(loop, base, first, nodes);
  }
  std::vector<int> chunks;
  for (int q = 0; q < M; q += chunk) chunks.push_back(q);
  const std::vector<ChunkSums> parts = evaluate_in_parallel(chunks, settings.threads, [&](int q0) {
    const int pulses = std::min(chunk, M - q0);
    ChunkSums sums(n, P, pulses);
    std::vector<Case> cases(static_cast<std::size_t>(pulses), base);
    for (int p = 0; p < pulses; ++p)
      cases[static_cast<std::size_t>(p)].delay = pulse_profile(r, q0 + p, loop.horizon);
    if (lanes) {
      ChunkObserver obs(sums, b, n, P, origin, inv_dt, first, late_from);
      simulate_batched_view(loop, cases, obs, kernel);
      if (obs.failed() || obs.last() != nodes - 1)
        throw std::runtime_error("linear response: a pulse run diverged");
    } else {
      std::vector<std::vector<double>> d;
      for (const Case& pc : cases) d.push_back(run_tail(loop, pc, first, nodes));
      std::vector<double> at(static_cast<std::size_t>(n * pulses));
      for (std::int64_t k = 0; k < nodes; ++k) {
        for (int p = 0; p < pulses; ++p)
          for (int i = 0; i < n; ++i) {
            const auto x = static_cast<std::size_t>(k * n + i);
            at[static_cast<std::size_t>(p * n + i)] =
                (d[static_cast<std::size_t>(p)][x] - b[x]) / kPulseHeight;
          }
        sums.add(k, at.data(), n, P, late_from);
      }
    }
    return sums;
  });
  // Summed in chunk order: the same bits for any thread count.
  r.l1.assign(static_cast<std::size_t>(n * P), 0.0);
  r.l1_half = r.truncation = r.l1;
  r.periodic.assign(static_cast<std::size_t>(n * P * M), 0.0);
  for (std::size_t q = 0; q < chunks.size(); ++q) {
    const ChunkSums& s = parts[q];
    for (std::size_t cell = 0; cell < r.l1.size(); ++cell) {
      r.l1[cell] += s.l1[cell];
      r.l1_half[cell] += s.l1_half[cell];
      r.truncation[cell] += s.truncation[cell];
      for (int p = 0; p < s.pulses; ++p)
        r.periodic[cell * M + static_cast<std::size_t>(chunks[q] + p)] =
            s.periodic[cell * static_cast<std::size_t>(s.pulses) + p];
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
