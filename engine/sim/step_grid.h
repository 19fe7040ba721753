// The time grid of the continuous-time scheme (docs/theory.md §1a): t_k = D_M + k·dt, never
// accumulated, so the switch-on D_M (eq67) is node 0; the stages lie on the half-step grid
// t_m = D_M + (m/2)·dt. One copy for the scalar ContinuousLoop and every lane of
// BatchedContinuousLoop: the times the observers see are equal bit for bit on both paths.
#pragma once

#include <cmath>
#include <cstdint>

namespace esv {

// a·b rounded to a double before anything is added to it. A build with FMA (the AVX2 and AVX-512
// kernels, or any -march with FMA) may contract t0 + x·dt into one fused multiply-add, rounded
// once instead of twice: the asm barrier forbids that, so every translation unit, whatever its
// instruction set, computes the same grid times as a plain SSE2 build.
[[gnu::always_inline]] inline double rounded_product(double a, double b) {
  double p = a * b;
#if defined(__x86_64__) || defined(__i386__)
  asm("" : "+x"(p));  // the product is rounded before any sum
#elif defined(__aarch64__)
  asm("" : "+w"(p));
#else
  volatile double v = p;
  p = v;
#endif
  return p;
}
// t0 + x·dt, the product rounded first (rounded_product): the grid time of coordinate x.
[[gnu::always_inline]] inline double grid_time(double t0, double x, double dt) {
  return t0 + rounded_product(x, dt);
}

struct StepGrid {
  double origin;  // D_M: node 0
  double dt, inv_dt, horizon;

  // The time of grid coordinate x (x = k: node k; x = m/2: stage m).
  [[gnu::always_inline]] double time(double x) const { return grid_time(origin, x, dt); }
  // How many nodes t_k = D_M - k·dt >= 0, k = 1, 2, ..., lie before D_M (shown to observers with
  // θ̂ = θ̂0: nothing is integrated there).
  [[gnu::always_inline]] std::int64_t nodes_before() const {
    auto k0 = static_cast<std::int64_t>(std::floor(origin * inv_dt));
    while (k0 > 0 && time(-static_cast<double>(k0)) < 0) --k0;
    return k0;
  }
  // Steps from D_M to the horizon (negative: the horizon is before D_M); 1e-9 of a step of
  // slack so that a horizon on the grid up to rounding is reached.
  [[gnu::always_inline]] std::int64_t steps() const {
    return static_cast<std::int64_t>(std::floor(rounded_product(horizon - origin, inv_dt) + 1e-9));
  }
};

}  // namespace esv
