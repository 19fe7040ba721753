// The per-case checks of a batched run, fed whole BatchedStepViews (sim/batched_step_view.h)
// instead of one scalar StepView per lane: the quick tests of a step are done for all lanes at
// once in SIMD registers, and only the lanes that fail them take the exact scalar path.
//
//   TailMax, DecayFit   running maxima of |ϑ̃_i|, |θ̃_i|: one compare-select per coordinate for all
//                       lanes. The lanes of a batch share one time grid, so the DecayFit window
//                       index is located once per step for the whole batch.
//   EnvelopeCheck       its floor test (EnvelopeCheck::cannot_change: nothing in the record could
//                       change at this step) lane-wide; a lane that fails it calls the lane's own
//                       EnvelopeCheck::update(), the scalar exact path, with the lane's values.
//
// Every record is BITWISE what the lane's CaseChecks would hold after being fed the lane's
// StepViews (PerCaseObservers): same comparisons on the same doubles, the same steps taking the
// exact path (so CaseEnvelope's stepwise factor sees the same call sequence), and TailMax/DecayFit
// state written back into the lane's CaseChecks by finish(). tests/test_mc_batched_checks.cpp
// feeds one BatchedStepView sequence to both and compares bit for bit.
//
// The times the checks depend on (D_M, T_i, the DecayFit window) are campaign-wide (Guarantee),
// so every lane of a batch has the same ones; the constructor refuses checks that differ.
#pragma once

#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <vector>

#include "judge/case_checks.h"
#include "judge/checks.h"
#include "sim/batched_step_view.h"

namespace esv {

class BatchedCaseChecks final : public BatchObserver {
 public:
  static constexpr int kMaxW = batch::kMaxLanes;
  static constexpr int kMaxN = 4;  // kMaxBatchedDimension (sim/batched_kernel.h)

  // checks[c] belongs to case c of the span given to simulate_batched_view, whose kernel runs
  // `lanes` cases per batch (BatchedKernel::lanes: 2, 4 or 8); none fed yet. An audited case
  // (checks[c].audited) gets its ϑ̃ recorded for the dt/2 comparison (about n x expected_steps
  // doubles each; the times are kept once per batch).
  BatchedCaseChecks(std::span<CaseChecks> checks, int lanes, std::int64_t expected_steps = 0);

  // Every BatchedStepView of the run, in order, in blocks of consecutive steps: the checks run on
  // the block in place (no copy), built for the instruction set of the kernel's width (AVX-512
  // for 8 lanes, AVX2 for 4, the baseline for 2), with the batch's running state in registers
  // over the block. Steps of several batches may share a block (each run of one batch is checked
  // in turn); a batch's steps never resume after another batch's have come.
  void observe(std::span<const BatchedStepView> steps) override;
  void operator()(const BatchedStepView& b) { observe(std::span<const BatchedStepView>(&b, 1)); }
  int lanes() const { return lanes_; }

  // After the run: writes each lane's TailMax, DecayFit and envelope sample count into its
  // CaseChecks, which then hold what the scalar feeding would have left.
  void finish();

  // The recorded coarse trajectory of audited case c: its step times and ϑ̃ ([k * n + i]).
  std::span<const double> recorded_times(std::size_t c) const;
  const std::vector<double>& recorded_values(std::size_t c) const { return values_[c]; }
  // Lane-steps that failed the floor test and took EnvelopeCheck::update() (a diagnostic; all
  // of them after finish()).
  std::int64_t exact_steps() const { return exact_steps_; }

 private:
  // The checks of the block steps_[0, steps_count_), in batched_case_checks_step.inc: compiled once
  // per width, each under the #pragma GCC target of its instruction set, since GCC lowers vector
  // operations for the ISA of the function they are written in (an always_inline body inlined into
  // an AVX-512 function came out as scalar compares).
  friend struct BatchedChecksStepAvx512;
  friend struct BatchedChecksStepAvx2;
  friend struct BatchedChecksStepBaseline;
  friend struct BatchedChecksStepGeneric8;
  [[gnu::noinline]] void check_block();
  static bool step_supported(int lanes);  // a kernel of that width runs on this CPU
  [[gnu::noinline]] void begin_batch(std::int64_t first_case, int n, int lanes);

