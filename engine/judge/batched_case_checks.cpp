#include "judge/batched_case_checks.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#if defined(__x86_64__)
#include <immintrin.h>  // here, not under a target pragma: each intrinsic keeps its own target
#endif

#include "control/interruption.h"
#include "sim/batched_kernel.h"

namespace esv {

namespace {

// A value q <= lim with fl(floor - q) >= margin (then fl(floor - a) >= margin for every a <= q,
// rounding being monotone), as large as a few steps down from floor - margin find; NaN when there
// is none or an input is NaN (the quick test then always sends the lane to the exact floor test).
double quick_limit(double lim, double floor, double margin) {
  if (std::isnan(lim) || std::isnan(floor) || std::isnan(margin)) return NAN;
  double q = floor - margin;
  for (int tries = 0; !(floor - q >= margin); ++tries) {
    if (tries == 4 || std::isnan(q)) return NAN;
    q = std::nextafter(q, -INFINITY);
  }
  return q <= lim ? q : lim;
}

bool same_times(const CaseChecks& a, const CaseChecks& b) {
  return a.env.t_start() == b.env.t_start() && a.tail.tail_start() == b.tail.tail_start() &&
         a.decay.t_start() == b.decay.t_start() && a.decay.window() == b.decay.window();
}

}  // namespace

BatchedCaseChecks::BatchedCaseChecks(std::span<CaseChecks> checks, int lanes,
                                     std::int64_t expected_steps)
    : checks_(checks), lanes_(lanes), values_(checks.size()) {
  if (!step_supported(lanes))
    throw std::invalid_argument("BatchedCaseChecks: no checks for " + std::to_string(lanes) +
                                " lanes on this CPU");
  if (const BatchedKernel* k = find_batched_kernel("avx512"); lanes == 8 && k)
    avx512_step_ = k->supported();
  if (checks.empty()) return;
  const CaseChecks& first = checks.front();
  n_ = first.tail.size();
  if (n_ > kMaxN)
    throw std::invalid_argument("BatchedCaseChecks: n = " + std::to_string(n_) + " above " +
                                std::to_string(kMaxN));
  for (const CaseChecks& c : checks)
    if (!same_times(c, first))
      throw std::invalid_argument(
          "BatchedCaseChecks: the cases' check times (D_M, T_i, window) differ");
  env_start_ = first.env.t_start();
  theta_start_ = first.tail.theta_start();
  decay_start_ = first.decay.t_start();
  for (int i = 0; i < n_; ++i)
    tail_start_[i] = first.tail.tail_start()[static_cast<std::size_t>(i)];
  const std::size_t count = checks.size();
  batches_.reserve((count + lanes_ - 1) / lanes_);
  for (std::size_t at = 0; at < count; at += lanes_) {
    Batch& s = batches_.emplace_back(decay_start_, first.decay.window());
    s.first = at;
    s.count = static_cast<int>(std::min<std::size_t>(lanes_, count - at));
    for (int l = 0; l < lanes_; ++l) {
      if (l < s.count) {
        refresh(s, l);
      } else {  // no case: every comparison false, never live
        for (int i = 0; i < n_; ++i)
          s.lim_v[i][l] = s.floor_v[i][l] = s.lim_t[i][l] = s.quick_v[i][l] = NAN;
        s.min_margin[l] = NAN;
      }
    }
    for (int l = 0; l < s.count; ++l)
      s.floor_until =
          std::min(s.floor_until, checks_[at + static_cast<std::size_t>(l)].env.floor_until());
    for (int l = 0; l < s.count; ++l)
      if (checks_[at + static_cast<std::size_t>(l)].audited) {
        s.records = true;
        if (expected_steps > 0)
          values_[at + static_cast<std::size_t>(l)].reserve(
              static_cast<std::size_t>(expected_steps) * static_cast<std::size_t>(n_));
      }
    if (s.records && expected_steps > 0) s.times.reserve(static_cast<std::size_t>(expected_steps));
  }
}

// The step, once per width (see batched_case_checks.h): ESV_STEP_W lanes, built for the
// instruction set of the kernel of that width.
#if defined(__x86_64__)
#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq,avx512vl,avx512bw,fma")
#define ESV_STEP BatchedChecksStepAvx512
#define ESV_STEP_W 8
#define ESV_STEP_AVX512
#include "judge/batched_case_checks_step.inc"
#undef ESV_STEP_AVX512
#undef ESV_STEP_W
#undef ESV_STEP
#pragma GCC pop_options
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#define ESV_STEP BatchedChecksStepAvx2
#define ESV_STEP_W 4
#include "judge/batched_case_checks_step.inc"
#undef ESV_STEP_W
#undef ESV_STEP
#pragma GCC pop_options
#endif
#define ESV_STEP BatchedChecksStepBaseline
#define ESV_STEP_W 2
#include "judge/batched_case_checks_step.inc"
#undef ESV_STEP_W
#undef ESV_STEP
// 8 lanes in baseline code, for the generic8 kernel where the CPU lacks AVX-512: the same bits
// as the AVX-512 step (compares, selects and masks only).
#define ESV_STEP BatchedChecksStepGeneric8
#define ESV_STEP_W 8
#include "judge/batched_case_checks_step.inc"
#undef ESV_STEP_W
#undef ESV_STEP

bool BatchedCaseChecks::step_supported(int lanes) {
  for (const BatchedKernel* k : batched_kernels())
    if (k->lanes == lanes && k->supported()) return true;
  return false;
}

namespace {

// End of the run of steps of one batch that starts at steps[at]. A batch's steps never resume
// after another batch's (observe()), so a span that ends in the batch it starts in is that
// batch's (the kernels' blocks always are): no scan.
std::size_t batch_run_end(std::span<const BatchedStepView> steps, std::size_t at) {
  const std::int64_t first = steps[at].first_case;
  if (steps.back().first_case == first) return steps.size();
  std::size_t end = at + 1;
  while (end < steps.size() && steps[end].first_case == first) ++end;
  return end;
}

// Each run of consecutive steps of one batch: begin(first_case, n, lanes) when the batch is not
// `current`, then run(run of steps).
template <class Begin, class Run>
void for_each_batch_run(std::span<const BatchedStepView> steps, const std::int64_t& current,
                        Begin&& begin, Run&& run) {
  std::size_t at = 0;
  while (at < steps.size()) {
    const std::int64_t first = steps[at].first_case;
    if (first != current) [[unlikely]]
      begin(first, steps[at].n, steps[at].lanes);
    const std::size_t end = batch_run_end(steps, at);
    run(steps.subspan(at, end - at));
    at = end;
  }
}

}  // namespace

void BatchedCaseChecks::observe(std::span<const BatchedStepView> steps) {
  throw_if_cases_aborted();  // a second SIGINT (interruption.h): once per block
  for_each_batch_run(
      steps, batch_first_,
      [this](std::int64_t first, int n, int lanes) { begin_batch(first, n, lanes); },
      [this](std::span<const BatchedStepView> run) {
        steps_ = run.data();
        steps_count_ = static_cast<int>(run.size());
        check_block();
      });
  steps_ = nullptr;
  steps_count_ = 0;
}

void BatchedCaseChecks::check_block() {
  switch (lanes_) {
#if defined(__x86_64__)
    case 8:
      if (avx512_step_)
        BatchedChecksStepAvx512::run(*this);
      else
        BatchedChecksStepGeneric8::run(*this);
      break;
    case 4:
      BatchedChecksStepAvx2::run(*this);
      break;
#else
    case 8:
      BatchedChecksStepGeneric8::run(*this);
      break;
#endif
    default:
      BatchedChecksStepBaseline::run(*this);  // 2 (step_supported)
  }
}

void BatchedCaseChecks::begin_batch(std::int64_t first_case, int n, int lanes) {
  if (n != n_ || lanes != lanes_ || first_case < 0 || first_case % lanes_ != 0 ||
      static_cast<std::size_t>(first_case) >= checks_.size())
    throw std::logic_error("BatchedCaseChecks: a view of no batch of these checks");
  batch_first_ = first_case;
}

void BatchedCaseChecks::refresh(Batch& s, int l) {
  const auto& env = checks_[s.first + static_cast<std::size_t>(l)].env;
  const EnvelopeRecord& rec = env.record();
  const bool usable = static_cast<int>(env.floor().size()) == n_;
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (usable) {  // as EnvelopeCheck::cannot_change forms them
      s.lim_v[i][l] = rec.worst_ratio_by_coordinate[k] * env.floor()[k];
      s.floor_v[i][l] = env.floor()[k];
      s.lim_t[i][l] = rec.worst_theta_ratio * env.theta_floor()[k];
    } else {  // no floor: the exact path at every step, as EnvelopeCheck does
      s.lim_v[i][l] = s.floor_v[i][l] = s.lim_t[i][l] = NAN;
    }
    s.quick_v[i][l] = quick_limit(s.lim_v[i][l], s.floor_v[i][l], rec.min_margin);
  }
  s.min_margin[l] = rec.min_margin;
}

