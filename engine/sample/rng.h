// Counter-based random numbers (Random123 Philox4x64-10). Every draw is a pure function of
// (campaign seed, case id, named stream, draw index): no generator state exists, so a case's
// numbers do not depend on the thread that runs it, the order of the cases or the split of the
// case range.
//
// Key   = (seed, stream id);  counter = (case id, draw block, domain, 0).
// One Philox call gives four 64-bit words; uniform(k) uses word k % 4 of block k / 4, and
// normal(k) uses a separate domain so that uniforms and normals of one stream never share bits.
#pragma once

#include <array>
#include <cstdint>

namespace esv {

// Named streams. A new quantity gets a new id; existing ids never change meaning, since that
// would change every campaign's cases. Ids >= 1000 are offsets (a stream per scalar dimension).
enum class Stream : std::uint32_t {
  HaarEigenvectors = 1,     // Gaussian matrix for the random orthogonal eigenvectors of ΔH
  ProfileSeed = 2,          // seed of a switching ΔD(t) profile
  Audit = 3,                // whether a case is rerun at half the step
  Bootstrap = 4,            // resampling in summary statistics
  ScalarDraw = 1000,        // + dimension: one uniform per scalar draw of a case
  LatinPermutation = 2000,  // + dimension: the Latin-hypercube permutation of that dimension
};

inline std::uint32_t stream_id(Stream s, std::uint32_t offset = 0) {
  return static_cast<std::uint32_t>(s) + offset;
}

class CounterRng {
 public:
  CounterRng(std::uint64_t seed, std::int64_t case_id, std::uint32_t stream)
      : seed_(seed), case_id_(static_cast<std::uint64_t>(case_id)), stream_(stream) {}
  CounterRng(std::uint64_t seed, std::int64_t case_id, Stream stream, std::uint32_t offset = 0)
      : CounterRng(seed, case_id, stream_id(stream, offset)) {}

  // Four raw 64-bit words of block `block` (domain 0 = bits/uniforms, 1 = normals).
  std::array<std::uint64_t, 4> block(std::uint64_t block, std::uint64_t domain = 0) const;
  // 64 random bits, draw k.
  std::uint64_t bits(std::uint64_t k) const;
  // Uniform double in [0, 1) with 53 random bits: (bits >> 11) * 2^-53.
  double uniform(std::uint64_t k) const;
  // Standard normal, Box–Muller on one Philox block: normal(2m) and normal(2m+1) are the cos and
  // sin branches of the same pair (u1 in (0, 1], u2 in [0, 1)).
  double normal(std::uint64_t k) const;

 private:
  std::uint64_t seed_, case_id_;
  std::uint32_t stream_;
};

// 53-bit mapping used by CounterRng::uniform: [0, 1), never 1.
inline double to_unit_interval(std::uint64_t x) { return static_cast<double>(x >> 11) * 0x1.0p-53; }

}  // namespace esv
