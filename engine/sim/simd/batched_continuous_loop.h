// The continuous-time ES loop (docs/theory.md §1a; the physics and scheme of continuous_loop.h) for
// up to W cases at once (W = 2, 4 or 8: the target's native width), one case per SIMD lane. The
// lanes of a batch share the campaign's loop (ε, dt, delays, gains, amplitudes, U) and differ in
// θ*, Q*, H, θ̂0 and ΔD(t).
//   θ(t) = θ̂(t) + U^T S(t),  S_i(t) = a_i sin(ω_i t)                          (eq55)
//   y(t) = Q* + ½ (θ(t - D - ΔD(t)) - θ*)^T H (θ(t - D - ΔD(t)) - θ*)          (eq1)
//   dθ̂/dt = U^T [k_j M_j(t) y(t - D_j^in)]_j,  t >= D_M (eq67);  0 before
// Simpson's rule over the step plus cubic-Hermite history, on the grid t_k = D_M + k dt, as the
// scalar loop. The grid and its step times (sim/step_grid.h), the breakpoints, the jump tracking
// and the cut rule (sim/step_cuts.h, called per lane) and the history ring with its Hermite
// coefficients (sim/hermite_ring.h) are the scalar loop's own code; the differences from it are
// rounding only:
// - the history ring holds θ̂ - θ* (the plant needs only θ - θ*) on the lanes, so a read is three
//   fused multiply-adds per component; lanes whose lagged time falls in different intervals (ΔD
//   differs per lane) pick theirs by a masked blend over the few intervals that |ΔD| <= ρ can
//   reach;
// - channel j's output is y(t - D_j^in), one function of the profile time for all channels: where
//   the input delays differ by whole half steps (sim/loop_spec.h shared_output) it is evaluated
//   once per stage, for the channel with the shortest input delay, and read back by the others
//   from a ring (outputs_) later; the scalar loop evaluates each channel;
// - the demodulation M_j(t) and the dither at the nominal lags are the same for every lane:
//   scalar rotations by ω_1 dt/2 per half step, re-anchored exactly every kReanchor half steps;
// - the sine ΔD profiles advance by a rotation per half step, re-anchored by an exact sincos
//   every kReanchor half steps (the rotation's rounding drift stays ~1e-15 of ρ), and so does each
//   term of a multisine in a batch of multisines; the piecewise constant kinds (square,
//   switching, pieces) hold each lane's DelayProfile value until its next jump
//   (DelayProfile::next_jump_after), so DelayProfile is called only at the jumps (collect_cuts:
//   the next jump, and the new value but for a square wave); a batch that mixes kinds of two of
//   these paths evaluates DelayProfile per lane and stage;
// - the lagged dither sin(ω_1 τ), τ = t - D̄_j - ΔD per lane: the shared sincos at the nominal
//   lag rotated by the small angle ω_1 ΔD (Taylor; see lagged_dither), or, when ρ is not small,
//   the fdlibm polynomial on lanes (batched_lanes.h). No libm call anywhere in the step;
// - U^T S with the amplitudes folded in, as sin(ω_1 τ) times a polynomial in cos(ω_1 τ)
//   (Chebyshev; see output_from), and U^T [k_j M_j y_j] with the shared factors as scalars.
// Speed: the kernel is bound by the issue rate of 512-bit floating-point operations (one per
// cycle on the benchmark machine), so what counts is their number per step (~174 flop per lane
// for n = 2 with the outputs ring, bench/bm_batched.cpp) and that GCC unrolls the channel loop.
// The scheme is the scalar loop's, kinks and jumps included (sim/step_cuts.h):
// - a step where a lane's square/switching ΔD, seen by channel j ((profile jump) + D_j^in), jumps
//   integrates that channel's part by the jump-tail rule of ContinuousLoop::jump_integral, from
//   values at the stages only: the step's shared phases, the lagged read of rhs, at the ΔD
//   before and after each jump (jump_integral; all such lanes at once, round by round); with
//   shared outputs, a later channel whose lag is a whole number of steps takes the first
//   round's values at those levels from the first channel's same jump, lag steps before (the
//   same y at the same profile time), lane by lane where the levels agree;
// - a step that contains a lane's first-generation breakpoint (τ_j(t) = D_M, where dθ̂(τ_j)/dt
//   jumps from 0) is cut there for that lane, with the same bisection, the same cuts and the
//   same composite Simpson as ContinuousLoop::split_step (the lane on its own: channel_at, its
//   phases by small rotations from the step's end or full sines).
// The other lanes take the plain step. Simpson across a kink instead differs by ~1e-12 of θ̂;
// across a jump it is first order.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <vector>

#include "core/delay_profile.h"
#include "core/dither.h"
#include "sim/batched_kernel.h"
#include "sim/batched_lanes.h"
#include "sim/batched_step_view.h"
#include "sim/hermite_ring.h"
#include "sim/loop_spec.h"
#include "sim/simd/kernel_target.h"
#include "sim/simd/step_block.h"
#include "sim/step_cuts.h"
#include "sim/step_grid.h"
#include "sim/step_view.h"

namespace esv::inline ESV_KERNEL_NAMESPACE {

template <int N, int W>
class BatchedContinuousLoop {
  using Lanes = typename batch::LaneTypes<W>::Lanes;
  using LaneInts = typename batch::LaneTypes<W>::LaneInts;
  static constexpr std::int64_t kReanchor = 32;  // half steps between exact phase evaluations
  static constexpr double kShortCosLag = 0.035;  // see lagged_dither
  static constexpr double kCutRotation = 0.1;    // see channel_at
  // The outputs ring (share_outputs): y per half step; run() passes rhs its plan in a local.
  struct OutputSlot {
    Lanes y;
  };
  struct SharedOutputs {
    bool on = false;
    int first = 0;               // the channel that evaluates y
    OutputSlot* ring = nullptr;  // run()'s outputs_: ring[h & mask] is y at half step h
    std::int64_t mask = 0;
    std::int64_t lag[N] = {};  // channel j reads y lag[j] half steps after first wrote it
    std::int64_t deepest = 0;  // max of lag
  };

