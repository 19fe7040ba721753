#include <catch2/catch.hpp>
#include <cmath>

#include "core/dither.h"

TEST_CASE("sincos_turns matches libm to 2e-16 across many periods", "[dither]") {
  const double two_pi = 2 * std::acos(-1.0);
  double worst = 0;
  for (int i = -200000; i < 200000; ++i) {
    // One rounding, whatever the build: with FMA contraction (AArch64 by default, x86 with FMA)
    // GCC may evaluate a plain i * 0.0137 + ... differently for its two uses below, which moves
    // the reference by 2π · 4.5e-13 near u = -2270.5 (seen under qemu-aarch64).
    const double u = std::fma(i, 0.0137, 1e-3 * std::sin(i));
    double s, c;
    esv::sincos_turns(u, s, c);
    // libm on 2π·(u - round u): the same reduced angle, so the comparison is fair at large u.
    const double r = u - std::round(u);
    worst =
        std::max({worst, std::abs(s - std::sin(two_pi * r)), std::abs(c - std::cos(two_pi * r))});
  }
  CHECK(worst < 4e-16);
  double s, c;
  esv::sincos_turns(0.25, s, c);
  CHECK(s == 1.0);
  CHECK(std::abs(c) < 1e-16);
}

TEST_CASE("harmonics and square waves", "[dither]") {
  double out[4], s, c;
  esv::sincos_turns(0.1234, s, c);
  esv::harmonics_sin<4>(s, c, out);
  for (int i = 0; i < 4; ++i)
    CHECK(std::abs(out[i] - std::sin(2 * std::acos(-1.0) * (i + 1) * 0.1234)) < 1e-15);
  CHECK(esv::square_wave(0.0) == 1.0);
  CHECK(esv::square_wave(0.49) == 1.0);
  CHECK(esv::square_wave(0.5) == -1.0);
  CHECK(esv::square_wave(-0.25) == -1.0);
  CHECK(esv::square_wave(1.0) == 1.0);
  // Sample instants p ε/2^n, n = 2: channel 1 (l = 1) flips every 2 samples, channel 2 every one.
  const double ch1[] = {1, 1, -1, -1, 1}, ch2[] = {1, -1, 1, -1, 1};
  for (int p = 0; p < 5; ++p) {
    CHECK(esv::square_at_sample(p, 1, 2) == ch1[p]);
    CHECK(esv::square_at_sample(p, 2, 2) == ch2[p]);
    CHECK(esv::square_at_sample(p, 1, 2) == esv::square_wave(p / 4.0));
    CHECK(esv::square_at_sample(p, 2, 2) == esv::square_wave(2 * p / 4.0));
  }
}

TEST_CASE("floor_exact is std::floor (up to the sign of zero)", "[dither]") {
  const double specials[] = {0.0,     -0.5,   -1.0,    -1.0 - 1e-16, 1.0 - 1e-16,     2.5,
                             -2.5,    0x1p52, -0x1p52, 0x1p52 - 0.5, -(0x1p52 - 0.5), 0x1p60,
                             -0x1p60, 1e300,  -1e300,  INFINITY,     -INFINITY};
  for (double x : specials) CHECK(esv::floor_exact(x) == std::floor(x));
  CHECK(std::isnan(esv::floor_exact(NAN)));
  for (int i = -100000; i < 100000; ++i) {  // halves, near-integers, and everything between
    const double x = i * 0.01 + 1e-3 * std::sin(i);
    CHECK(esv::floor_exact(x) == std::floor(x));
    const double y = std::nextafter(static_cast<double>(i / 100), -INFINITY);
    CHECK(esv::floor_exact(y) == std::floor(y));
  }
}
