// Dither and demodulation waveforms (docs/theory.md §1a eq55, §1b eq93), evaluated in "turns"
// (u = t/period) so that range reduction is exact and cheap: the simulator calls these several
// times per step, and libm's sin/cos would dominate its cost.
#pragma once

#include <cmath>
#include <cstdint>

namespace esv {

// The reduction and polynomial of sincos_turns for T = double or a SIMD vector of doubles
// (batch::Lanes, sim/batched_lanes.h, which adds its own branch-free quadrant selection): one
// definition of the fdlibm coefficients, so the lane and scalar paths compute the same values.
// sx, cx: sin and cos of x = 2π (r - q/4), |x| <= π/4, r = u - round(u); qd: the quadrant q
// (as a double, in [-2, 2]). Always inlined: a vector value must not cross a call between code
// built for different instruction sets.
template <class T>
[[gnu::always_inline]] inline void sincos_turns_kernel(T u, T& sx, T& cx, T& qd) {
  constexpr double kMagic = 6755399441055744.0;  // 1.5 * 2^52
  const T whole = (u + kMagic) - kMagic;         // round(u)
  const T r = u - whole;                         // [-1/2, 1/2], exact
  qd = (4.0 * r + kMagic) - kMagic;
  const T x = (r - 0.25 * qd) * 6.283185307179586476925;  // |x| <= π/4
  const T z = x * x;
  // fdlibm __kernel_sin / __kernel_cos coefficients.
  const T ps = -1.66666666666666324348e-01 +
               z * (8.33333333332248946124e-03 +
                    z * (-1.98412698298579493134e-04 +
                         z * (2.75573137070700676789e-06 +
                              z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10))));
  const T pc = 4.16666666666666019037e-02 +
               z * (-1.38888888888741095749e-03 +
                    z * (2.48015872894767294178e-05 +
                         z * (-2.75573143513906633035e-07 +
                              z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11))));
  sx = x + x * z * ps;
  cx = 1.0 - 0.5 * z + z * z * pc;
}

// sin(2π u) and cos(2π u). Exact reduction to |r| <= 1/8 turn (r = u - round(u) and
// r - q/4 are exact in floating point), then the fdlibm kernels on [-π/4, π/4], which are
// accurate to about one ulp; the absolute error is below 2e-16 for |u| < 2^51.
// Rounding uses u + 1.5·2^52 - 1.5·2^52 (exact IEEE arithmetic, |u| < 2^51; never build this
// with -ffast-math, which would fold it away).
inline void sincos_turns(double u, double& s, double& c) {
  double sx, cx, qd;
  sincos_turns_kernel(u, sx, cx, qd);
  // Quadrant q: (s, c) = (sx, cx), (cx, -sx), (-sx, -cx), (-cx, sx). Selected without a branch
  // (the quadrant is effectively random from call to call; a mispredicted branch costs more than
  // the polynomial).
  static constexpr double kSign[4] = {1.0, 1.0, -1.0, -1.0};
  const int q = static_cast<int>(qd) & 3;
  const double v[2] = {sx, cx};
  s = kSign[q] * v[q & 1];
  c = kSign[(q + 1) & 3] * v[(q + 1) & 1];
}

// sin x and cos x for |x| <= 0.1 (Taylor to x^11 / x^12: truncation below 1e-20).
inline void sincos_small(double x, double& s, double& c) {
  const double z = x * x;
  s = x * (1.0 - z * (1.0 / 6) *
                     (1.0 - z * (1.0 / 20) *
                                (1.0 - z * (1.0 / 42) *
                                           (1.0 - z * (1.0 / 72) * (1.0 - z * (1.0 / 110))))));
  c = 1.0 -
      z * 0.5 *
          (1.0 - z * (1.0 / 12) *
                     (1.0 - z * (1.0 / 30) * (1.0 - z * (1.0 / 56) * (1.0 - z * (1.0 / 90)))));
}

inline double sin_turns(double u) {
  double s, c;
  sincos_turns(u, s, c);
  return s;
}

// sin(i·x) for i = 1..n from s = sin x, c = cos x (angle addition; ω_i = i ω_1 for every
// dither of Section 3, eq34a). out[0] = sin x.
// T: double, or batch::Lanes (one lane per case; always inlined, see sincos_turns_kernel).
template <int N, class T>
[[gnu::always_inline]] inline void harmonics_sin(T s, T c, T* out) {
  T sk = s, ck = c;
  out[0] = s;
  for (int i = 1; i < N; ++i) {
    const T sn = sk * c + ck * s;
    const T cn = ck * c - sk * s;
    sk = sn;
    ck = cn;
    out[i] = sk;
  }
}

// The same for a dimension n known only at run time (the scalar loops' dynamic variant).
template <class T>
[[gnu::always_inline]] inline void harmonics_sin(T s, T c, T* out, int n) {
  T sk = s, ck = c;
  out[0] = s;
  for (int i = 1; i < n; ++i) {
    const T sn = sk * c + ck * s;
    const T cn = ck * c - sk * s;
    sk = sn;
    ck = cn;
    out[i] = sk;
  }
}

// (sin, cos)(2π u_m), u_m = u0 + m·du, along a uniform grid: consecutive m cost one complex
// multiply; every 64th index, and any jump, is evaluated directly, so the rounding drift of the
// recurrence stays below ~64 ulp.
class Rotor {
 public:
  void start(double u0, double du) {
    u0_ = u0;
    du_ = du;
    sincos_turns(du, ds_, dc_);
    m_ = -2;
  }
  void at(std::int64_t m, double& s, double& c) {
    if (m == m_ + 1 && (m & 63) != 0) {
      const double sn = s_ * dc_ + c_ * ds_;
      c_ = c_ * dc_ - s_ * ds_;
      s_ = sn;
    } else {
      sincos_turns(u0_ + static_cast<double>(m) * du_, s_, c_);
    }
    m_ = m;
    s = s_;
    c = c_;
  }

 private:
  double u0_ = 0, du_ = 0, ds_ = 0, dc_ = 1, s_ = 0, c_ = 1;
  std::int64_t m_ = -2;
};

// std::floor without the libm call that the portable (SSE2) build makes of it: the delay profiles
// take it at every jump. Exact: below 2^52 in magnitude the truncation is exact; beyond that (and
// NaN) std::floor itself. (-0.0 gives +0.0: no caller tells them apart.)
inline double floor_exact(double x) {
  if (!(std::abs(x) < 0x1p52)) return std::floor(x);
  const double r = static_cast<double>(static_cast<std::int64_t>(x));
  return r > x ? r - 1.0 : r;
}

// Square wave of period 1 (docs/theory.md §1b): +1 on [p, p+1/2), -1 on [p+1/2, p+1).
inline double square_wave(double u) { return (u - floor_exact(u)) < 0.5 ? 1.0 : -1.0; }

// sq(l_i s_p / ε) at the sample instants s_p = p ε / 2^n, l_i = 2^(i-1) (eq93): exact in
// integers, sq(p / 2^(n-i+1)) = +1 iff bit (n-i) of p is 0. i is 1-based.
inline double square_at_sample(std::int64_t p, int i, int n) {
  return ((p >> (n - i)) & 1) ? -1.0 : 1.0;
}

}  // namespace esv
