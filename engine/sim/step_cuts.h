// Where the continuous-time scheme (docs/theory.md §1a) cuts a step, for one case: one copy for the
// scalar ContinuousLoop and every lane of BatchedContinuousLoop, so that both make the same cuts.
// dθ̂/dt is smooth except where channel j's part k_j M_j y_j is not:
// - first-generation breakpoints (DDE): where channel j's read-back τ_j(t) = t - D̄_j -
//   ΔD(t - D_j^in) passes D_M (eq67), dθ̂(τ_j)/dt jumps from 0, so dθ̂/dt has a kink there;
// - jumps of a square or switching ΔD: channel j sees the profile's jump s at time s + D_j^in.
// Simpson across either costs orders. A step that contains a jump of a held ΔD and no
// breakpoint of that channel integrates the channel's part by jump_tail_weights (below) from
// stage values only; a step with a breakpoint integrates the channel on the smooth pieces between
// its cuts (ContinuousLoop::split_step, BatchedContinuousLoop::split_lanes), each cut c leaving
// the gap [c - δ, c + δ], δ = cut_gap(dt), so that each side sees its own limit of a jump.
// Every function here is always inlined: the batched kernels call them from code built for AVX2
// or AVX-512, and no copy of them may be left for the linker to share with baseline code
// (tests/kernel_objects.sh).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "core/delay_profile.h"
#include "sim/step_grid.h"

