#include <catch2/catch.hpp>
#include <stdexcept>

#include "sim/history_buffer.h"

TEST_CASE("history buffer: Hermite is exact on cubics, never reads outside its window", "[sim]") {
  const double dt = 0.1, init[1] = {7.0};
  esv::HistoryBuffer<1> h(8, dt, init);
  REQUIRE(h.capacity() == 8);
  auto f = [](double t) { return 1 + t - 2 * t * t + 0.5 * t * t * t; };
  auto df = [](double t) { return 1 - 4 * t + 1.5 * t * t; };
  for (int k = 0; k <= 20; ++k) {
    const double v[1] = {f(k * dt)}, d[1] = {df(k * dt)};
    h.push(v, d);
  }
  double out[1];
  h.at(-0.5, out);
  CHECK(out[0] == 7.0);  // initial function before the origin
  for (double x = 13.0; x <= 20.0; x += 0.37) {
    h.at(x, out);
    CHECK(out[0] == Approx(f(x * dt)).epsilon(1e-13));
  }
  h.at(20.0, out);
  CHECK(out[0] == Approx(f(2.0)).epsilon(1e-15));
  CHECK_THROWS_AS(h.at(12.9, out), std::logic_error);   // before the window (nodes 13..20)
  CHECK_THROWS_AS(h.at(20.01, out), std::logic_error);  // not computed yet
  CHECK_NOTHROW(h.at(13.0, out));
}