 public:
  // cases: 1..W cases (already validated against loop); lane l simulates cases[l], as case
  // first_case + l of the caller's span. Lanes past cases.size() repeat the last case, unseen.
  BatchedContinuousLoop(const LoopSpec& loop, std::span<const Case> cases, std::int64_t first_case)
      : dt_(loop.dt),
        inv_dt_(1.0 / loop.dt),
        inv_eps_(1.0 / loop.epsilon),
        origin_(estimator_start(loop)),
        horizon_(loop.horizon),
        grid_{origin_, dt_, inv_dt_, horizon_},
        blowup2_(loop.blowup * loop.blowup),
        output_delay_(loop.output_delay),
        u_identity_(u_is_identity(loop)),
        count_(static_cast<int>(cases.size())),
        first_case_(first_case) {
    shift_turns_ = loop.phase_shifted ? (loop.input_delays(0) + loop.output_delay) * inv_eps_ : 0;
    for (int j = 0; j < N; ++j) {
      d_in_[j] = loop.input_delays(j);
      d_bar_[j] = loop.input_delays(j) + loop.output_delay;
      k_M_[j] = 2.0 * loop.gains(j) / loop.amplitudes(j);
      for (int i = 0; i < N; ++i) {
        U_[j][i] = loop.U(j, i);
        U_lanes_[j][i] = Lanes{} + loop.U(j, i);
        Ua_[j][i] = loop.U(j, i) * loop.amplitudes(j);
      }
    }
    {
      // Chebyshev U_j in powers of c: U_0 = 1, U_1 = 2c, U_(j+1) = 2c U_j - U_(j-1).
      double cheb[N][N] = {};
      cheb[0][0] = 1.0;
      if (N > 1) cheb[1][1] = 2.0;
      for (int j = 2; j < N; ++j)
        for (int d = 0; d < N; ++d)
          cheb[j][d] = (d > 0 ? 2.0 * cheb[j - 1][d - 1] : 0.0) - cheb[j - 2][d];
      for (int i = 0; i < N; ++i)
        for (int d = 0; d < N; ++d) {
          double acc = 0.0;
          for (int j = 0; j < N; ++j) acc += Ua_[j][i] * cheb[j][d];
          dither_poly_[i][d] = Lanes{} + acc;
        }
    }
    constexpr double kTwoPi = 6.283185307179586476925;
    lag_angle_ = Lanes{} + -kTwoPi * inv_eps_;
    for (int l = 0; l < W; ++l) {
      const Case& c = cases[static_cast<std::size_t>(std::min(l, count_ - 1))];
      Q_star_[l] = c.Q_star;
      for (int i = 0; i < N; ++i) {
        theta_star_[i][l] = c.theta_star(i);
        theta_hat0_[i][l] = c.theta_hat0(i);
        theta_err0_[i][l] = c.theta_hat0(i) - c.theta_star(i);
        for (int j = 0; j < N; ++j) H_[i][j][l] = 0.5 * (c.H(i, j) + c.H(j, i));
        H_half_[i][l] = 0.5 * c.H(i, i);
      }
      const DelayProfile profile(c.delay, loop.rho, loop.dwell_step > 0 ? loop.dwell_step : loop.dt,
                                 loop.file);
      rho_max_ = std::max(rho_max_, profile.bound());
      out_profile_[l] = profile;
      for (int j = 0; j < N; ++j) profile_[j][l] = profile;
      // ΔD = level sin(2π(ν' t + φ')) in turns, exactly as DelayProfile computes it; constant
      // is the same form with ν' = 0, φ' = 1/4 (sin = 1 exactly), none has level 0.
      switch (c.delay.kind) {
        case DelayProfileKind::None:
          level_[l] = 0.0, nu_turns_[l] = 0.0, phi_turns_[l] = 0.25;
          break;
        case DelayProfileKind::Constant:
          level_[l] = loop.rho * c.delay.amplitude, nu_turns_[l] = 0.0, phi_turns_[l] = 0.25;
          break;
        case DelayProfileKind::Sine:
          level_[l] = loop.rho * c.delay.amplitude;
          nu_turns_[l] = c.delay.nu / kTwoPi;
          phi_turns_[l] = c.delay.phi / kTwoPi;
          break;
        case DelayProfileKind::MultiSine:
          sine_like_ = false;
          for (std::size_t k = 0; k < profile.terms(); ++k) {
            ms_coef_[k][l] = profile.term_coefficient(k);
            ms_nu_[k][l] = profile.term_nu_turns(k);
            ms_phi_[k][l] = profile.term_phi_turns(k);
          }
          ms_terms_ = std::max(ms_terms_, static_cast<int>(profile.terms()));
          break;
        default:
          sine_like_ = false;
          has_jumps_ = true;
      }
      const bool continuous =
          c.delay.kind == DelayProfileKind::Sine || c.delay.kind == DelayProfileKind::MultiSine;
      any_continuous_ = any_continuous_ || continuous;
      all_multisine_ = all_multisine_ && c.delay.kind == DelayProfileKind::MultiSine;
      held_lane_[l] = !continuous;
    }
    // No sine or multisine lane: every ΔD is held between jumps (none and constant never jump),
    // so the lag rotation is taken once per jump instead of once per stage.
    piecewise_ = !any_continuous_;
    multisine_ = all_multisine_;
    for (int k = 0; k < ms_terms_; ++k)  // one half step of each term's rotation
      batch::sincos_turns(ms_nu_[k] * (0.5 * dt_), ms_ds_[k], ms_dc_[k]);
    for (int j = 0; j < N; ++j) {
      lag_steps_[j] = d_bar_[j] * inv_dt_;
      for (int p = 0; p < 2; ++p) {
        double lo, hi;
        bounds(0.5 * p, d_bar_[j], lo, hi);
        span_[p][j][0] = static_cast<std::int64_t>(std::floor(lo));
        span_[p][j][1] = static_cast<std::int64_t>(std::floor(hi));
        extra_[p][j] = static_cast<int>(span_[p][j][1] - span_[p][j][0]);
        lag_frac_[p][j] =
            Lanes{} + ((0.5 * p - lag_steps_[j]) - static_cast<double>(span_[p][j][0]));
        pad_ = std::max(pad_, static_cast<std::size_t>(extra_[p][j]));
      }
    }
    share_outputs(loop);
    small_lag_ = batched_small_lag(rho_max_, inv_eps_);
    // The campaign's ρ, not the batch's: a lane's path must not depend on its batch mates.
    cut_rotation_ = kTwoPi * (loop.dt + loop.rho) * inv_eps_ <= kCutRotation;
    short_cos_ = kTwoPi * loop.rho * inv_eps_ <= kShortCosLag;  // the campaign's, not the batch's
    cos_8_ = Lanes{} + (short_cos_ ? 0.0 : 1.0 / 40320);
    esv::sincos_turns(0.5 * dt_ * inv_eps_, half_step_s_, half_step_c_);
    // One half step of the ΔD rotation, per lane.
    batch::sincos_turns(nu_turns_ * (0.5 * dt_), rot_ds_, rot_dc_);
    ring_ = Ring(history_nodes(loop), pad_);
  }

  // Runs every lane to the horizon (or its divergence); results[l] for lane l < cases.size().
  // block: where the steps' views go (flushed to its observer every kBatchedStepBlock steps and
  // at the end); null when Observe is false. want_y: the views carry y (a run-time flag, not a
  // template parameter: one instantiation fewer of this loop per width and dimension to compile,
  // for one predictable branch per observed step).
  template <bool Observe>
  ESV_LANES_INLINE void run(SimResult* results, StepBlock<N, W>* block, bool want_y) {
    constexpr bool observe = Observe;
    live_ = count_ >= 32 ? ~0u : (1u << count_) - 1u;
    const std::size_t bytes =
        (sizeof(*this) + ring_.bytes() + outputs_.size() * sizeof(OutputSlot) +
         jump_slots_.size() * sizeof(JumpSlot)) /
        W;
    for (int l = 0; l < count_; ++l) results[l] = SimResult{SimStatus::Completed, 0.0, 0, bytes};

    const std::int64_t k0 = grid_.nodes_before(), k_end = grid_.steps();
    if constexpr (observe) {
      for (std::int64_t k = -k0; k < 0; ++k) {
        const double t = grid_.time(static_cast<double>(k));
        if (t > horizon_) break;
        emit(t, static_cast<double>(k), theta_hat0_, *block, want_y);
      }
    }
    if (k_end < 0) {
      for (int l = 0; l < count_; ++l) results[l].time = horizon_;
      return;
    }

    // f = U^T v, v_j = km_j y_j (km_j = k_j M_j(t), shared): y and km kept for split_lanes.
    Lanes theta[N], f0[N], fm[N], f1[N], y0[N], ym[N], y1[N];
    double km0[N], kmm[N], km1[N];
    for (int i = 0; i < N; ++i) theta[i] = theta_hat0_[i];
    first_jumps();
    if (shared_.on) prefill_outputs();
    // The ring's plan in a local for the loop (a member would be reloaded at every stage: the
    // stages store through this).
    SharedOutputs outputs = shared_;
    outputs.ring = outputs_.data();
    rhs(origin_, 0, f0, y0, km0, outputs);  // right limit at D_M: the estimator is on
    {
      Lanes scaled[N];
      for (int i = 0; i < N; ++i) scaled[i] = dt_ * f0[i];
      ring_.start(theta_err0_, scaled, N);
    }
    if constexpr (observe) emit(origin_, 0.0, theta, *block, want_y);
    find_breakpoints(k_end);

    const double w = dt_ / 6.0;
    // Without a square, switching or pieces lane every jump_at_ is +inf (first_jumps): no jump is
    // ever due, so the test per step is left out (a local: a member would be reloaded every step).
    const bool jumps = has_jumps_;
    for (std::int64_t k = 0; k < k_end; ++k) {
      const double xk = static_cast<double>(k);
      const double tm = grid_.time(xk + 0.5), t1 = grid_.time(xk + 1.0);
      const bool split = k == next_split_k_ || (jumps && jump_due(t1));
      if (split) [[unlikely]]  // the lanes with a breakpoint or jump in this step
        collect_cuts(k, tm, t1);
      // (jumped_ and split_mask_ are set by collect_cuts only: tested after split, which is in a
      // register, so that a plain step reads neither)
      if (split && jumped_) [[unlikely]]
        hold_pieces(0);  // ΔD at t_m of the lanes that jumped
      rhs(tm, 2 * k + 1, fm, ym, kmm, outputs);
      if (split && jumped_) [[unlikely]]
        hold_pieces(1);  // and at t_(k+1)
      rhs(t1, 2 * k + 2, f1, y1, km1, outputs);
      if (split && split_mask_) [[unlikely]]
        split_lanes(k, t1, y0, ym, y1, km0, kmm, km1, theta);
      for (int i = 0; i < N; ++i) theta[i] += w * (f0[i] + 4.0 * fm[i] + f1[i]);  // Simpson
      if (split) [[unlikely]] {
        for (int l = 0; l < W; ++l)
          if ((split_mask_ >> l) & 1u)
            for (int i = 0; i < N; ++i) theta[i][l] = split_theta_[i][l];
        split_mask_ = 0;
        jumped_ = false;
      }
      Lanes norm2 = Lanes{};
      for (int i = 0; i < N; ++i) {
        norm2 += theta[i] * theta[i];
        f0[i] = f1[i];
        y0[i] = y1[i];
        km0[i] = km1[i];
      }
      const LaneInts over = !(norm2 <= blowup2_);  // also NaN
      const std::uint32_t bad = batch::any(over) ? batch::bits(over) & live_ : 0u;
      if (bad) [[unlikely]] {
        for (int l = 0; l < count_; ++l)
          if ((bad >> l) & 1u) results[l] = SimResult{SimStatus::Diverged, t1, k + 1, bytes};
        live_ &= ~bad;
        if (!live_) return;
        drop_jumps(bad);
      }
      push(theta, f1, k);
      if constexpr (observe) emit(t1, xk + 1.0, theta, *block, want_y);
    }
    if (k_end > 0)
      for (int l = 0; l < count_; ++l)
        if ((live_ >> l) & 1u) results[l].time = grid_.time(static_cast<double>(k_end));
    for (int l = 0; l < count_; ++l)
      if ((live_ >> l) & 1u) results[l].steps = k_end;
  }

