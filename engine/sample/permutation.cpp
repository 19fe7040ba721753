#include "sample/permutation.h"

#include <stdexcept>

#include "sample/rng.h"

namespace esv {

namespace {
constexpr int kRounds = 6;  // Luby–Rackoff needs >= 4 for a pseudo-random permutation
}

IndexPermutation::IndexPermutation(std::uint64_t m, std::uint64_t seed, std::uint32_t stream)
    : m_(m), seed_(seed), stream_(stream), half_bits_(1) {
  if (m == 0) throw std::invalid_argument("IndexPermutation: empty domain");
  while (half_bits_ < 32 && (1ULL << (2 * half_bits_)) < m) ++half_bits_;
}

std::uint64_t IndexPermutation::feistel(std::uint64_t x) const {
  const std::uint64_t mask = (1ULL << half_bits_) - 1;
  std::uint64_t left = x >> half_bits_, right = x & mask;
  for (int round = 0; round < kRounds; ++round) {
    // Round function: Philox of (round, right) under this permutation's key; case id slot = round.
    const std::uint64_t f = CounterRng(seed_, round, stream_).bits(right) & mask;
    const std::uint64_t next = left ^ f;
    left = right;
    right = next;
  }
  return (left << half_bits_) | right;
}

std::uint64_t IndexPermutation::operator()(std::uint64_t i) const {
  if (i >= m_) throw std::out_of_range("IndexPermutation: index outside the domain");
  // Cycle walking: the Feistel map is a bijection of [0, 4^h); following it until the value falls
  // in [0, m) restricts it to a bijection of [0, m). 4^h < 4m, so fewer than 4 steps on average.
  std::uint64_t x = feistel(i);
  while (x >= m_) x = feistel(x);
  return x;
}

}  // namespace esv
