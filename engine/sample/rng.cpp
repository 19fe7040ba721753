#include "sample/rng.h"

#include <Random123/philox.h>

#include <cmath>
#include <numbers>

namespace esv {

std::array<std::uint64_t, 4> CounterRng::block(std::uint64_t block, std::uint64_t domain) const {
  r123::Philox4x64 philox;
  const r123::Philox4x64::ctr_type counter = {{case_id_, block, domain, 0}};
  const r123::Philox4x64::key_type key = {{seed_, stream_}};
  const auto out = philox(counter, key);
  return {out.v[0], out.v[1], out.v[2], out.v[3]};
}

std::uint64_t CounterRng::bits(std::uint64_t k) const { return block(k / 4, 0)[k % 4]; }

double CounterRng::uniform(std::uint64_t k) const { return to_unit_interval(bits(k)); }

double CounterRng::normal(std::uint64_t k) const {
  const auto w = block(k / 2, 1);
  const double u1 = (static_cast<double>(w[0] >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]: log finite
  const double u2 = to_unit_interval(w[1]);
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * std::numbers::pi * u2;
  return (k % 2 == 0) ? r * std::cos(angle) : r * std::sin(angle);
}

}  // namespace esv
