#include <Random123/philox.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <set>
#include <vector>

#include "sample/rng.h"

using esv::CounterRng;
using esv::Stream;

TEST_CASE("Philox4x64-10 matches the Random123 known-answer vector", "[mc][rng]") {
  // kat_vectors: philox4x64 10, counter 0, key 0.
  r123::Philox4x64 philox;
  const r123::Philox4x64::ctr_type c = {{0, 0, 0, 0}};
  const r123::Philox4x64::key_type k = {{0, 0}};
  const auto r = philox(c, k);
  CHECK(r.v[0] == 0x16554d9eca36314cULL);
  CHECK(r.v[1] == 0xdb20fe9d672d0fdcULL);
  CHECK(r.v[2] == 0xd7e772cee186176bULL);
  CHECK(r.v[3] == 0x7e68b68aec7ba23bULL);
}

TEST_CASE("counter rng: a draw depends only on (seed, case, stream, index)", "[mc][rng]") {
  const CounterRng a(7, 12, Stream::ScalarDraw, 3);
  // Evaluated in any order, from fresh objects: the same values.
  std::vector<double> forward, backward(100);
  for (int k = 0; k < 100; ++k) forward.push_back(a.uniform(k));
  for (int k = 99; k >= 0; --k) backward[k] = CounterRng(7, 12, Stream::ScalarDraw, 3).uniform(k);
  CHECK(forward == backward);
  // Changing any one coordinate changes the draw.
  CHECK(CounterRng(8, 12, Stream::ScalarDraw, 3).uniform(0) != a.uniform(0));
  CHECK(CounterRng(7, 13, Stream::ScalarDraw, 3).uniform(0) != a.uniform(0));
  CHECK(CounterRng(7, 12, Stream::ScalarDraw, 4).uniform(0) != a.uniform(0));
  CHECK(a.uniform(1) != a.uniform(0));
  // Negative ids (nominal case, bootstrap) are valid and distinct.
  CHECK(CounterRng(7, -1, Stream::Bootstrap).uniform(0) !=
        CounterRng(7, 1, Stream::Bootstrap).uniform(0));
}

TEST_CASE("counter rng: uniforms lie in [0,1) with 53 bits and the right moments", "[mc][rng]") {
  CHECK(esv::to_unit_interval(~0ULL) < 1.0);
  CHECK(esv::to_unit_interval(~0ULL) == 1.0 - 0x1.0p-53);
  CHECK(esv::to_unit_interval(0) == 0.0);
  const CounterRng r(1, 0, Stream::ScalarDraw);
  const int N = 200000;
  double sum = 0, sum2 = 0;
  std::set<double> distinct;
  for (int k = 0; k < N; ++k) {
    const double u = r.uniform(k);
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    sum += u;
    sum2 += u * u;
    if (k < 1000) distinct.insert(u);
  }
  CHECK(distinct.size() == 1000);
  const double mean = sum / N, var = sum2 / N - mean * mean;
  // 5 standard errors: sd(mean) = sqrt(1/12/N) ≈ 6.5e-4.
  CHECK(std::abs(mean - 0.5) < 5 * std::sqrt(1.0 / 12 / N));
  CHECK(std::abs(var - 1.0 / 12) < 5 * std::sqrt(1.0 / 180 / N));  // Var((U-1/2)^2) = 1/180
}

TEST_CASE("counter rng: Box-Muller normals have mean 0, variance 1, light tails", "[mc][rng]") {
  const CounterRng r(3, 5, Stream::HaarEigenvectors);
  const int N = 200000;
  double sum = 0, sum2 = 0, sum4 = 0;
  int beyond3 = 0;
  for (int k = 0; k < N; ++k) {
    const double z = r.normal(k);
    REQUIRE(std::isfinite(z));
    sum += z;
    sum2 += z * z;
    sum4 += z * z * z * z;
    if (std::abs(z) > 3) ++beyond3;
  }
  CHECK(std::abs(sum / N) < 5 / std::sqrt(N));
  CHECK(std::abs(sum2 / N - 1) < 5 * std::sqrt(2.0 / N));
  CHECK(std::abs(sum4 / N - 3) < 5 * std::sqrt(96.0 / N));
  // P(|Z| > 3) = 0.0026998.
  CHECK(std::abs(beyond3 / double(N) - 0.0026998) < 5 * std::sqrt(0.0027 / N));
  // Pair members are the cos/sin branches of one radius: z0^2 + z1^2 = -2 ln u1 differs per pair.
  CHECK(r.normal(0) != r.normal(1));
}
