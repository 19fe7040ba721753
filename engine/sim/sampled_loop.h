// The sampled-data ES loop with square dither (docs/theory.md §1b; Theorem 2, Corollary 3):
//   samples s_p = p ε/2^n;  θ(s_p) = θ̂(s_p) + U^T S(s_p),  S_i = a_i sq(l_i t/ε), l_i = 2^(i-1)
//   y(s_p) = Q(θ(s_p))  (no output delay)
//   dϑ̂_i/dt = k_i M_i(s_p) y(s_p) on [t_p^i, t_(p+1)^i),  t_p^i = s_p + D_i,  p >= q_i   (eq55c)
//   (M_i = sq/a_i; 0 on [0, D_M), D_M = max D_i; q_i: first p with t_p^i >= D_M)
// The derivative is piecewise constant, so ϑ̂ is piecewise linear and is integrated exactly,
// event by event: per channel, an anchor value at its latest update time and a slope; the
// slopes computed at a sample wait in a small ring until their update time.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/dither.h"
#include "sim/loop_spec.h"
#include "sim/sample_schedule.h"
#include "sim/sim_dimension.h"
#include "sim/step_view.h"

namespace esv {

template <int N>
class SampledLoop {
 public:
  static constexpr int C = kSimCapacity<N>;  // array capacity (sim/sim_dimension.h)
  // n: N itself (a constant for the optimiser), or the LoopSpec's n when N = kDynamicDim.
  [[gnu::always_inline]] int n() const {
    if constexpr (N == kDynamicDim)
      return n_;
    else
      return N;
  }
  SampledLoop(const LoopSpec& loop, const Case& c)
      : schedule_(loop, loop.n),
        h_(schedule_.h),
        horizon_(loop.horizon),
        blowup2_(loop.blowup * loop.blowup),
        Q_star_(c.Q_star) {
    if constexpr (N == kDynamicDim) n_ = loop.n;
    for (int i = 0; i < n(); ++i) {
      gain_[i] = loop.gains(i) / loop.amplitudes(i);  // k_i M_i = (k_i/a_i) sq
      a_[i] = loop.amplitudes(i);
      theta_star_[i] = c.theta_star(i);
      for (int j = 0; j < n(); ++j) {
        U_[i][j] = loop.U(i, j);
        H_[i][j] = c.H(i, j);
      }
    }
    pending_.resize(static_cast<std::size_t>(schedule_.ring_size));
    mask_ = schedule_.ring_size - 1;
    for (int i = 0; i < n(); ++i) {  // ϑ̂0 = U θ̂0
      double s = 0.0;
      for (int j = 0; j < n(); ++j) s += U_[i][j] * c.theta_hat0(j);
      anchor_[i] = s;
      slope_[i] = 0.0;
    }
  }

  template <class... Obs>
  SimResult run(Obs&... obs) {
    SimResult result;
    result.state_bytes = sizeof(*this) + pending_.size() * sizeof(Slopes);
    const std::int64_t* lag = schedule_.lag;
    const std::int64_t* first = schedule_.first;
    const double* offset = schedule_.offset;
    for (std::int64_t p = 0; p <= schedule_.last; ++p) {
      const double t = schedule_.time(p);
      double vth[C], theta_hat[C], theta[C];
      for (int i = 0; i < n(); ++i) {
        // Channel i's latest update at or before s_p is m = p - lag_i, at t_m^i = s_p - offset.
        const std::int64_t m = p - lag[i];
        anchor_[i] += slope_[i] * h_;  // slope held on [t_(m-1)^i, t_m^i); 0 before any update
        if (lag[i] > 0) slope_[i] = m >= first[i] ? pending_[m & mask_].v[i] : 0.0;
        vth[i] = anchor_[i] + slope_[i] * offset[i];
      }
      double sq[C];
      for (int i = 0; i < n(); ++i) sq[i] = square_at_sample(p, i + 1, n());
      double norm2 = 0.0;
      for (int i = 0; i < n(); ++i) {
        double th = 0.0, s = 0.0;
        for (int j = 0; j < n(); ++j) {
          th += U_[j][i] * vth[j];        // θ̂ = U^T ϑ̂
          s += U_[j][i] * a_[j] * sq[j];  // U^T S(s_p)
        }
        theta_hat[i] = th;
        theta[i] = th + s - theta_star_[i];
        norm2 += th * th;
      }
      double q = 0.0;
      for (int i = 0; i < n(); ++i) {
        double hi = 0.0;
        for (int j = 0; j < n(); ++j) hi += H_[i][j] * theta[j];
        q += theta[i] * hi;
      }
      const double y = Q_star_ + 0.5 * q;
      Slopes& out = pending_[p & mask_];
      for (int i = 0; i < n(); ++i) out.v[i] = gain_[i] * sq[i] * y;  // k_i M_i(s_p) y(s_p)
      for (int i = 0; i < n(); ++i)
        if (lag[i] == 0) slope_[i] = p >= first[i] ? out.v[i] : 0.0;  // D_i = 0: update now
      result.steps = p + 1;
      result.time = t;
      if (!(norm2 <= blowup2_)) {
        result.status = SimStatus::Diverged;
        return result;
      }
      if constexpr (sizeof...(Obs) > 0) {
        double err[C], verr[C];
        for (int i = 0; i < n(); ++i) err[i] = theta_hat[i] - theta_star_[i];
        for (int i = 0; i < n(); ++i) {
          double s = 0.0;
          for (int j = 0; j < n(); ++j) s += U_[i][j] * err[j];
          verr[i] = s;
        }
        const StepView view{t, std::span<const double>(theta_hat, n()),
                            std::span<const double>(err, n()), std::span<const double>(verr, n()),
                            y};
        (obs(view), ...);
      }
    }
    return result;
  }

 private:
  struct Slopes {
    double v[C];
  };
  SampleSchedule<C> schedule_;  // samples, update lags and offsets (sim/sample_schedule.h)
  double h_, horizon_, blowup2_, Q_star_;
  double gain_[C], a_[C], theta_star_[C];
  double U_[C][C], H_[C][C];
  double anchor_[C], slope_[C];
  std::vector<Slopes> pending_;
  std::int64_t mask_ = 0;
  int n_ = C;
};

}  // namespace esv