  // Per-lane state, lane-minor ([.][l], l < lanes_): loaded into vectors of lanes_ doubles.
  struct Batch {
    explicit Batch(double decay_start, double window) : locator(0, decay_start, window) {}
    // Floor test per lane: |ϑ̃_i| <= worst_ratio_i floor_i, floor_i - |ϑ̃_i| >= min margin,
    // |θ̃_i| <= worst_theta_ratio theta_floor_i (the products as cannot_change forms them).
    alignas(64) double lim_v[kMaxN][kMaxW] = {}, floor_v[kMaxN][kMaxW] = {};
    alignas(64) double lim_t[kMaxN][kMaxW] = {}, min_margin[kMaxW] = {};
    // quick_v_i <= lim_v_i with floor_v_i - a >= min_margin for every a <= quick_v_i (the
    // subtraction is monotone), so |ϑ̃_i| <= quick_v_i is both ϑ tests in one compare (NaN: none).
    alignas(64) double quick_v[kMaxN][kMaxW] = {};
    // The least of the lanes' EnvelopeCheck::floor_until(): from there, a step takes the general
    // path, which moves the lanes' floors on (advance_floors).
    double floor_until = std::numeric_limits<double>::infinity();
    alignas(64) double tail_max[kMaxN][kMaxW] = {}, theta_max[kMaxN][kMaxW] = {};
    alignas(64) std::int64_t live_mask[kMaxW] = {}, env_samples[kMaxW] = {};
    alignas(64) std::int64_t tail_samples[kMaxN][kMaxW] = {};
    std::uint32_t live_bits = 0;
    std::size_t first = 0;  // checks_[first + l] is lane l's
    int count = 0;
    bool records = false;  // some lane is audited
    DecayFit locator;      // n = 0: only the window index, as each lane's DecayFit finds it
    std::size_t windows_open = 0;
    std::vector<double> decay;  // window maxima, lane-minor: [(k * n + i) * lanes + l]
    std::int64_t windows[kMaxW] = {};
    std::vector<double> times;          // step times while some audited lane was live
    std::int64_t recorded[kMaxW] = {};  // steps recorded for lane l (a prefix of times)
  };

  [[gnu::noinline]] void set_live(Batch& s, std::uint32_t live);
  // The lanes of `lanes` at step b (ϑ̃_i of lane l at b.vartheta_err[i * lanes + l], θ̃_i alike).
  [[gnu::noinline]] void exact(Batch& s, std::uint32_t lanes, const BatchedStepView& b);
  [[gnu::noinline]] void open_windows(Batch& s, std::size_t k);
  [[gnu::noinline]] void record(Batch& s);  // the block's steps, for the audit
  void refresh(Batch& s, int lane);         // the lane's floor-test thresholds from its record
  // The lanes' floors for the window holding t (EnvelopeCheck::advance_floor), their thresholds,
  // and s.floor_until.
  [[gnu::noinline]] void advance_floors(Batch& s, double t);

  std::span<CaseChecks> checks_;
  int lanes_ = 0;
  bool avx512_step_ = false;  // 8 lanes: the AVX-512 step where the CPU runs it, else generic8's
  int n_ = 0;
  double env_start_ = 0, theta_start_ = 0, decay_start_ = 0;
  double tail_start_[kMaxN] = {};
  std::vector<Batch> batches_;
  std::vector<std::vector<double>> values_;  // per case: recorded ϑ̃ (audited only)
  std::int64_t exact_steps_ = 0;
  // The block being checked (during observe() only), all of the batch of lanes starting at case
  // batch_first_.
  std::int64_t batch_first_ = -1;
  const BatchedStepView* steps_ = nullptr;
  int steps_count_ = 0;
};

// The audit's fine runs (simulate_batched_view at dt/2) compared with the coarse recordings, as
// TrajectoryComparer (case_checks.h) compares one case: at every fine step whose time is
// within tol of a coarse step, max |ϑ̃_fine - ϑ̃_coarse|. All coarse recordings are on the same
// grid (prefixes of one another, checked), so the matching coarse index is found once per step
// for the whole batch; each lane's max_diff is what TrajectoryComparer gives it.
class BatchedTrajectoryComparer final : public BatchObserver {
 public:
  static constexpr int kMaxW = batch::kMaxLanes;
  struct Coarse {
    std::span<const double> t;
    const std::vector<double>* v;
  };
  // coarse[c] is the recording of case c of the span given to simulate_batched_view, whose
  // kernel runs `lanes` cases per batch.
  BatchedTrajectoryComparer(int n, int lanes, std::vector<Coarse> coarse, double tol);
  // As BatchedCaseChecks: each block is compared in place.
  void observe(std::span<const BatchedStepView> steps) override;
  void operator()(const BatchedStepView& b) { observe(std::span<const BatchedStepView>(&b, 1)); }
  double max_diff(std::size_t c) const { return max_diff_[c]; }

 private:
  void compare(std::span<const BatchedStepView> steps);  // steps of batch batch_first_
  [[gnu::noinline]] void begin_batch(std::int64_t first_case, int n, int lanes);

  int n_;
  int lanes_;
  std::vector<Coarse> coarse_;
  double tol_;
  std::span<const double> grid_;  // the longest coarse time series
  std::vector<std::size_t> k_;    // per batch
  std::vector<double> max_diff_;
  std::int64_t batch_first_ = -1;  // the batch of the last block
};

}  // namespace esv