 private:
  // The history: interval k, between nodes k and k+1, is θ̂(t_k + s dt) - θ* in power form
  // (sim/hermite_ring.h), offset by the lane's θ* (the plant only ever needs θ - θ*). The first
  // pad_ intervals are repeated past the end, so read_lag finds its intervals one after the other
  // without wrapping.
  struct RingLanes {
    using type = Lanes;
  };
  using Ring = HermiteRing<RingLanes, N>;
  using Interval = typename Ring::Interval;

  // Node k + 1 (θ̂ and dθ̂/dt there), closing interval k.
  ESV_LANES_INLINE void push(const Lanes* value, const Lanes* slope, std::int64_t) {
    Lanes offset[N], scaled[N];
    for (int i = 0; i < N; ++i) offset[i] = value[i] - theta_star_[i], scaled[i] = dt_ * slope[i];
    ring_.push(offset, scaled, N);
  }

  // θ̂ - θ* at history coordinate x (per lane; x < 0: the initial function θ̂0). Every lane's x lies
  // in [lo, hi] (scalars), so the intervals floor(lo)..floor(hi) cover all lanes.
  ESV_LANES_INLINE void read(Lanes x, double lo, double hi, Lanes* out) const {
    read_span(x, static_cast<std::int64_t>(std::floor(lo)),
              static_cast<std::int64_t>(std::floor(hi)), out);
  }
  // rhs's read of channel j at x = h/2 (p = h mod 2): history coordinate x - d̄_j/dt - dsteps
  // (dsteps = ΔD/dt per lane). Its intervals are first = floor(h/2) + span_[p][j][0] and the
  // extra_[p][j] after it (the ones bounds gives); relative to interval first the coordinate is
  // lag_frac_[p][j] - dsteps, a small number, so the lane's interval and its fraction in it come
  // from doubles (AVX2 has no conversion of 64-bit integers: it would go lane by lane through
  // scalar registers) and more accurately than from the large x.
  ESV_LANES_INLINE void read_lag(int j, std::int64_t h, Lanes dsteps, Lanes* out) const {
    const int p = static_cast<int>(h & 1);
    const std::int64_t first = (h >> 1) + span_[p][j][0];
    if (first < 0) [[unlikely]] {  // some lane may still read the initial function
      const double x = 0.5 * static_cast<double>(h);
      read_span((x - lag_steps_[j]) - dsteps, first, first + extra_[p][j], out);
      return;
    }
    const Lanes xr = lag_frac_[p][j] - dsteps;
    const Lanes m = batch::floor(xr);
    const Lanes s = xr - m;
    const Interval* iv = ring_.from(first);  // pad_ follow it
    Lanes c[4][N];
    for (int q = 0; q < 4; ++q)
      for (int i = 0; i < N; ++i) c[q][i] = iv->c[q][i];
    // The lanes in the e-th interval after first take its coefficients: straight code for the
    // one or two that |ΔD| <= ρ < dt reaches, a loop beyond.
    const int extra = extra_[p][j];
    const auto take = [&](int e) {
      const LaneInts here = m == static_cast<double>(e);
      for (int q = 0; q < 4; ++q)
        for (int i = 0; i < N; ++i) c[q][i] = batch::select(here, iv[e].c[q][i], c[q][i]);
    };
    if (extra >= 1) take(1);
    if (extra >= 2) take(2);
    for (int e = 3; e <= extra; ++e) take(e);
    for (int i = 0; i < N; ++i) out[i] = Ring::hermite(c, i, s);
  }

  // The same, every lane's interval floor(x) being in first..last (first < 0: some lane may still
  // read the initial function).
  ESV_LANES_INLINE void read_span(Lanes x, std::int64_t first, std::int64_t last,
                                  Lanes* out) const {
    if (last < 0) {
      for (int i = 0; i < N; ++i) out[i] = theta_err0_[i];
      return;
    }
    const std::int64_t m_lo = std::max<std::int64_t>(0, first);
    // x from interval m_lo on, its interval and its fraction in it: all exact (x - m_lo is a
    // multiple of ulp(x) below x, so the fraction s is x - floor(x) to the bit), doubles only
    // (AVX2 has no conversion of 64-bit integers: it would go lane by lane through scalars).
    const Lanes xr = x - static_cast<double>(m_lo);
    const Lanes m = batch::floor(xr);
    const Lanes s = xr - m;
    Lanes c[4][N];
    {
      const Interval& iv = ring_.interval(m_lo);
      for (int q = 0; q < 4; ++q)
        for (int i = 0; i < N; ++i) c[q][i] = iv.c[q][i];
    }
    for (std::int64_t r = 1; r <= last - m_lo; ++r) {
      const Interval& iv = ring_.interval(m_lo + r);
      const LaneInts here = m == static_cast<double>(r);
      for (int q = 0; q < 4; ++q)
        for (int i = 0; i < N; ++i) c[q][i] = batch::select(here, iv.c[q][i], c[q][i]);
    }
    for (int i = 0; i < N; ++i) out[i] = Ring::hermite(c, i, s);
    if (first < 0) {  // some lane may still read the initial function
      const LaneInts before = x < 0.0;
      for (int i = 0; i < N; ++i) out[i] = batch::select(before, theta_err0_[i], out[i]);
    }
  }

  // Scalar bounds of the history coordinate x - (d + ΔD)/dt over all lanes, |ΔD| <= rho_max_,
  // widened so that rounding never puts a lane outside.
  ESV_LANES_INLINE void bounds(double x, double d, double& lo, double& hi) const {
    lo = x - (d + rho_max_) * inv_dt_ - 1e-6;
    hi = x - (d - rho_max_) * inv_dt_ + 1e-6;
  }

  // sin, cos of ω_1 τ + shift at the lagged times τ = τ0 - ΔD (τ0 = t - nominal delay, shared).
  // |ω_1 ΔD| <= 2π ρ/ε = 2π μ is small (ρ = μ ε, eq21a): rotate the shared sincos of ω_1 τ0 by
  // the small angle, whose sin and cos are Taylor polynomials (degree 7 and 8; the first omitted
  // terms, φ^9/9! and φ^10/10!, are below 3e-15 for |φ| <= kBatchedSmallLag; cos to degree 6 when
  // the campaign's 2π ρ/ε <= kShortCosLag: φ^8/8! < 6e-17, below half an ulp of 1). Larger ΔD:
  // the full polynomial sincos on lanes.
  // (s0, c0): sin, cos of ω_1 τ0 + shift, used only on the Taylor path. rot: the small-angle
  // rotation of this dD when the caller has it already (a ΔD held between jumps), else null.
  ESV_LANES_INLINE void lagged_dither(double tau0, double s0, double c0, Lanes dD, Lanes& s1,
                                      Lanes& c1, const Lanes* rot = nullptr) const {
    if (small_lag_) {
      Lanes sp, cp;
      if (rot)
        sp = rot[0], cp = rot[1];
      else
        lag_rotation(dD, sp, cp);
      s1 = s0 * cp + c0 * sp;
      c1 = c0 * cp - s0 * sp;
    } else {
      batch::sincos_turns((tau0 - dD) * inv_eps_ + shift_turns_, s1, c1);
    }
  }

  // sin, cos of the small angle -ω_1 dD (see lagged_dither).
  ESV_LANES_INLINE void lag_rotation(Lanes dD, Lanes& sp, Lanes& cp) const {
    const Lanes phi = dD * lag_angle_;
    const Lanes z = phi * phi;
    sp = phi + phi * z * (-1.0 / 6 + z * (1.0 / 120 + z * (-1.0 / 5040)));
    // cos_8_ = 0 (short_cos_) gives the degree-6 polynomial to the bit (z * 0 + c = c), without
    // a branch.
    cp = 1.0 + z * (-0.5 + z * (1.0 / 24 + z * (-1.0 / 720 + z * cos_8_)));
  }

