// The continuous-time ES loop with sine dither (docs/theory.md §1a; Theorem 1, Corollary 2), as the
// physical signal chain in original coordinates:
//   θ(t) = θ̂(t) + U^T S(t),  S_i(t) = a_i sin(ω_i t)                          (eq55)
//   y(t) = Q* + ½ (θ(t - D - ΔD(t)) - θ*)^T H (θ(t - D - ΔD(t)) - θ*)          (eq1)
//   dθ̂/dt = U^T [k_j M_j(t) y(t - D_j^in)]_j,  M_j = (2/a_j) sin(ω_j t),  t >= D_M;  0 before
// Every delay is at least min D_j^in + D - ρ > dt, so dθ̂/dt over a step is a known function of
// stored history: Simpson's rule on it plus cubic-Hermite history (θ̂ and dθ̂/dt at the nodes) is
// an explicit 4th-order scheme. The grid is t_k = D_M + k·dt (never accumulated), so the switch-on
// D_M (eq67), where dθ̂/dt jumps, is a node and costs no order. The grid, the breakpoints, the
// jump tracking and the cut rule (sim/step_grid.h, sim/step_cuts.h) and the history ring
// (sim/hermite_ring.h) are the batched kernel's own code, called for one case.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "core/delay_profile.h"
#include "core/dither.h"
#include "sim/history_buffer.h"
#include "sim/loop_spec.h"
#include "sim/sim_dimension.h"
#include "sim/step_cuts.h"
#include "sim/step_grid.h"
#include "sim/step_view.h"

namespace esv {

template <int N>
class ContinuousLoop {
 public:
  static constexpr int C = kSimCapacity<N>;  // array capacity (sim/sim_dimension.h)
  // n: N itself (a constant for the optimiser), or the LoopSpec's n when N = kDynamicDim.
  [[gnu::always_inline]] int n() const {
    if constexpr (N == kDynamicDim)
      return n_;
    else
      return N;
  }
  ContinuousLoop(const LoopSpec& loop, const Case& c)
      : dt_(loop.dt),
        inv_dt_(1.0 / loop.dt),
        inv_eps_(1.0 / loop.epsilon),
        origin_(estimator_start(loop)),
        horizon_(loop.horizon),
        grid_{origin_, dt_, inv_dt_, horizon_},
        blowup2_(loop.blowup * loop.blowup),
        Q_star_(c.Q_star),
        history_(history_nodes(loop), loop.dt, c.theta_hat0.data(), loop.n) {
    if constexpr (N == kDynamicDim) n_ = loop.n;
    const DelayProfile profile(c.delay, loop.rho, loop.dwell_step > 0 ? loop.dwell_step : loop.dt,
                               loop.file);
    // Corollary 2's phase shift S(t) = a sin(ω(t + D^in + D)), in turns of ω_1.
    shift_turns_ = loop.phase_shifted ? (loop.input_delays(0) + loop.output_delay) * inv_eps_ : 0;
    out_profile_ = profile;
    break_profile_ = profile;
    for (int j = 0; j < n(); ++j) {
      profile_[j] = profile;
      d_in_[j] = loop.input_delays(j);
      d_bar_[j] = loop.input_delays(j) + loop.output_delay;
      a_[j] = loop.amplitudes(j);
      k_M_[j] = 2.0 * loop.gains(j) / loop.amplitudes(j);  // k_j · (2/a_j)
      theta_star_[j] = c.theta_star(j);
      theta_hat0_[j] = c.theta_hat0(j);
      for (int i = 0; i < n(); ++i) {
        U_[j][i] = loop.U(j, i);
        Ua_[j][i] = loop.U(j, i) * loop.amplitudes(j);
        H_[j][i] = c.H(j, i);
      }
    }
    output_delay_ = loop.output_delay;
    // Stage times lie on the half-step grid t_m = D_M + m·dt/2: the demodulation sine and a sine
    // ΔD profile are stepped by rotation there (rhs is called with consecutive m).
    const double half = 0.5 * loop.dt;
    demod_.start(origin_ * inv_eps_, half * inv_eps_);
    sine_profile_ = profile.kind() == DelayProfileKind::Sine;
    for (int j = 0; j < n(); ++j)
      profile_rotor_[j].start(profile.nu_turns() * (origin_ - d_in_[j]) + profile.phi_turns(),
                              profile.nu_turns() * half);
    profile_level_ = profile.level();
    small_delta_ = kTwoPi * profile.bound() * inv_eps_ <= 0.1;
    for (int j = 0; j < n(); ++j)
      sincos_turns(shift_turns_ - d_bar_[j] * inv_eps_, lag_sin_[j], lag_cos_[j]);
  }

