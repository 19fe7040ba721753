// The sampled-data ES loop with square dither (docs/theory.md §1b; same physics as sampled_loop.h)
// for up to W cases at once (W = 2, 4 or 8: the target's native width), one case per SIMD lane;
// exact event by event:
//   samples s_p = p ε/2^n;  y(s_p) = Q(θ̂(s_p) + U^T S(s_p))
//   dϑ̂_i/dt = k_i M_i(s_p) y(s_p) on [t_p^i, t_(p+1)^i),  t_p^i = s_p + D_i,  p >= q_i   (eq55c)
// The lanes share the loop (ε, D_i, gains, amplitudes, U), so the square waves, U^T S(s_p), the
// lags and the update offsets are scalars; θ*, Q*, H and θ̂0 are per lane.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "core/dither.h"
#include "sim/batched_lanes.h"
#include "sim/batched_step_view.h"
#include "sim/loop_spec.h"
#include "sim/sample_schedule.h"
#include "sim/simd/kernel_target.h"
#include "sim/simd/step_block.h"
#include "sim/step_view.h"

namespace esv::inline ESV_KERNEL_NAMESPACE {

template <int N, int W>
class BatchedSampledLoop {
  using Lanes = typename batch::LaneTypes<W>::Lanes;
  using LaneInts = typename batch::LaneTypes<W>::LaneInts;

 public:
  BatchedSampledLoop(const LoopSpec& loop, std::span<const Case> cases, std::int64_t first_case)
      : schedule_(loop, N),
        h_(schedule_.h),
        horizon_(loop.horizon),
        blowup2_(loop.blowup * loop.blowup),
        count_(static_cast<int>(cases.size())),
        first_case_(first_case) {
    for (int i = 0; i < N; ++i) {
      lag_[i] = schedule_.lag[i], first_[i] = schedule_.first[i], offset_[i] = schedule_.offset[i];
      gain_[i] = loop.gains(i) / loop.amplitudes(i);
      a_[i] = loop.amplitudes(i);
      for (int j = 0; j < N; ++j) U_[i][j] = loop.U(i, j);
    }
    for (int l = 0; l < W; ++l) {
      const Case& c = cases[static_cast<std::size_t>(std::min(l, count_ - 1))];
      Q_star_[l] = c.Q_star;
      for (int i = 0; i < N; ++i) {
        theta_star_[i][l] = c.theta_star(i);
        for (int j = 0; j < N; ++j) H_[i][j][l] = c.H(i, j);
      }
      for (int i = 0; i < N; ++i) {  // ϑ̂0 = U θ̂0
        double s = 0.0;
        for (int j = 0; j < N; ++j) s += U_[i][j] * c.theta_hat0(j);
        anchor_[i][l] = s;
      }
    }
    for (int i = 0; i < N; ++i) slope_[i] = Lanes{};
    pending_.assign(static_cast<std::size_t>(schedule_.ring_size), Slopes{});
    mask_ = schedule_.ring_size - 1;
  }