  // y at lagged times τ = tau0 - dD (per lane), θ̂ - θ* there being th. The dither term
  // (U^T S)_i = Σ_j U_ji a_j sin((j+1) ω_1 τ) = sin(ω_1 τ) P_i(cos ω_1 τ), P_i = Σ_j U_ji a_j U_j
  // (U_j: Chebyshev polynomials of the second kind, sin((j+1)x) = sin x U_j(cos x)), by Horner:
  // N multiply-adds per component instead of the harmonics and N products.
  ESV_LANES_INLINE Lanes output_from(const Lanes* th, double tau0, double s0, double c0, Lanes dD,
                                     const Lanes* rot = nullptr) const {
    Lanes s1, c1;
    lagged_dither(tau0, s0, c0, dD, s1, c1, rot);
    return output_of(th, s1, c1);
  }
  // y from θ̂ - θ* (th) and sin, cos of ω_1 τ + shift at the lagged times (s1, c1).
  ESV_LANES_INLINE Lanes output_of(const Lanes* th, Lanes s1, Lanes c1) const {
    Lanes e[N];
    for (int i = 0; i < N; ++i) {
      Lanes p = dither_poly_[i][N - 1];
      for (int d = N - 2; d >= 0; --d) p = p * c1 + dither_poly_[i][d];
      e[i] = th[i] + s1 * p;  // θ - θ* = θ̂ - θ* + U^T S
    }
    // Q* + ½ e^T H e with H symmetric (true H = H̄ + ΔH, A4):
    // Q* + ½ Σ_i e_i (H_ii e_i + 2 Σ_{j>i} H_ij e_j).
    Lanes q = Q_star_;
    for (int i = 0; i < N; ++i) {
      Lanes row = H_half_[i] * e[i];
      for (int j = i + 1; j < N; ++j) row += H_[i][j] * e[j];
      q += e[i] * row;
    }
    return q;
  }

  // y at lagged times τ = tau0 - dD (per lane) whose history coordinate is x_tau.
  ESV_LANES_INLINE Lanes output_at(double tau0, double s0, double c0, Lanes dD, Lanes x_tau,
                                   double lo, double hi, const Lanes* rot = nullptr) const {
    Lanes th[N];
    read(x_tau, lo, hi, th);  // θ̂ - θ*
    return output_from(th, tau0, s0, c0, dD, rot);
  }

  // ΔD of every lane for channel j at half step h (time t = t_h - D_j^in). Sine-like profiles:
  // rotation by one half step, re-anchored exactly every kReanchor half steps. Called for
  // h = 0, 1, 2, ... in order, once per channel.
  ESV_LANES_INLINE Lanes channel_delay(int j, std::int64_t h, double t) {
    if (piecewise_) return piece_value_[j];  // held between jumps (collect_cuts, hold_pieces)
    if (multisine_) [[unlikely]]
      return multisine_delay(j, h, t);
    if (!sine_like_) {
      Lanes out;
      for (int l = 0; l < W; ++l) out[l] = profile_[j][l](t);
      return out;
    }
    if (h % kReanchor == 0) {
      Lanes ps, pc;
      batch::sincos_turns(nu_turns_ * t + phi_turns_, ps, pc);
      rot_s_[j] = level_ * ps;  // ΔD and its quadrature partner: the rotation is linear
      rot_c_[j] = level_ * pc;
    } else {
      const Lanes s = rot_s_[j], c = rot_c_[j];
      rot_s_[j] = s * rot_dc_ + c * rot_ds_;
      rot_c_[j] = c * rot_dc_ - s * rot_ds_;
    }
    return rot_s_[j];
  }

  // Multisine batches: each term as the sine profile, by its own rotation re-anchored every
  // kReanchor half steps, summed in DelayProfile's order from +0 (so the sum is never -0, and a
  // lane with fewer terms than its batch mates adds ±0 without changing a bit).
  ESV_LANES_INLINE Lanes multisine_delay(int j, std::int64_t h, double t) {
    Lanes sum = Lanes{};
    if (h % kReanchor == 0) {
      for (int k = 0; k < ms_terms_; ++k) {
        Lanes ps, pc;
        batch::sincos_turns(ms_nu_[k] * t + ms_phi_[k], ps, pc);
        ms_s_[j][k] = ms_coef_[k] * ps;
        ms_c_[j][k] = ms_coef_[k] * pc;
        sum += ms_s_[j][k];
      }
      return sum;
    }
    for (int k = 0; k < ms_terms_; ++k) {
      const Lanes s = ms_s_[j][k], c = ms_c_[j][k];
      ms_s_[j][k] = s * ms_dc_[k] + c * ms_ds_[k];
      ms_c_[j][k] = c * ms_dc_[k] - s * ms_ds_[k];
      sum += ms_s_[j][k];
    }
    return sum;
  }

  // dθ̂/dt at t (x = (t - D_M)/dt, h = 2x): as ContinuousLoop::rhs, per lane.
  // The phases every lane shares advance by the same angle each half step: ω_1 t (the
  // demodulation) and ω_1 (t - D̄_j) + shift (the nominal lags). A rotation per half step,
  // re-anchored by an exact sincos every kReanchor half steps. Called for h = 0, 1, 2, ...
  // The N + 1 phases travel as kPhaseVecs vectors (one for n = 2 on AVX2): each lane of them is
  // one phase, rotated with the others by the one angle, re-anchored by one vector sincos (the
  // same kernel as the scalar sincos_turns).
  ESV_LANES_INLINE void shared_phases(double t, std::int64_t h) {
    if (h % kReanchor == 0) {
      alignas(64) double u[kPhaseVecs * W] = {};
      for (int j = 0; j < N; ++j) u[j] = (t - d_bar_[j]) * inv_eps_ + shift_turns_;
      u[N] = t * inv_eps_;
      for (int v = 0; v < kPhaseVecs; ++v) {
        Lanes s, c;
        batch::sincos_turns(batch::load<Lanes>(u + v * W), s, c);
        batch::store(phase_s_ + v * W, s);
        batch::store(phase_c_ + v * W, c);
      }
      return;
    }
    for (int v = 0; v < kPhaseVecs; ++v) {
      const Lanes s = batch::load<Lanes>(phase_s_ + v * W),
                  c = batch::load<Lanes>(phase_c_ + v * W);
      batch::store(phase_s_ + v * W, s * half_step_c_ + c * half_step_s_);
      batch::store(phase_c_ + v * W, c * half_step_c_ - s * half_step_s_);
    }
  }

  // dθ̂/dt at t = D_M + h dt/2 (history coordinate x = h/2): as ContinuousLoop::rhs, per lane.
  // f_i = Σ_j U_ji v_j, v_j = k_j M_j(t) y_j (k_j M_j(t) shared by the lanes).
  // y[j]: channel j's output y_j, km[j] = k_j M_j(t) (f = U^T [km_j y_j]).
  ESV_LANES_INLINE void rhs(double t, std::int64_t h, Lanes* f, Lanes* y, double* km,
                            const SharedOutputs& outputs) {
    double m[N];
    shared_phases(t, h);
    esv::harmonics_sin<N>(phase_s_[N], phase_c_[N], m);  // M_j(t) a_j/2: shared by all lanes
    for (int j = 0; j < N; ++j) km[j] = k_M_[j] * m[j];
    Lanes newest = {};  // the first channel's y (shared outputs)
#pragma GCC unroll 4
    for (int j = 0; j < N; ++j) {
      if (outputs.on && j != outputs.first) continue;  // taken from the ring below
      const Lanes dD = channel_delay(j, h, t - d_in_[j]);
      Lanes th[N];
      read_lag(j, h, dD * inv_dt_, th);  // θ̂ - θ*
      y[j] = newest = output_from(th, t - d_bar_[j], phase_s_[j], phase_c_[j], dD,
                                  piecewise_ ? piece_rot_[j] : nullptr);
    }
    if (outputs.on) {
      outputs.ring[h & outputs.mask].y = newest;
      // (lag[first] = 0: the first channel reads back what it just wrote, without a test)
#pragma GCC unroll 4
      for (int j = 0; j < N; ++j) y[j] = outputs.ring[(h - outputs.lag[j]) & outputs.mask].y;
    }
    Lanes v[N];
    for (int j = 0; j < N; ++j) v[j] = km[j] * y[j];
    if (u_identity_) {  // U^T v = v bit for bit on live lanes (finite v: 1 v_i + 0 v_j = v_i)
      for (int i = 0; i < N; ++i) f[i] = v[i];
      return;
    }
    for (int i = 0; i < N; ++i) {
      Lanes acc = U_lanes_[0][i] * v[0];
      for (int j = 1; j < N; ++j) acc += U_lanes_[j][i] * v[j];  // U^T v
      f[i] = acc;
    }
  }