  template <class... Obs>
  SimResult run(Obs&... obs) {
    constexpr bool observe = sizeof...(Obs) > 0;
    const bool want_y = (wants_output(obs) || ...);
    SimResult result;
    result.state_bytes = sizeof(*this) + history_.bytes();

    // Before D_M: θ̂ = θ̂0, nothing to integrate; observers still see the plant's output.
    const std::int64_t k0 = grid_.nodes_before(), k_end = grid_.steps();
    if constexpr (observe) {
      for (std::int64_t k = -k0; k < 0; ++k) {
        const double t = grid_.time(static_cast<double>(k));
        if (t > horizon_) break;
        emit(t, static_cast<double>(k), theta_hat0_, want_y, obs...);
      }
    }
    if (k_end < 0) {
      result.time = horizon_;
      return result;
    }

    // f = U^T v: v_j = k_j M_j y_j, channel j's part, kept for the split steps (split_step).
    double theta[C], f0[C] = {}, fm[C], f1[C], v0[C], vm[C], v1[C];
    for (int i = 0; i < n(); ++i) theta[i] = theta_hat0_[i];
    {
      const std::int64_t m0[1] = {0};
      double f00[1][C], v00[1][C];
      rhs<1>(m0, f00, v00);  // right limit at D_M: the estimator is on
      for (int i = 0; i < n(); ++i) f0[i] = f00[0][i], v0[i] = v00[0][i];
    }
    history_.push(theta, f0);
    if constexpr (observe) emit(origin_, 0.0, theta, want_y, obs...);

    // First-generation breakpoints and the jumps of a square or switching ΔD (sim/step_cuts.h):
    // the steps that contain one are split there (split_step).
    CaseBreakpoints<C> breaks = find_breakpoints<C>(
        grid_, k_end, n(), d_bar_, out_profile_.bound(), [this](int j, double t) {
          // τ_j(t) - D_M, τ_j(t) = t - D̄_j - ΔD(t - D_j^in)
          return t - d_bar_[j] - break_profile_(t - d_in_[j]) - origin_;
        });
    double jump_at[C];  // profile time of each channel's next jump
    double held[C];     // and the value of its ΔD after the last jump taken
    for (int j = 0; j < n(); ++j) {
      jump_at[j] = break_profile_.next_jump_after(origin_ - d_in_[j]);
      held[j] = break_profile_(origin_ - d_in_[j]);
    }

    const double w = dt_ / 6.0;
    for (std::int64_t k = 0; k < k_end; ++k) {
      const double xk = static_cast<double>(k);
      {
        const std::int64_t ms[2] = {2 * k + 1, 2 * k + 2};  // midpoint and end of the step
        double fs[2][C], vs[2][C];
        rhs<2>(ms, fs, vs);
        for (int i = 0; i < n(); ++i) {
          fm[i] = fs[0][i], f1[i] = fs[1][i];
          vm[i] = vs[0][i], v1[i] = vs[1][i];
        }
      }
      const double t1 = grid_.time(xk + 1.0);
      bool jump_due = false;
      for (int j = 0; j < n(); ++j) jump_due |= jump_in_step(jump_at[j], t1, d_in_[j]);
      if (breaks.in_step(k) || jump_due) [[unlikely]] {
        StepCuts<C> cuts;  // the breakpoints, then each channel's jumps (as the batched lanes)
        StepJumps<C> jumps[C];
        const std::uint32_t broken = breaks.channels_in_step(k);
        cuts.add_breakpoints(breaks, k);
        for (int j = 0; j < n(); ++j) {
          jumps[j].before = held[j];
          take_jumps(break_profile_, jump_at[j], held[j], t1, d_in_[j],
                     [&](double jump, double after) {
                       jumps[j].add(jump, after);
                       cuts.add(j, jump + d_in_[j]);
                     });
        }
        split_step(xk, t1, cuts, broken, jumps, v0, vm, v1, theta);
      } else {
        for (int i = 0; i < n(); ++i) theta[i] += w * (f0[i] + 4.0 * fm[i] + f1[i]);  // Simpson
      }
      double norm2 = 0.0;
      for (int i = 0; i < n(); ++i) {
        norm2 += theta[i] * theta[i];
        f0[i] = f1[i];
        v0[i] = v1[i];
      }
      result.steps = k + 1;
      result.time = t1;
      if (!(norm2 <= blowup2_)) {  // also catches NaN
        result.status = SimStatus::Diverged;
        return result;
      }
      history_.push(theta, f1);
      if constexpr (observe) emit(t1, xk + 1.0, theta, want_y, obs...);
    }
    return result;
  }