void BatchedCaseChecks::advance_floors(Batch& s, double t) {
  s.floor_until = std::numeric_limits<double>::infinity();
  for (int l = 0; l < s.count; ++l) {
    auto& env = checks_[s.first + static_cast<std::size_t>(l)].env;
    if (t >= env.floor_until()) {
      env.advance_floor(t);
      refresh(s, l);
    }
    s.floor_until = std::min(s.floor_until, env.floor_until());
  }
}

void BatchedCaseChecks::set_live(Batch& s, std::uint32_t live) {
  s.live_bits = live;
  for (int l = 0; l < lanes_; ++l) s.live_mask[l] = (l < s.count && ((live >> l) & 1u)) ? -1 : 0;
}

void BatchedCaseChecks::exact(Batch& s, std::uint32_t lanes, const BatchedStepView& b) {
  double te[kMaxN], ve[kMaxN];
  for (int l = 0; l < lanes_; ++l) {
    if (!((lanes >> l) & 1u)) continue;
    for (int i = 0; i < n_; ++i) {
      ve[i] = b.vartheta_err[i * lanes_ + l];
      te[i] = b.theta_err[i * lanes_ + l];
    }
    checks_[s.first + static_cast<std::size_t>(l)].env.update(b.t, te, ve);
    ++exact_steps_;
    refresh(s, l);
  }
}