  // Channel j's y_j(t) = y(t - D_j^in) (sim/loop_spec.h shared_output): where the input delays
  // differ by whole half steps, y is evaluated once per half step, for the channel with the
  // shortest input delay (the newest profile time), and the other channels take it from
  // outputs_, lag[j] half steps later: one output evaluation per stage instead of N.
  // Else every channel evaluates its own.
  void share_outputs(const LoopSpec& loop) {
    const SharedOutput plan = shared_output(loop);
    if (!plan.shared || static_cast<int>(plan.lag.size()) != N) return;
    for (int j = 0; j < N; ++j) shared_.lag[j] = plan.lag[static_cast<std::size_t>(j)];
    outputs_.assign(static_cast<std::size_t>(plan.slots), OutputSlot{});
    shared_.mask = plan.slots - 1;
    shared_.deepest = plan.deepest;
    shared_.first = plan.first;
    shared_.on = true;
    // Square, switching and pieces lanes only (the held ΔD that jumps): the later channels whose
    // lag is a whole number of steps take the first channel's jump-step values (jump_integral).
    if (!has_jumps_) return;
    std::int64_t deepest = 0;
    for (int j = 0; j < N; ++j)
      if (j != shared_.first && shared_.lag[j] > 0 && shared_.lag[j] % 2 == 0) {
        jump_lag_[j] = static_cast<int>(shared_.lag[j] / 2);
        deepest = std::max<std::int64_t>(deepest, jump_lag_[j]);
      }
    if (deepest == 0) return;
    std::int64_t slots = 1;
    while (slots <= deepest) slots *= 2;
    jump_slots_.assign(static_cast<std::size_t>(slots), JumpSlot{});
    jump_slot_mask_ = slots - 1;
    jump_slots_on_ = true;
  }
  // y(s) at the half steps before the first stage that the later channels read at their start
  // (s = t_h - D_first^in, h < 0): θ̂ there is still θ̂0 (the read-back lies before D_M), the
  // dither and ΔD are evaluated directly.
  void prefill_outputs() {
    for (std::int64_t h = -shared_.deepest; h < 0; ++h) {
      const double s = grid_.time(0.5 * static_cast<double>(h)) - d_in_[shared_.first];
      Lanes dD;
      for (int l = 0; l < W; ++l) dD[l] = out_profile_[l](s);
      const Lanes tau = (s - output_delay_) - dD;  // the read-back time
      const Lanes x = (tau - origin_) * inv_dt_;
      Lanes th[N], s1, c1;
      double lo = x[0], hi = x[0];
      for (int l = 1; l < W; ++l) lo = std::min(lo, x[l]), hi = std::max(hi, x[l]);
      read(x, lo, hi, th);
      batch::sincos_turns(tau * inv_eps_ + shift_turns_, s1, c1);
      outputs_[static_cast<std::size_t>(h & shared_.mask)].y = output_of(th, s1, c1);
    }
  }

  // First-generation breakpoints, per lane, by the scalar loop's own search (sim/step_cuts.h):
  // where channel j's read-back τ_j(t) = t - D̄_j - ΔD(t - D_j^in) first passes D_M strictly
  // inside a step, sorted by time.
  void find_breakpoints(std::int64_t k_end) {
    for (int l = 0; l < W; ++l) {
      breaks_[l] = CaseBreakpoints<N>{};
      if (l >= count_) continue;  // unseen lanes repeat the last case: no split needed
      DelayProfile& profile = out_profile_[l];
      breaks_[l] = esv::find_breakpoints<N>(
          grid_, k_end, N, d_bar_, profile.bound(),
          [&](int j, double t) { return t - d_bar_[j] - profile(t - d_in_[j]) - origin_; });
    }
    update_next_split();
  }
  void update_next_split() {
    next_split_k_ = -1;
    for (int l = 0; l < W; ++l) {
      const std::int64_t k = breaks_[l].next_step();
      if (k >= 0 && (next_split_k_ < 0 || k < next_split_k_)) next_split_k_ = k;
    }
  }

  // Square, switching (and constant, none) ΔD: channel j of lane l sees the value held_[j][l]
  // until its next jump jump_at_[j][l] (profile time: t - D_j^in), where dθ̂/dt jumps. The jumps
  // come from DelayProfile::next_jump_after, as ContinuousLoop::run tracks them, and each new
  // value from DelayProfile::value_after_jump (take_jumps): ΔD is constant between jumps, so this
  // is DelayProfile's value at every t, as the scalar loop gets it by calling it at every stage.
  void first_jumps() {
    constexpr double inf = std::numeric_limits<double>::infinity();
    for (int j = 0; j < N; ++j) {
      for (int l = 0; l < W; ++l) {
        const bool tracked = has_jumps_ && l < count_;
        jump_at_[j][l] = tracked ? profile_[j][l].next_jump_after(origin_ - d_in_[j]) : inf;
        held_[j][l] = held_lane_[l] ? profile_[j][l](origin_ - d_in_[j]) : 0.0;
        piece_value_[j][l] = held_[j][l];
      }
      lag_rotation(piece_value_[j], piece_rot_[j][0], piece_rot_[j][1]);
    }
    update_next_jump();
  }
  // Dead lanes and the unseen ones hold jump_at_ = +inf, so the minimum needs no mask.
  ESV_LANES_INLINE void update_next_jump() {
    for (int j = 0; j < N; ++j) next_jump_[j] = batch::min_lane(batch::load<Lanes>(jump_at_[j]));
  }
  void drop_jumps(std::uint32_t dead) {  // diverged lanes: their jumps no longer matter
    for (int l = 0; l < W; ++l)
      if ((dead >> l) & 1u)
        for (int j = 0; j < N; ++j) jump_at_[j][l] = std::numeric_limits<double>::infinity();
    update_next_jump();
  }
  // Whether some channel sees a jump in the step ending at t1: the same comparison of profile
  // times as collect_cuts makes, so a due jump is never skipped.
  ESV_LANES_INLINE bool jump_due(double t1) const {
    bool due = false;
    for (int j = 0; j < N; ++j) due |= jump_in_step(next_jump_[j], t1, d_in_[j]);
    return due;
  }
  // ΔD of channel j, lane l, at profile time s inside the step collect_cuts took: the value
  // before the step, or after the last of its jumps at or before s.
  double held_at(int j, int l, double s) {
    if (jump_overflow_[j][l]) return profile_[j][l](s);
    double v = before_[j][l];
    for (int i = 0; i < n_jumps_[j][l]; ++i)
      if (jump_t_[j][i][l] <= s) v = jump_after_[j][i][l];
    return v;
  }
  // Piecewise batches: channel j's held ΔD at the step's midpoint (stage 0) or end (stage 1), and
  // its lag rotation, for rhs.
  ESV_LANES_INLINE void hold_pieces(int stage) {
    for (int j = 0; j < N; ++j)
      if (stage_moved_[j]) {
        piece_value_[j] = batch::load<Lanes>(stage_value_[stage][j]);
        lag_rotation(piece_value_[j], piece_rot_[j][0], piece_rot_[j][1]);
      }
  }

  // Step k = [t0, t1] (t_m its midpoint) has a breakpoint or a jump for some lane: before the
  // step's stages, take each lane's jumps seen by each channel (jump_at_ <= t1 - D_j^in) and their
  // new values, the held ΔD at t_m and t1 for rhs (piecewise batches: jumped_, stage_value_),
  // and the cuts split_lanes integrates: sorted per channel, those at an end or on the previous
  // cut dropped (as ContinuousLoop::split_step). split_mask_: the lanes with a kept cut. Only the
  // lanes with something in the step are visited.
  ESV_LANES_INLINE void collect_cuts(std::int64_t k, double tm, double t1) {
    split_mask_ = 0;
    jumped_ = false;
    const double t0 = grid_.time(static_cast<double>(k));
    double stage_s[2][N];  // profile times of the stages, as rhs computes them
    std::uint32_t due[N], any_due = 0;
    for (int j = 0; j < N; ++j) {
      stage_s[0][j] = tm - d_in_[j], stage_s[1][j] = t1 - d_in_[j];
      due[j] = batch::bits(jump_in_step(batch::load<Lanes>(jump_at_[j]), t1, d_in_[j]));
      any_due |= due[j];
      stage_moved_[j] = false;
      std::memset(complex_[j], 0, sizeof complex_[j]);
      std::memset(jump_lane_[j], 0, sizeof jump_lane_[j]);
      std::memcpy(before_[j], held_[j], sizeof before_[j]);
      // (n_jumps_, jump_overflow_, n_kept_: set by collect_lane for each lane it visits, and read
      // only for those)
      if (piecewise_) {
        std::memcpy(stage_value_[0][j], &piece_value_[j], sizeof(Lanes));
        std::memcpy(stage_value_[1][j], &piece_value_[j], sizeof(Lanes));
      }
    }
    const bool breaks = k == next_split_k_;
    if (breaks)
      for (int l = 0; l < count_; ++l)
        if (breaks_[l].in_step(k)) any_due |= 1u << l;
    any_due &= live_;
    for (std::uint32_t rest = any_due; rest; rest &= rest - 1) {
      const int l = __builtin_ctz(rest);
      collect_lane(l, k, t0, t1, stage_s, due);
    }
    if (breaks) update_next_split();
    update_next_jump();
  }
  void collect_lane(int l, std::int64_t k, double t0, double t1, const double (&stage_s)[2][N],
                    const std::uint32_t* due) {
    const double delta = cut_gap(dt_);
    // Each channel's jumps in the step and the values after them (as ContinuousLoop::run takes
    // them), and the breakpoints: which channels take the cuts.
    const std::uint32_t broken = breaks_[l].channels_in_step(k);
    bool cut = broken != 0;  // some channel takes the cuts
    for (int j = 0; j < N; ++j) {
      n_jumps_[j][l] = 0;
      jump_overflow_[j][l] = false;
      if (!((due[j] >> l) & 1u)) continue;
      DelayProfile& profile = profile_[j][l];
      int n = 0;
      take_jumps(
          profile, jump_at_[j][l], held_[j][l], t1, d_in_[j], [&](double jump, double after) {
            if (n < kMaxJumps)
              jump_t_[j][n][l] = jump, jump_after_[j][n][l] = after, ++n;
            else
              jump_overflow_[j][l] = cut = true;  // too many to keep: held_at asks the profile
          });
      n_jumps_[j][l] = n;
      int q = 0;  // the jumps the midpoint stage sees (held_at)
      for (int i = 0; i < n; ++i)
        if (jump_t_[j][i][l] <= stage_s[0][j]) q = i + 1;
      mid_jumps_[j][l] = q;
      if (piecewise_) {
        stage_value_[0][j][l] = held_at(j, l, stage_s[0][j]);
        stage_value_[1][j][l] = held_[j][l];
        stage_moved_[j] = true;
        jumped_ = true;
      }
    }
    // The cuts (sim/step_cuts.h) only where some channel takes them, in ContinuousLoop::run's
    // order: the breakpoints, then each channel's jumps (StepCuts keeps the first kMax, and no
    // more than kMaxJumps of one channel, so the jumps kept here are all it can take).
    StepCuts<N> cuts;
    if (cut) {
      cuts.add_breakpoints(breaks_[l], k);
      for (int j = 0; j < N; ++j)
        for (int r = 0; r < n_jumps_[j][l]; ++r) cuts.add(j, jump_t_[j][r][l] + d_in_[j]);
    }
    for (int j = 0; j < N; ++j) {
      // Jumps of a held ΔD only: the jump-tail rule (split_lanes, lane-wide).
      if (!((broken >> j) & 1u) && !jump_overflow_[j][l]) {
        if (n_jumps_[j][l] > 0) jump_lane_[j][l] = 1, split_mask_ |= 1u << l;
        continue;
      }
      // A breakpoint of channel j, or more jumps than kept: the cuts, the lane on its own.
      double kept[kMaxCuts];
      const int m = cuts.kept(j, t0, t1, delta, kept);
      for (int r = 0; r < m; ++r) kept_[j][r][l] = kept[r];
      n_kept_[j][l] = m;
      if (!m) continue;
      split_mask_ |= 1u << l;
      complex_[j][l] = 1;
    }
  }