  static std::int64_t history_nodes(const LoopSpec& loop) { return esv::history_nodes(loop); }

 private:
  template <class T>
  [[gnu::always_inline]] inline void harmonics(T s, T c, T* out) const {
    if constexpr (N == kDynamicDim)
      harmonics_sin(s, c, out, n_);
    else
      harmonics_sin<N>(s, c, out);
  }

  // y at a time τ whose history coordinate is x_tau = (τ - D_M)/dt.
  [[gnu::always_inline]] inline double output_at(double tau, double x_tau) const {
    double th[C], s[C];
    history_.at(x_tau, th);
    double s1, c1;
    sincos_turns(tau * inv_eps_ + shift_turns_, s1, c1);
    harmonics(s1, c1, s);  // sin(ω_i τ) = sin(2π i τ/ε)
    for (int i = 0; i < n(); ++i) s[i] *= a_[i];
    double e[C];
    for (int i = 0; i < n(); ++i) {
      double v = th[i] - theta_star_[i];
      for (int j = 0; j < n(); ++j) v += U_[j][i] * s[j];  // θ = θ̂ + U^T S
      e[i] = v;
    }
    double q = 0.0;
    for (int i = 0; i < n(); ++i) {
      double hi = 0.0;
      for (int j = 0; j < n(); ++j) hi += H_[i][j] * e[j];
      q += e[i] * hi;
    }
    return Q_star_ + 0.5 * q;
  }

  // dθ̂/dt at S half-step grid points t = D_M + m·dt/2. Channel j demodulates the output
  // measured D_j^in ago, whose output delay D + ΔD is taken at that measurement time (§1a).
  // Written as L = S·N independent lanes (stage, channel) so the compiler can interleave or
  // vectorise them: the work is latency-bound otherwise.
  // v[s][j]: channel j's k_j M_j y_j at stage s (f = U^T v).
  template <int S>
  [[gnu::always_inline]] inline void rhs(const std::int64_t* ms, double (*f)[C], double (*v)[C]) {
    constexpr int L = S * C;  // capacity; lanes in use: S * n()
    const int lanes = S * n();
    double t[S], x[S], dm[S][C];
    for (int s = 0; s < S; ++s) {
      x[s] = 0.5 * static_cast<double>(ms[s]);
      t[s] = grid_.time(x[s]);
      demod_.at(ms[s], sw_[s], cw_[s]);
      harmonics(sw_[s], cw_[s], dm[s]);  // sin(ω_j t)
    }
    double dd[L];
    for (int j = 0; j < n(); ++j)
      for (int s = 0; s < S; ++s) {
        if (sine_profile_) {
          double ps, pc;
          profile_rotor_[j].at(ms[s], ps, pc);
          dd[s * n() + j] = profile_level_ * ps;  // ρA sin(ν(t - D_j^in) + φ)
        } else {
          dd[s * n() + j] = profile_[j](t[s] - d_in_[j]);
        }
      }
    double tau[L], th[L][C];
    for (int l = 0; l < lanes; ++l) {
      const int s = l / n(), j = l % n();
      const double delay = d_bar_[j] + dd[l];
      tau[l] = t[s] - delay;
      history_.at(x[s] - delay * inv_dt_, th[l]);  // θ̂(τ)
    }
    // sin(ω_1 τ), τ = t - D̄_j - ΔD: while |ω_1 ΔD| <= 0.1, rotate sin(ω_1 t) (already known)
    // by the constant -ω_1 D̄_j and the small angle -ω_1 ΔD instead of a full sine.
    double sn[L], cs[L];
    if (small_delta_) {
      for (int l = 0; l < lanes; ++l) {
        const int s = l / n(), j = l % n();
        const double sa = sw_[s] * lag_cos_[j] + cw_[s] * lag_sin_[j];
        const double ca = cw_[s] * lag_cos_[j] - sw_[s] * lag_sin_[j];
        double sb, cb;
        sincos_small(-kTwoPi * inv_eps_ * dd[l], sb, cb);
        sn[l] = sa * cb + ca * sb;
        cs[l] = ca * cb - sa * sb;
      }
    } else {
      for (int l = 0; l < lanes; ++l) sincos_turns(tau[l] * inv_eps_ + shift_turns_, sn[l], cs[l]);
    }
    double y[L];
    for (int l = 0; l < lanes; ++l) {
      double sd[C];
      harmonics(sn[l], cs[l], sd);  // sin(ω_i τ)
      double e[C];
      for (int i = 0; i < n(); ++i) {
        double ei = th[l][i] - theta_star_[i];
        for (int j = 0; j < n(); ++j) ei += Ua_[j][i] * sd[j];  // θ = θ̂ + U^T S
        e[i] = ei;
      }
      double q = 0.0;
      for (int i = 0; i < n(); ++i) {
        double hi = 0.0;
        for (int j = 0; j < n(); ++j) hi += H_[i][j] * e[j];
        q += e[i] * hi;
      }
      y[l] = Q_star_ + 0.5 * q;
    }
    for (int s = 0; s < S; ++s) {
      for (int j = 0; j < n(); ++j) v[s][j] = k_M_[j] * dm[s][j] * y[s * n() + j];
      for (int i = 0; i < n(); ++i) {
        double acc = 0.0;
        for (int j = 0; j < n(); ++j) acc += U_[j][i] * v[s][j];  // U^T v
        f[s][i] = acc;
      }
    }
  }