void BatchedCaseChecks::open_windows(Batch& s, std::size_t k) {
  s.windows_open = k + 1;
  s.decay.resize(s.windows_open * static_cast<std::size_t>(n_ * lanes_), 0.0);
  for (int l = 0; l < lanes_; ++l)
    if (s.live_mask[l]) s.windows[l] = static_cast<std::int64_t>(k + 1);
}

void BatchedCaseChecks::record(Batch& s) {
  const int steps = steps_count_;
  std::uint32_t always = ~0u;  // the lanes live at every step of the block
  for (int j = 0; j < steps; ++j) {
    s.times.push_back(steps_[j].t);
    always &= steps_[j].live;
  }
  for (int l = 0; l < s.count; ++l) {  // the lanes live at each step, as set_live() marks them
    const std::size_t c = s.first + static_cast<std::size_t>(l);
    if (!checks_[c].audited) continue;
    std::vector<double>& v = values_[c];
    std::size_t at = v.size();
    if ((always >> l) & 1u) {  // the common case: every step, no test per step
      v.resize(at + static_cast<std::size_t>(steps * n_));
      s.recorded[l] += steps;
      double* out = v.data() + at;
      for (int j = 0; j < steps; ++j)
        for (int i = 0; i < n_; ++i) *out++ = steps_[j].vartheta_err[i * lanes_ + l];
      continue;
    }
    int live = 0;
    for (int j = 0; j < steps; ++j) live += (steps_[j].live >> l) & 1u;
    v.resize(at + static_cast<std::size_t>(live * n_));
    s.recorded[l] += live;
    for (int j = 0; j < steps; ++j) {
      if (!((steps_[j].live >> l) & 1u)) continue;
      const double* ve = steps_[j].vartheta_err + l;
      for (int i = 0; i < n_; ++i) v[at++] = ve[i * lanes_];
    }
  }
}