  // Step k = [t0, t1] for the lanes of split_mask_ (collect_cuts), as ContinuousLoop's
  // split_step integrates it: each channel's part v_j = km_j y_j of f on its own, by Simpson on
  // the step from the stage values where the lane's channel j has no cut, by composite Simpson on
  // its smooth pieces otherwise (same cuts, same δ gaps). Lane-wide: round r takes every lane's
  // r-th cut of channel j, masked to the lanes that have one, so the evaluations (channel_at)
  // serve all cut lanes at once and a lane's values never depend on its batch mates. θ̂ at the
  // step's end for the caller to put in place of plain Simpson: split_theta_ on those lanes.
  static constexpr int kMaxCuts = StepCuts<N>::kMax;
  ESV_LANES_INLINE static Lanes simpson(Lanes lo, Lanes hi, Lanes flo, Lanes fmid, Lanes fhi) {
    return (hi - lo) / 6.0 * (flo + 4.0 * fmid + fhi);
  }
  // ΔD of channel j, lane l at time t of the current step (profile time t - D_j^in).
  double delay_in_step(int j, int l, double t) {
    return held_lane_[l] ? held_at(j, l, t - d_in_[j]) : out_profile_[l](t - d_in_[j]);
  }
  ESV_LANES_INLINE void split_lanes(std::int64_t k, double t1, const Lanes* y_start,
                                    const Lanes* y_mid, const Lanes* y_end, const double* km_start,
                                    const double* km_mid, const double* km_end,
                                    const Lanes* theta) {
    const double t0 = grid_.time(static_cast<double>(k));
    const double delta = cut_gap(dt_);
    const Lanes a0 = Lanes{} + t0, b1 = Lanes{} + t1;
    const double t_mid = 0.5 * (t0 + t1);  // where masked-out lanes evaluate, unseen
    // The stages for jump_integral: times, k_j M_j, and each channel's nominal lagged dither phase
    // (rhs left it at t1; a half step back is tm, another t0).
    StageValues stage;
    stage.t[0] = t0, stage.t[1] = grid_.time(static_cast<double>(k) + 0.5), stage.t[2] = t1;
    for (int j = 0; j < N; ++j) {
      stage.km[0][j] = km_start[j], stage.km[1][j] = km_mid[j], stage.km[2][j] = km_end[j];
      stage.s[2][j] = phase_s_[j], stage.c[2][j] = phase_c_[j];
      for (int p = 2; p > 0; --p) {
        stage.s[p - 1][j] = stage.s[p][j] * half_step_c_ - stage.c[p][j] * half_step_s_;
        stage.c[p - 1][j] = stage.c[p][j] * half_step_c_ + stage.s[p][j] * half_step_s_;
      }
    }
    Lanes integral[N];
    for (int j = 0; j < N; ++j) {
      const Lanes v_start = km_start[j] * y_start[j], v_mid = km_mid[j] * y_mid[j],
                  v_end = km_end[j] * y_end[j];
      const Lanes plain = simpson(a0, b1, v_start, v_mid, v_end);
      const LaneInts n = batch::load<LaneInts>(n_kept_[j]),
                     complex = batch::load<LaneInts>(complex_[j]) != 0,
                     jumped = batch::load<LaneInts>(jump_lane_[j]) != 0;
      integral[j] = plain;
      if (batch::any(jumped))
        integral[j] =
            batch::select(jumped, jump_integral(j, k, stage, v_start, v_mid, v_end), integral[j]);
      if (!batch::any(complex)) continue;
      // Per lane and round r: the piece start a, the cut's sides cl, cr, the piece's midpoint
      // ml; at [rounds]: the last piece's start and midpoint. ΔD of channel j at each evaluation
      // time, taken here, outside the vector code (a call there makes every lane value spill).
      int rounds = 0;
      for (int l = 0; l < W; ++l)
        if (complex_[j][l]) rounds = std::max(rounds, static_cast<int>(n_kept_[j][l]));
      alignas(64) double pa[kMaxCuts + 1][W], pl[kMaxCuts][W], pm[kMaxCuts + 1][W], pr[kMaxCuts][W];
      alignas(64) double dl[kMaxCuts][W], dm[kMaxCuts + 1][W], dr[kMaxCuts][W];
      for (int l = 0; l < W; ++l) {
        const int m = complex_[j][l] ? static_cast<int>(n_kept_[j][l]) : 0;
        double a = t0;
        for (int r = 0; r < rounds; ++r) {
          if (r < m) {
            const double cl = kept_[j][r][l] - delta, cr = kept_[j][r][l] + delta;
            const double ml = 0.5 * (a + cl);
            pa[r][l] = a, pl[r][l] = cl, pm[r][l] = ml, pr[r][l] = cr;
            dl[r][l] = delay_in_step(j, l, cl);
            dm[r][l] = delay_in_step(j, l, ml);
            dr[r][l] = delay_in_step(j, l, cr);
            a = cr;
          } else {
            pa[r][l] = t0, pl[r][l] = pm[r][l] = pr[r][l] = t_mid;
            dl[r][l] = dm[r][l] = dr[r][l] = 0.0;
          }
        }
        pa[rounds][l] = a;
        pm[rounds][l] = m > 0 ? 0.5 * (a + t1) : t_mid;
        dm[rounds][l] = m > 0 ? delay_in_step(j, l, pm[rounds][l]) : 0.0;
      }
      Lanes va = v_start, sum = {};
      for (int r = 0; r < rounds; ++r) {
        const LaneInts on = static_cast<std::int64_t>(r) < n;
        const Lanes a = batch::load<Lanes>(pa[r]), cl = batch::load<Lanes>(pl[r]),
                    cr = batch::load<Lanes>(pr[r]);
        const Lanes vl = channel_at(j, cl, batch::load<Lanes>(dl[r]), k, t1);
        const Lanes vm = channel_at(j, batch::load<Lanes>(pm[r]), batch::load<Lanes>(dm[r]), k, t1);
        Lanes next = sum + simpson(a, cl, va, vm, vl);
        const Lanes vr = channel_at(j, cr, batch::load<Lanes>(dr[r]), k, t1);
        next += delta * (vl + vr);  // the gap [cl, cr], by the trapezoid rule
        sum = batch::select(on, next, sum);
        va = batch::select(on, vr, va);
      }
      const Lanes vm =
          channel_at(j, batch::load<Lanes>(pm[rounds]), batch::load<Lanes>(dm[rounds]), k, t1);
      const Lanes tail = simpson(batch::load<Lanes>(pa[rounds]), b1, va, vm, v_end);
      integral[j] = batch::select(complex, sum + tail, integral[j]);
    }
    for (int i = 0; i < N; ++i) {
      Lanes acc = {};
      for (int j = 0; j < N; ++j) acc += U_[j][i] * integral[j];  // U^T v
      split_theta_[i] = theta[i] + acc;
    }
  }

