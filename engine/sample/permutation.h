// A random permutation of {0, ..., m-1} evaluated one element at a time: a balanced Feistel
// network on 2^(2h) >= m values, keyed by the counter RNG, with cycle walking back into [0, m).
// Latin-hypercube designs use it so that case i's stratum is computable alone, in O(1) expected
// time, from (seed, dimension, m) — no O(m) table per case, no state shared between threads.
#pragma once

#include <cstdint>

namespace esv {

class IndexPermutation {
 public:
  // m >= 1. `seed` and `stream` pick the permutation.
  IndexPermutation(std::uint64_t m, std::uint64_t seed, std::uint32_t stream);
  std::uint64_t operator()(std::uint64_t i) const;  // i in [0, m); throws std::out_of_range
  std::uint64_t size() const { return m_; }

 private:
  std::uint64_t feistel(std::uint64_t x) const;
  std::uint64_t m_, seed_;
  std::uint32_t stream_;
  int half_bits_;
};

}  // namespace esv