void BatchedCaseChecks::finish() {
  for (Batch& s : batches_) {
    const std::vector<double>& mids = s.locator.window_times();
    for (int l = 0; l < s.count; ++l) {
      CaseChecks& ch = checks_[s.first + static_cast<std::size_t>(l)];
      ch.env.add_samples(s.env_samples[l]);
      std::vector<double> max(n_), theta_max(n_);
      std::vector<std::int64_t> samples(n_);
      for (int i = 0; i < n_; ++i) {
        max[i] = s.tail_max[i][l];
        theta_max[i] = s.theta_max[i][l];
        samples[i] = s.tail_samples[i][l];
      }
      ch.tail.restore(std::move(max), std::move(theta_max), std::move(samples));
      const auto windows = static_cast<std::size_t>(s.windows[l]);
      std::vector<std::vector<double>> maxima(n_, std::vector<double>(windows));
      for (std::size_t k = 0; k < windows; ++k)
        for (int i = 0; i < n_; ++i)
          maxima[i][k] =
              s.decay[(k * static_cast<std::size_t>(n_) + static_cast<std::size_t>(i)) * lanes_ +
                      static_cast<std::size_t>(l)];
      ch.decay.restore(std::vector<double>(mids.begin(), mids.begin() + static_cast<long>(windows)),
                       std::move(maxima));
    }
  }
}

std::span<const double> BatchedCaseChecks::recorded_times(std::size_t c) const {
  const Batch& s = batches_[c / lanes_];
  return std::span<const double>(s.times.data(), static_cast<std::size_t>(s.recorded[c % lanes_]));
}

namespace {

// What compare() passes its pass over a run of steps (one batch's).
struct ComparePass {
  std::span<const double> grid;  // the coarse times
  double tol;
  int lanes;                    // lanes holding a case (<= the width)
  const std::size_t* length;    // per lane: its recording's steps
  const double* const* values;  // per lane: its recording, [k * n + i]
  std::size_t shortest;         // the least length
};

// TrajectoryComparer per lane over the steps, its index k_l = min(k, length_l) (the same coarse
// step), for n = N and width L known at compile time: the maxima stay in registers, and a step of
// a full batch (every lane holding a case, live, with a recording this long) takes the unrolled
// lanes. max is exact, so the maxima are those of the step-by-step loop, bit for bit (NaN
// differences are skipped by both: (m < d) ? d : m).
template <int N, int L>
void compare_pass(const ComparePass& c, std::span<const BatchedStepView> steps, std::size_t& k_io,
                  double* m_io) {
  double m[L];
  for (int l = 0; l < L; ++l) m[l] = l < c.lanes ? m_io[l] : 0.0;
  std::size_t k = k_io;
  const std::size_t size = c.grid.size();
  const std::uint32_t all_live = (1u << L) - 1u;
  const bool full = c.lanes == L;
  for (const BatchedStepView& b : steps) {
    const double t = b.t;
    while (k < size && c.grid[k] < t - c.tol) ++k;
    if (!(k < size && std::abs(c.grid[k] - t) <= c.tol)) continue;
    const double* fine = b.vartheta_err;
    if (full && (b.live & all_live) == all_live && k < c.shortest) {
      for (int l = 0; l < L; ++l) {
        const double* v = c.values[l] + k * N;
        for (int i = 0; i < N; ++i) m[l] = std::max(m[l], std::abs(fine[i * L + l] - v[i]));
      }
      continue;
    }
    for (int l = 0; l < c.lanes; ++l) {
      if (!((b.live >> l) & 1u) || !(k < c.length[l])) continue;
      const double* v = c.values[l] + k * N;
      for (int i = 0; i < N; ++i) m[l] = std::max(m[l], std::abs(fine[i * L + l] - v[i]));
    }
  }
  k_io = k;
  for (int l = 0; l < c.lanes; ++l) m_io[l] = m[l];
}
using ComparePassFn = void (*)(const ComparePass&, std::span<const BatchedStepView>, std::size_t&,
                               double*);
template <int L>
ComparePassFn compare_pass_of(int n) {
  switch (n) {
    case 1:
      return compare_pass<1, L>;
    case 2:
      return compare_pass<2, L>;
    case 3:
      return compare_pass<3, L>;
    case 4:
      return compare_pass<4, L>;
    default:
      return nullptr;
  }
}
ComparePassFn compare_pass_of(int n, int lanes) {
  switch (lanes) {
    case 2:
      return compare_pass_of<2>(n);
    case 4:
      return compare_pass_of<4>(n);
    case 8:
      return compare_pass_of<8>(n);
    default:
      return nullptr;
  }
}

}  // namespace