  // A step [a0, b1] with kinks or jumps of dθ̂/dt. Each belongs to one channel j (its read-back
  // passes D_M, or its ΔD(t - D_j^in) jumps), and only that channel's part v_j of f = U^T v is not
  // smooth there: the step integrates each v_j on its own (sim/step_cuts.h):
  // - no kink or jump of channel j: Simpson on the step from the stage values;
  // - jumps of a held ΔD only (no breakpoint of j in the step, at most StepJumps::kMax):
  //   jump_integral, from values at the stages only;
  // - else composite Simpson on its smooth pieces between the cuts, v_j at the interior points by
  //   channel_direct; at each cut c the pieces end at c ∓ δ (δ = 1e-9 dt; the gap by the
  //   trapezoid rule), so each side sees its own limit of a jump. Which cuts are kept:
  //   StepCuts::kept, as on the batched lanes.
  static double simpson(double lo, double hi, double flo, double fmid, double fhi) {
    return (hi - lo) / 6.0 * (flo + 4.0 * fmid + fhi);
  }
  void split_step(double xk, double b1, const StepCuts<C>& cuts, std::uint32_t broken,
                  const StepJumps<C>* jumps, const double* v_start, const double* v_mid,
                  const double* v_end, double* theta) {
    const double a0 = grid_.time(xk), tm = grid_.time(xk + 0.5);
    const double delta = cut_gap(dt_);
    double integral[C];
    for (int j = 0; j < n(); ++j) {
      const StepJumps<C>& J = jumps[j];
      if (!((broken >> j) & 1u) && !J.overflow) {
        integral[j] = J.count ? jump_integral(j, a0, tm, b1, J, v_start[j], v_mid[j], v_end[j])
                              : simpson(a0, b1, v_start[j], v_mid[j], v_end[j]);
        continue;
      }
      double kept[StepCuts<C>::kMax];
      const int m = cuts.kept(j, a0, b1, delta, kept);
      double a = a0, va = v_start[j], sum = 0.0;
      for (int p = 0; p < m; ++p) {
        const double cl = kept[p] - delta, cr = kept[p] + delta;
        const double vl = channel_direct(j, cl);
        sum += simpson(a, cl, va, channel_direct(j, 0.5 * (a + cl)), vl);
        const double vr = channel_direct(j, cr);
        sum += delta * (vl + vr);
        a = cr;
        va = vr;
      }
      integral[j] = m > 0 ? sum + simpson(a, b1, va, channel_direct(j, 0.5 * (a + b1)), v_end[j])
                          : simpson(a0, b1, v_start[j], v_mid[j], v_end[j]);
    }
    for (int i = 0; i < n(); ++i) {
      double acc = 0.0;
      for (int j = 0; j < n(); ++j) acc += U_[j][i] * integral[j];  // U^T v
      theta[i] += acc;
    }
  }