  // As BatchedContinuousLoop::run (the views always carry y(s_p) here).
  template <bool Observe, bool WantY>
  ESV_LANES_INLINE void run(SimResult* results, StepBlock<N, W>* block) {
    std::uint32_t live = count_ >= 32 ? ~0u : (1u << count_) - 1u;
    const std::size_t bytes = (sizeof(*this) + pending_.size() * sizeof(Slopes)) / W;
    for (int l = 0; l < count_; ++l) results[l] = SimResult{SimStatus::Completed, 0.0, 0, bytes};
    const std::int64_t p_end = schedule_.last;
    for (std::int64_t p = 0; p <= p_end; ++p) {
      const double t = schedule_.time(p);
      Lanes vth[N], theta_hat[N], theta[N];
      for (int i = 0; i < N; ++i) {
        const std::int64_t m = p - lag_[i];
        anchor_[i] += slope_[i] * h_;
        if (lag_[i] > 0)
          slope_[i] = m >= first_[i] ? pending_[static_cast<std::size_t>(m & mask_)].v[i] : Lanes{};
        vth[i] = anchor_[i] + slope_[i] * offset_[i];
      }
      double sq[N], us[N];
      for (int i = 0; i < N; ++i) sq[i] = square_at_sample(p, i + 1, N);
      for (int i = 0; i < N; ++i) {  // U^T S(s_p): shared by all lanes
        double s = 0.0;
        for (int j = 0; j < N; ++j) s += U_[j][i] * a_[j] * sq[j];
        us[i] = s;
      }
      Lanes norm2 = Lanes{};
      for (int i = 0; i < N; ++i) {
        Lanes th = Lanes{};
        for (int j = 0; j < N; ++j) th += U_[j][i] * vth[j];  // θ̂ = U^T ϑ̂
        theta_hat[i] = th;
        theta[i] = th + us[i] - theta_star_[i];
        norm2 += th * th;
      }
      Lanes q = Lanes{};
      for (int i = 0; i < N; ++i) {
        Lanes hi = Lanes{};
        for (int j = 0; j < N; ++j) hi += H_[i][j] * theta[j];
        q += theta[i] * hi;
      }
      const Lanes y = Q_star_ + 0.5 * q;
      Slopes& out = pending_[static_cast<std::size_t>(p & mask_)];
      for (int i = 0; i < N; ++i) out.v[i] = (gain_[i] * sq[i]) * y;  // k_i M_i(s_p) y(s_p)
      for (int i = 0; i < N; ++i)
        if (lag_[i] == 0) slope_[i] = p >= first_[i] ? out.v[i] : Lanes{};  // D_i = 0
      const LaneInts over = !(norm2 <= blowup2_);                           // also NaN
      const std::uint32_t bad = batch::any(over) ? batch::bits(over) & live : 0u;
      if (bad) [[unlikely]] {
        for (int l = 0; l < count_; ++l)
          if ((bad >> l) & 1u) results[l] = SimResult{SimStatus::Diverged, t, p + 1, bytes};
        live &= ~bad;
        if (!live) return;
      }
      if constexpr (Observe) {
        double *th, *err, *verr, *yl;
        block->next(t, live, first_case_, th, err, verr, yl);
        Lanes e[N];
        for (int i = 0; i < N; ++i) {
          e[i] = theta_hat[i] - theta_star_[i];
          std::memcpy(th + i * W, &theta_hat[i], sizeof(Lanes));
          std::memcpy(err + i * W, &e[i], sizeof(Lanes));
        }
        if (verr)  // (null: U = I, the view's ϑ̃ is its θ̃)
          for (int i = 0; i < N; ++i) {
            Lanes s = Lanes{};
            for (int j = 0; j < N; ++j) s += U_[i][j] * e[j];
            std::memcpy(verr + i * W, &s, sizeof(Lanes));
          }
        std::memcpy(yl, &y, sizeof(Lanes));
      }
    }
    for (int l = 0; l < count_; ++l)
      if ((live >> l) & 1u) {
        results[l].steps = p_end + 1;
        results[l].time = schedule_.time(p_end);
      }
  }

 private:
  struct Slopes {
    Lanes v[N];
  };
  SampleSchedule<N> schedule_;  // the scalar loop's schedule (sim/sample_schedule.h)
  double h_, horizon_, blowup2_;
  int count_;
  std::int64_t first_case_;
  std::int64_t lag_[N], first_[N];  // schedule_'s, next to the loop's other per-channel data
  double offset_[N], gain_[N], a_[N], U_[N][N];
  Lanes Q_star_, theta_star_[N], H_[N][N];
  Lanes anchor_[N], slope_[N];
  std::vector<Slopes> pending_;
  std::int64_t mask_ = 0;
};

}  // namespace esv::inline ESV_KERNEL_NAMESPACE