BatchedTrajectoryComparer::BatchedTrajectoryComparer(int n, int lanes, std::vector<Coarse> coarse,
                                                     double tol)
    : n_(n),
      lanes_(lanes),
      coarse_(std::move(coarse)),
      tol_(tol),
      k_((coarse_.size() + std::max(lanes, 1) - 1) / std::max(lanes, 1), 0),
      max_diff_(coarse_.size(), 0.0) {
  if (!compare_pass_of(n, lanes))
    throw std::invalid_argument("BatchedTrajectoryComparer: n = " + std::to_string(n) +
                                " or lanes = " + std::to_string(lanes) +
                                " is not a batched kernel's (n <= 4; 2, 4 or 8 lanes)");
  for (const Coarse& c : coarse_)
    if (c.t.size() > grid_.size()) grid_ = c.t;
  for (const Coarse& c : coarse_) {
    if (c.v->size() != c.t.size() * static_cast<std::size_t>(n))
      throw std::logic_error("BatchedTrajectoryComparer: recording of the wrong length");
    if (!std::equal(c.t.begin(), c.t.end(), grid_.begin()))
      throw std::logic_error("BatchedTrajectoryComparer: coarse recordings on different grids");
  }
}

void BatchedTrajectoryComparer::begin_batch(std::int64_t first_case, int n, int lanes) {
  if (n != n_ || lanes != lanes_ || first_case < 0 || first_case % lanes_ != 0 ||
      static_cast<std::size_t>(first_case) >= coarse_.size())
    throw std::logic_error("BatchedTrajectoryComparer: a view of no batch of these recordings");
  batch_first_ = first_case;
}

void BatchedTrajectoryComparer::observe(std::span<const BatchedStepView> steps) {
  throw_if_cases_aborted();
  for_each_batch_run(
      steps, batch_first_,
      [this](std::int64_t first, int n, int lanes) { begin_batch(first, n, lanes); },
      [this](std::span<const BatchedStepView> run) { compare(run); });
}

void BatchedTrajectoryComparer::compare(std::span<const BatchedStepView> steps) {
  // TrajectoryComparer per lane, with its index k_l = min(k, length_l): the same coarse step.
  std::size_t& k = k_[static_cast<std::size_t>(batch_first_ / lanes_)];
  const auto first = static_cast<std::size_t>(batch_first_);
  const int lanes = static_cast<int>(std::min<std::size_t>(lanes_, coarse_.size() - first));
  std::size_t length[kMaxW] = {};
  const double* values[kMaxW];
  double m[kMaxW];
  for (int l = 0; l < lanes; ++l) {
    const Coarse& c = coarse_[first + static_cast<std::size_t>(l)];
    length[l] = c.t.size();
    values[l] = c.v->data();
    m[l] = max_diff_[first + static_cast<std::size_t>(l)];
  }
  std::size_t shortest = grid_.size();
  for (int l = 0; l < lanes; ++l) shortest = std::min(shortest, length[l]);
  // (n and the width were checked by the constructor)
  compare_pass_of(n_, lanes_)(ComparePass{grid_, tol_, lanes, length, values, shortest}, steps, k,
                              m);
  for (int l = 0; l < lanes; ++l) max_diff_[first + static_cast<std::size_t>(l)] = m[l];
}

}  // namespace esv