namespace esv {

// The half-width δ of the gap at a cut (1e-9 dt; the gap is integrated by the trapezoid rule).
[[gnu::always_inline]] inline double cut_gap(double dt) { return 1e-9 * dt; }

struct Breakpoint {
  std::int64_t k;  // the step [t_k, t_(k+1)] that contains it
  double t;
  int j;  // the channel whose read-back passes D_M there
};

// One case's first-generation breakpoints, at most one per channel (C: the channel capacity),
// sorted by time, and the next one not yet taken.
template <int C>
struct CaseBreakpoints {
  Breakpoint at[C];
  int count = 0, next = 0;
  // Whether the next one lies in step k.
  [[gnu::always_inline]] bool in_step(std::int64_t k) const {
    return next < count && at[next].k == k;
  }
  // The step of the next one, or -1 when none is left.
  [[gnu::always_inline]] std::int64_t next_step() const { return next < count ? at[next].k : -1; }
  // Bit j set iff a breakpoint of channel j not yet taken lies in step k.
  [[gnu::always_inline]] std::uint32_t channels_in_step(std::int64_t k) const {
    std::uint32_t out = 0;
    for (int b = next; b < count && at[b].k == k; ++b) out |= 1u << at[b].j;
    return out;
  }
};

// A held ΔD (square, switching) that jumps inside a step: channel j's part v of dθ̂/dt is v_0
// (ΔD at its value before the step) up to the first jump, v_r after jump r, and each v_r is a
// smooth function of t over the whole step (only ΔD differs between them). So
//   ∫ v = S[v_0] + Σ_r ∫_(c_r)^(t1) (v_r - v_(r-1)),
// S Simpson's rule on the step, and each difference, small (|ΔD jump| <= 2ρ), integrated as its
// quadratic interpolant at the stages t0, tm, t1: no evaluation off the stages, where the
// dither phases are shared, and no gap at the jump. Both parts are of the scheme's order
// (tests: jump order). The weights of the three stage values in ∫_c^(t1) of that interpolant,
// over the step length, with w = (t1 - c) / (t1 - t0) in [0, 1]:
template <class T>
[[gnu::always_inline]] inline void jump_tail_weights(T w, T& w0, T& wm, T& w1) {
  const T w2 = w * w, w3 = w2 * w;
  w0 = (2.0 / 3.0) * w3 - 0.5 * w2;
  wm = 2.0 * w2 - (4.0 / 3.0) * w3;
  w1 = w - 1.5 * w2 + (2.0 / 3.0) * w3;
}

// The first time each channel j < n passes D_M strictly inside a step of the grid (steps
// 0..k_end-1), by bisection to rounding. crossing(j, t) = τ_j(t) - D_M (increasing where it
// matters); d_bar[j] = D_j^in + D; reach = sup |ΔD|. Later crossings (a ΔD that moves faster than
// time itself, e.g. a switching jump) are not split: there the dt/2 audit is what tells the error.
template <int C, class Crossing>
[[gnu::always_inline]] inline CaseBreakpoints<C> find_breakpoints(const StepGrid& grid,
                                                                  std::int64_t k_end, int n,
                                                                  const double* d_bar, double reach,
                                                                  Crossing&& crossing) {
  CaseBreakpoints<C> out;
  int nb = 0;
  for (int j = 0; j < n && j < C; ++j) {
    auto k = std::max<std::int64_t>(
        0, static_cast<std::int64_t>(std::floor((d_bar[j] - reach) * grid.inv_dt)) - 2);
    const auto k_stop = std::min<std::int64_t>(
        k_end, static_cast<std::int64_t>(std::ceil((d_bar[j] + reach) * grid.inv_dt)) + 2);
    for (; k < k_stop; ++k) {
      const double ta = grid.time(static_cast<double>(k));
      const double tb = grid.time(static_cast<double>(k + 1));
      if (crossing(j, tb) < 0.0) continue;
      if (crossing(j, ta) >= 0.0) break;  // crossed exactly at a node: no kink inside
      double lo = ta, hi = tb;
      for (int it = 0; it < 200 && hi - lo > 1e-15 * std::max(1.0, std::abs(hi)); ++it) {
        const double mid = 0.5 * (lo + hi);
        (crossing(j, mid) < 0.0 ? lo : hi) = mid;
      }
      const double tc = 0.5 * (lo + hi);
      if (tc - ta > 1e-9 * grid.dt && tb - tc > 1e-9 * grid.dt) out.at[nb++] = Breakpoint{k, tc, j};
      break;
    }
  }
  for (int a = 1; a < nb && a < C; ++a)  // insertion sort by time (nb <= C is tiny)
    for (int b = a; b > 0 && b < C && out.at[b].t < out.at[b - 1].t; --b)
      std::swap(out.at[b], out.at[b - 1]);
  out.count = nb;
  return out;
}

// Whether channel j (input delay d_in) sees the profile jump at profile time `jump` within the
// step ending at t1: the comparison is made in profile time, where the stage at t1 evaluates ΔD
// (at t1 - d_in), so a jump that stage already sees is never left for the next step.
template <class T>
[[gnu::always_inline]] inline auto jump_in_step(T jump, double t1, double d_in) {
  return jump <= t1 - d_in;
}

// Takes channel j's profile jumps seen within the step ending at t1: on_jump(jump, value) for
// each (its profile time and the value after it), in order; `jump_at` (the channel's next jump
// not yet taken) ends past the step and `held` (the value after the last jump taken) at the
// value after the step's last.
template <class OnJump>
[[gnu::always_inline]] inline void take_jumps(DelayProfile& profile, double& jump_at, double& held,
                                              double t1, double d_in, OnJump&& on_jump) {
  while (jump_in_step(jump_at, t1, d_in)) {
    const double jump = jump_at, next = profile.next_jump_after(jump);
    held = profile.value_after_jump(jump, next, held);
    on_jump(jump, held);
    jump_at = next;
  }
}

// One channel's jumps of a held ΔD seen within one step (profile times, in order) and the
// value after each, for jump_tail_weights; past kMax the channel's step is cut instead
// (`overflow`).
template <int C>
struct StepJumps {
  static constexpr int kMax = 4 * C;
  double before = 0.0;  // ΔD before the step's first jump
  double at[kMax], after[kMax];
  int count = 0;
  bool overflow = false;
  [[gnu::always_inline]] void add(double jump, double value) {
    if (count < kMax)
      at[count] = jump, after[count] = value, ++count;
    else
      overflow = true;
  }
  // How many of them lie at or before profile time s (the value held at s is after[that - 1]).
  [[gnu::always_inline]] int taken_by(double s) const {
    int q = 0;
    for (int r = 0; r < count; ++r)
      if (at[r] <= s) q = r + 1;
    return q;
  }
};

// The cuts of one step of one case, at most kMax (C: the channel capacity): kept sorted by
// time as they come (stable: equal times keep their order), each with its channel.
template <int C>
class StepCuts {
 public:
  static constexpr int kMax = 4 * C;
  // A cut of channel j at t; beyond kMax the step is integrated without it (the audit tells).
  [[gnu::always_inline]] void add(int j, double t) {
    if (count_ >= kMax) return;
    int at = count_++;
    for (; at > 0 && t < t_[at - 1]; --at) t_[at] = t_[at - 1], j_[at] = j_[at - 1];
    t_[at] = t, j_[at] = j;
  }
  // The breakpoints of step k, taken from b.
  [[gnu::always_inline]] void add_breakpoints(CaseBreakpoints<C>& b, std::int64_t k) {
    for (; b.in_step(k); ++b.next) add(b.at[b.next].j, b.at[b.next].t);
  }
  // Channel j's cuts of the step [t0, t1] in time order, minus those whose gap would reach an
  // end of the step (within δ) or the previous kept cut's gap; how many went to `kept`
  // (room for kMax).
  [[gnu::always_inline]] int kept(int j, double t0, double t1, double delta, double* kept) const {
    double a = t0;
    int m = 0;
    for (int p = 0; p < count_; ++p) {
      if (j_[p] != j) continue;
      const double cl = t_[p] - delta, cr = t_[p] + delta;
      if (cl <= a + delta || cr >= t1 - delta) continue;  // at an end or on the previous cut
      kept[m++] = t_[p];
      a = cr;
    }
    return m;
  }
  [[gnu::always_inline]] int count() const { return count_; }

 private:
  double t_[kMax];
  int j_[kMax];
  int count_ = 0;
};

}  // namespace esv