  // ∫ of channel j's part v_j over step k on the lanes of jump_lane_[j] (a held ΔD that jumps in
  // the step, no breakpoint of j there), as ContinuousLoop::jump_integral: Simpson on v_j at
  // ΔD = before_, plus each jump's difference v_r - v_(r-1) from the jump to t1 by
  // jump_tail_weights (sim/step_cuts.h), from values at the stages only (stage_v: the shared
  // phases, the lagged read of rhs, no sincos). Round r takes every lane's r-th jump; a lane's
  // rounds past its own jumps add nothing, and each value is taken the same way whatever its
  // batch mates need, so a lane's bits are its own.
  struct StageValues {
    double t[3], km[3][N], s[3][N], c[3][N];  // t0, tm, t1; k_j M_j; sin, cos of the nominal lag
  };
  ESV_LANES_INLINE Lanes jump_integral(int j, std::int64_t k, const StageValues& st, Lanes v_start,
                                       Lanes v_mid, Lanes v_end) {
    const double h = st.t[2] - st.t[0], s1 = st.t[2] - d_in_[j];
    const auto stage_y = [&](int p, Lanes level) {  // y_j at stage p with ΔD = level
      Lanes th[N];
      read_lag(j, 2 * k + p, level * inv_dt_, th);  // θ̂ - θ*
      return output_from(th, st.t[p] - d_bar_[j], st.s[p][j], st.c[p][j], level);
    };
    const auto stage_v = [&](int p, Lanes level) { return st.km[p][j] * stage_y(p, level); };
    const LaneInts on_lane = batch::load<LaneInts>(jump_lane_[j]) != 0;
    const LaneInts jumps = batch::select(on_lane, batch::load<LaneInts>(n_jumps_[j]), LaneInts{});
    int rounds = 0;
    for (int l = 0; l < W; ++l) rounds = std::max(rounds, static_cast<int>(jumps[l]));
    const LaneInts q = batch::load<LaneInts>(mid_jumps_[j]);  // the level v_mid holds
    const LaneInts q0 = q == 0;
    const Lanes before = batch::load<Lanes>(before_[j]),
                first = batch::load<Lanes>(jump_after_[j][0]);
    // The three first-round values at other levels than the stages': the channel evaluating the
    // shared output keeps them (jump_slots_), and a later channel whose lag is a whole number of
    // steps takes them L steps later, lane by lane where the lane's level is the same (the same
    // y of the same profile time); the others it evaluates.
    const Lanes other_level = batch::select(q0, first, before);
    Lanes y_other, y_prev1, y_cur0;
    const int lag = jump_lag_[j];
    if (lag > 0 && k >= lag) {
      const JumpSlot& from = jump_slots_[static_cast<std::size_t>((k - lag) & jump_slot_mask_)];
      const bool fresh = from.step == k - lag;
      const LaneInts has = fresh ? batch::load<LaneInts>(from.has) != 0 : LaneInts{};
      const LaneInts m_other = has & (batch::load<Lanes>(from.level[0]) == other_level),
                     m_prev1 = has & (batch::load<Lanes>(from.level[1]) == before),
                     m_cur0 = has & (batch::load<Lanes>(from.level[2]) == first);
      const auto take = [&](int p, Lanes level, LaneInts match, const Lanes& kept) {
        if (!batch::any(on_lane & ~match)) return kept;  // every lane of the step has it
        return batch::select(match, kept, stage_y(p, level));
      };
      y_other = take(1, other_level, m_other, from.y[0]);
      y_prev1 = take(2, before, m_prev1, from.y[1]);
      y_cur0 = take(0, first, m_cur0, from.y[2]);
    } else {
      y_other = stage_y(1, other_level);
      y_prev1 = stage_y(2, before);
      y_cur0 = stage_y(0, first);
    }
    if (jump_slots_on_ && j == shared_.first) {
      JumpSlot& to = jump_slots_[static_cast<std::size_t>(k & jump_slot_mask_)];
      to.step = k;
      batch::store(to.has, batch::select(on_lane, LaneInts{} + 1, LaneInts{}));
      batch::store(to.level[0], other_level);
      batch::store(to.level[1], before);
      batch::store(to.level[2], first);
      to.y[0] = y_other, to.y[1] = y_prev1, to.y[2] = y_cur0;
    }
    // At tm the stage holds one of ΔD = before, first (or a later one): the other one once.
    const Lanes other = st.km[1][j] * y_other;
    Lanes prev0 = v_start, prevm = batch::select(q0, v_mid, other), prev1 = st.km[2][j] * y_prev1;
    const Lanes base = simpson(Lanes{} + st.t[0], Lanes{} + st.t[2], prev0, prevm, prev1);
    Lanes tail = {};
    for (int r = 1; r <= rounds; ++r) {
      const Lanes level = batch::load<Lanes>(jump_after_[j][r - 1]);
      const LaneInts on = on_lane & (jumps >= static_cast<std::int64_t>(r));
      const LaneInts last = jumps == static_cast<std::int64_t>(r);
      const Lanes cur0 = r == 1 ? st.km[0][j] * y_cur0 : stage_v(0, level);
      Lanes curm;
      if (r == 1 && !batch::any(on & (q >= 2))) {
        curm = batch::select(q == 1, v_mid, other);
      } else {
        const Lanes fresh = stage_v(1, level);
        curm = batch::select(q == static_cast<std::int64_t>(r), v_mid,
                             r == 1 ? batch::select(q0, other, fresh) : fresh);
      }
      const Lanes cur1 =
          batch::any(on & !last) ? batch::select(last, v_end, stage_v(2, level)) : v_end;
      Lanes w0, wm, w1;
      jump_tail_weights((s1 - batch::load<Lanes>(jump_t_[j][r - 1])) / h, w0, wm, w1);
      tail = batch::select(
          on, tail + (w0 * (cur0 - prev0) + wm * (curm - prevm) + w1 * (cur1 - prev1)), tail);
      prev0 = cur0, prevm = curm, prev1 = cur1;
    }
    return base + h * tail;
  }

  // Channel j's part k_j M_j(t) y_j(t) of dθ̂/dt at per-lane times t inside step k, ΔD = dD, as
  // ContinuousLoop::channel_direct computes it for one case. The demodulation at t and the dither
  // at τ = t - D̄_j - ΔD are the shared phases at t1 (rhs left them there) rotated back by the
  // small angles ω_1 (t1 - t) and ω_1 (t1 - t + ΔD), |angle| <= 2π (dt + ρ)/ε <= kCutRotation
  // (Taylor to degree 9 and 10: the first omitted terms are below 3e-19); else full sines.
  ESV_LANES_INLINE Lanes channel_at(int j, Lanes t, Lanes dD, std::int64_t k, double t1) const {
    constexpr double kTwoPi = 6.283185307179586476925;
    const Lanes x = (t - origin_) * inv_dt_;
    const Lanes delay = d_bar_[j] + dD;
    double lo, hi, unused;  // every lane's x lies in [k, k + 1]
    bounds(static_cast<double>(k), d_bar_[j], lo, unused);
    bounds(static_cast<double>(k + 1), d_bar_[j], unused, hi);
    Lanes th[N], dm[N];
    read(x - delay * inv_dt_, lo, hi, th);  // θ̂ - θ*
    Lanes s1, c1;
    if (cut_rotation_) {
      const Lanes u = t1 - t, scale = Lanes{} - kTwoPi * inv_eps_;
      Lanes sp, cp;
      small_rotation(u * scale, sp, cp);
      const double s0 = phase_s_[N], c0 = phase_c_[N];
      esv::harmonics_sin<N>(s0 * cp + c0 * sp, c0 * cp - s0 * sp, dm);
      small_rotation((u + dD) * scale, sp, cp);
      s1 = phase_s_[j] * cp + phase_c_[j] * sp;
      c1 = phase_c_[j] * cp - phase_s_[j] * sp;
    } else {
      Lanes sw, cw;
      batch::sincos_turns(t * inv_eps_, sw, cw);
      esv::harmonics_sin<N>(sw, cw, dm);
      batch::sincos_turns((t - delay) * inv_eps_ + shift_turns_, s1, c1);
    }
    return k_M_[j] * dm[j] * output_of(th, s1, c1);
  }

  // sin, cos of a small angle φ (|φ| <= kCutRotation), Taylor to degree 9 and 10.
  ESV_LANES_INLINE static void small_rotation(Lanes phi, Lanes& s, Lanes& c) {
    const Lanes z = phi * phi;
    s = phi + phi * z * (-1.0 / 6 + z * (1.0 / 120 + z * (-1.0 / 5040 + z * (1.0 / 362880))));
    c = 1.0 +
        z * (-0.5 + z * (1.0 / 24 + z * (-1.0 / 720 + z * (1.0 / 40320 + z * (-1.0 / 3628800)))));
  }