  // ∫ v_j over the step [t0, t1] whose held ΔD jumps at J.at (jump_tail_weights): Simpson on v_j
  // at ΔD = J.before, plus each jump's difference v_r - v_(r-1) from t_c to t1, all from values at
  // the stages t0, tm, t1. The stage values v_start, v_mid, v_end are reused where their ΔD is the
  // one needed (t0: before; t1: after the last jump; tm: after the jumps at or before it).
  double jump_integral(int j, double t0, double tm, double t1, const StepJumps<C>& J,
                       double v_start, double v_mid, double v_end) {
    const double h = t1 - t0, s1 = t1 - d_in_[j];
    const int q = J.taken_by(tm - d_in_[j]);
    double prev0 = v_start;
    double prevm = q == 0 ? v_mid : channel_with(j, tm, J.before);
    double prev1 = channel_with(j, t1, J.before);
    const double base = simpson(t0, t1, prev0, prevm, prev1);
    double tail = 0.0;
    for (int r = 1; r <= J.count; ++r) {
      const double level = J.after[r - 1];
      const double cur0 = channel_with(j, t0, level);
      const double curm = q == r ? v_mid : channel_with(j, tm, level);
      const double cur1 = r == J.count ? v_end : channel_with(j, t1, level);
      double w0, wm, w1;
      jump_tail_weights((s1 - J.at[r - 1]) / h, w0, wm, w1);
      tail += w0 * (cur0 - prev0) + wm * (curm - prevm) + w1 * (cur1 - prev1);
      prev0 = cur0, prevm = curm, prev1 = cur1;
    }
    return base + h * tail;
  }

  // Channel j's part k_j M_j(t) y_j(t) of dθ̂/dt at t with ΔD = dD, plainly (full sines).
  double channel_with(int j, double t, double dD) {
    double sw, cw, dm[C];
    sincos_turns(t * inv_eps_, sw, cw);
    harmonics(sw, cw, dm);
    const double x = (t - origin_) * inv_dt_;
    const double delay = d_bar_[j] + dD;
    return k_M_[j] * dm[j] * output_at(t - delay, x - delay * inv_dt_);
  }

  // Channel j's part k_j M_j(t) y_j(t) of dθ̂/dt at any t, plainly (full sines, no rotors).
  double channel_direct(int j, double t) {
    return channel_with(j, t, break_profile_(t - d_in_[j]));
  }

  template <class... Obs>
  void emit(double t, double x, const double* theta, bool want_y, Obs&... obs) {
    double err[C] = {}, verr[C] = {};  // (zeroed: GCC cannot tell that n() >= 1)
    for (int i = 0; i < n(); ++i) err[i] = theta[i] - theta_star_[i];
    for (int i = 0; i < n(); ++i) {
      double s = 0.0;
      for (int j = 0; j < n(); ++j) s += U_[i][j] * err[j];
      verr[i] = s;
    }
    double y = std::numeric_limits<double>::quiet_NaN();
    if (want_y) {
      const double delay = output_delay_ + out_profile_(t);
      y = output_at(t - delay, x - delay * inv_dt_);
    }
    const StepView view{t, std::span<const double>(theta, n()), std::span<const double>(err, n()),
                        std::span<const double>(verr, n()), y};
    (obs(view), ...);
  }

  double dt_, inv_dt_, inv_eps_, origin_, horizon_;
  StepGrid grid_;  // t_k = D_M + k·dt (sim/step_grid.h)
  double blowup2_, Q_star_;
  double shift_turns_ = 0.0, output_delay_ = 0.0;
  double d_in_[C], d_bar_[C], a_[C], k_M_[C], theta_star_[C], theta_hat0_[C];
  double U_[C][C], H_[C][C];
  double Ua_[C][C];          // U_[j][i] · a_j: U^T S with the amplitudes folded in
  DelayProfile profile_[C];  // one per channel: each has its own switching cache
  DelayProfile out_profile_;
  DelayProfile break_profile_;  // for breakpoints and split steps
  Rotor demod_;
  Rotor profile_rotor_[C];
  bool sine_profile_ = false;
  bool small_delta_ = false;
  double lag_sin_[C], lag_cos_[C];  // sin, cos of ω_1 (shift - D̄_j)
  double sw_[2], cw_[2];            // sin, cos of ω_1 t at the stages being evaluated
  static constexpr double kTwoPi = 6.283185307179586476925;
  double profile_level_ = 0.0;
  HistoryBuffer<N> history_;
  int n_ = C;
};

}  // namespace esv