  ESV_LANES_INLINE void emit(double t, double x, const Lanes* theta, StepBlock<N, W>& block,
                             bool want_y) {
    double *th, *err, *verr, *y;
    block.next(t, live_, first_case_, th, err, verr, y);
    Lanes e[N];
    for (int i = 0; i < N; ++i) {
      e[i] = theta[i] - theta_star_[i];
      std::memcpy(th + i * W, &theta[i], sizeof(Lanes));
      std::memcpy(err + i * W, &e[i], sizeof(Lanes));
    }
    if (verr)  // (null: U = I, the view's ϑ̃ is its θ̃)
      for (int i = 0; i < N; ++i) {
        Lanes s = Lanes{};
        for (int j = 0; j < N; ++j) s += U_lanes_[i][j] * e[j];  // (no broadcast per step)
        std::memcpy(verr + i * W, &s, sizeof(Lanes));
      }
    if (want_y) [[unlikely]] {
      Lanes dD;
      if (sine_like_) {
        Lanes s, c;
        batch::sincos_turns(nu_turns_ * t + phi_turns_, s, c);
        dD = level_ * s;
      } else {
        for (int l = 0; l < W; ++l) dD[l] = out_profile_[l](t);
      }
      const Lanes delay = output_delay_ + dD;
      double lo, hi;
      bounds(x, output_delay_, lo, hi);
      double s0, c0;
      esv::sincos_turns((t - output_delay_) * inv_eps_ + shift_turns_, s0, c0);
      const Lanes yl = output_at(t - output_delay_, s0, c0, dD, x - delay * inv_dt_, lo, hi);
      std::memcpy(y, &yl, sizeof(Lanes));
    }  // else y stays NaN (StepBlock)
  }

  // Shared by the lanes (one campaign).
  double dt_, inv_dt_, inv_eps_, origin_, horizon_;
  StepGrid grid_;  // t_k = D_M + k·dt (sim/step_grid.h), as the scalar loop
  double blowup2_, output_delay_;
  double shift_turns_ = 0.0, rho_max_ = 0.0;
  double half_step_s_ = 0.0, half_step_c_ = 1.0;          // sin, cos of ω_1 dt/2
  static constexpr int kPhaseVecs = (N + 1 + W - 1) / W;  // vectors holding the N + 1 phases
  alignas(64) double phase_s_[kPhaseVecs * W] = {};       // lags j < N; demodulation at [N]
  alignas(64) double phase_c_[kPhaseVecs * W] = {};
  double d_in_[N], d_bar_[N], k_M_[N], U_[N][N];
  // read_lag: d̄_j / dt; span_[p][j]: floor(lo) - floor(x), floor(hi) - floor(x) of bounds(x, d̄_j,
  // lo, hi) at x = h/2 for h of parity p (exact integers: x - floor(x) = p/2); extra_: their
  // difference; lag_frac_: x - d̄_j/dt - (floor(x) + span_[p][j][0]) = p/2 - d̄_j/dt -
  // span_[p][j][0].
  double lag_steps_[N];
  std::int64_t span_[2][N][2];
  int extra_[2][N];
  Lanes lag_frac_[2][N];
  std::size_t pad_ = 0;      // intervals repeated past the ring's end (push)
  double Ua_[N][N];          // U_[j][i] · a_j: U^T S with the amplitudes folded in
  Lanes lag_angle_;          // -ω_1 = -2π/ε, broadcast (lag_rotation)
  Lanes cos_8_;              // the φ^8 coefficient of lag_rotation's cos: 1/8!, or 0 (short_cos_)
  Lanes U_lanes_[N][N];      // U_, broadcast
  bool u_identity_;          // U is the identity (rhs: U^T v = v; sim/loop_spec.h)
  Lanes dither_poly_[N][N];  // P_i(c) = Σ_d dither_poly_[i][d] c^d (see output_from), broadcast
  int count_;
  std::int64_t first_case_;
  std::uint32_t live_ = 0;
  // Per lane.
  Lanes Q_star_, theta_star_[N], theta_hat0_[N], theta_err0_[N], H_[N][N], H_half_[N];
  bool sine_like_ = true, small_lag_ = true;
  bool cut_rotation_ = false;    // see channel_at
  bool short_cos_ = false;       // see lagged_dither
  bool has_jumps_ = false;       // some lane has a square, switching or pieces ΔD
  bool any_continuous_ = false;  // some lane has a sine or multisine ΔD
  bool all_multisine_ = true;
  bool piecewise_ = false;  // square/switching/pieces/constant/none lanes only: ΔD held
  bool multisine_ = false;  // multisine lanes only: ΔD term by term by rotation
  // Multisine term k of each lane (ρ A c_k, ν_k/2π, φ_k/2π; zero past the lane's terms), its
  // half-step rotation and, per channel, its current value and quadrature partner.
  static constexpr int kMaxTerms = static_cast<int>(DelayProfile::kMaxTerms);
  int ms_terms_ = 0;  // the most terms of a lane of the batch
  Lanes ms_coef_[kMaxTerms] = {}, ms_nu_[kMaxTerms] = {}, ms_phi_[kMaxTerms] = {};
  Lanes ms_ds_[kMaxTerms] = {}, ms_dc_[kMaxTerms] = {};
  Lanes ms_s_[N][kMaxTerms] = {}, ms_c_[N][kMaxTerms] = {};
  Lanes level_, nu_turns_, phi_turns_, rot_ds_, rot_dc_, rot_s_[N], rot_c_[N];
  DelayProfile profile_[N][W];  // non-sine kinds: one per channel and lane (switching cache)
  DelayProfile out_profile_[W];
  Ring ring_;
  SharedOutputs shared_;  // share_outputs; its ring is outputs_
  std::vector<OutputSlot> outputs_;
  // Jump steps of the channel that evaluates the shared output: the y values jump_integral took
  // at other levels than the stages' (0: the midpoint, 1: the end at ΔD before the jump, 2: the
  // start after it), per lane with the level, for the channels jump_lag_[j] steps later.
  struct JumpSlot {
    std::int64_t step = -1;
    alignas(64) std::int64_t has[W] = {};
    alignas(64) double level[3][W] = {};
    Lanes y[3] = {};
  };
  std::vector<JumpSlot> jump_slots_;
  std::int64_t jump_slot_mask_ = 0;
  bool jump_slots_on_ = false;
  int jump_lag_[N] = {};            // channel j's lag behind shared_.first in whole steps (0: none)
  CaseBreakpoints<N> breaks_[W];    // first-generation breakpoints per lane (find_breakpoints)
  std::int64_t next_split_k_ = -1;  // the next step some lane splits (-1: none left)
  std::uint32_t split_mask_ = 0;    // lanes split_lanes integrated in that step
  Lanes split_theta_[N];            // their θ̂ at its end
  // Held ΔD: square, switching, pieces, constant and none (see first_jumps, collect_cuts).
  bool held_lane_[W] = {};      // lane l's ΔD is held between jumps (not a sine or multisine)
  Lanes piece_value_[N] = {};   // piecewise batches: channel j's ΔD at the current stage
  Lanes piece_rot_[N][2] = {};  // lag_rotation(piece_value_[j]): its sin and cos
  alignas(64) double held_[N][W] = {};     // after the last jump taken
  alignas(64) double jump_at_[N][W] = {};  // the next jump not yet taken (profile time)
  double next_jump_[N];                    // min over live lanes of jump_at_[j]
  // The step collect_cuts took: per channel and lane, the held ΔD before it, its jumps and the
  // values after them; the stage values for rhs; the kept cuts.
  static constexpr int kMaxJumps = StepJumps<N>::kMax;
  alignas(64) double before_[N][W] = {};
  alignas(64) double jump_t_[N][kMaxJumps][W] = {}, jump_after_[N][kMaxJumps][W] = {};
  alignas(64) std::int64_t n_jumps_[N][W] = {};
  bool jump_overflow_[N][W] = {};
  // Lanes whose channel j takes the cuts in the step (a breakpoint of j there, or more jumps than
  // kept): split_lanes integrates them on their pieces, each lane on its own.
  alignas(64) std::int64_t complex_[N][W] = {};
  // Lanes whose channel-j jumps in the step take jump_integral; mid_jumps_: how many of them the
  // midpoint stage sees.
  alignas(64) std::int64_t jump_lane_[N][W] = {}, mid_jumps_[N][W] = {};
  alignas(64) double stage_value_[2][N][W];
  bool stage_moved_[N] = {};
  bool jumped_ = false;  // some lane of a piecewise batch jumped in the step
  alignas(64) double kept_[N][kMaxCuts][W] = {};  // the r-th kept cut of lane l's channel j
  alignas(64) std::int64_t n_kept_[N][W] = {};
};

}  // namespace esv::inline ESV_KERNEL_NAMESPACE
