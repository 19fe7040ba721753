// The batched kernels behind a small non-template interface: one implementation per instruction
// set, each compiled once in its own translation unit (sim/simd/kernel_*.cpp, the only files that
// include the kernel bodies), chosen at run time from what the CPU supports (as simdjson picks
// among haswell/westmere/fallback). Every implementation runs the same source: the width-generic
// BatchedContinuousLoop<N, W> and BatchedSampledLoop<N, W> with W the target's native vector of
// doubles (AVX-512: 8, AVX2 + FMA: 4, SSE2 or NEON: 2), and generic8, a check: W = 8 built for
// the baseline (sim/simd/kernel_generic8.cpp).
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "core/case.h"
#include "sim/batched_step_view.h"
#include "sim/loop_spec.h"
#include "sim/step_view.h"

namespace esv {

inline constexpr int kMaxBatchedDimension = 4;

struct BatchedKernel {
  const char* name;     // "avx512", "avx2", "sse2", "neon", "generic8": what --kernel and
                        // ESV_KERNEL take
  const char* isa;      // the instruction set it is built for, in words
  int lanes;            // cases per batch (the native vector of doubles)
  bool (*supported)();  // whether the running CPU executes it
  // Every case of `cases` (validated against loop; loop.n <= kMaxBatchedDimension), `lanes` at a
  // time; results[c] belongs to cases[c]. obs (may be null) sees every step of every batch.
  void (*run)(const LoopSpec& loop, std::span<const Case> cases, SimResult* results,
              BatchObserver* obs);
  // Built to check another implementation's logic, not for speed (generic8: AVX-512's 8 lanes in
  // baseline code): auto and "batched" never pick it, and the benchmarks leave it out.
  bool checks_only = false;
};

// The implementations built into this executable, widest first, then the checks-only ones
// (whether or not the CPU runs them), and the one of a name (null if none).
std::span<const BatchedKernel* const> batched_kernels();
const BatchedKernel* find_batched_kernel(std::string_view name);
// The widest implementation the CPU runs, checks-only ones aside (every build has a baseline one).
const BatchedKernel& widest_batched_kernel();

// The simulation kernel of a run: the scalar loops (simulate.h) or one batched implementation.
struct KernelChoice {
  const BatchedKernel* batched = nullptr;  // null: scalar
  std::string name() const { return batched ? batched->name : "scalar"; }
};
// What `--kernel REQUEST` (or, for "auto", the environment variable ESV_KERNEL when set) names:
// "auto" (the fastest path measured for the CPU: the AVX-512 or AVX2 lanes where the CPU has
// them, else scalar), "scalar", "batched" (the widest lanes the CPU runs) or an implementation's
// name. Throws std::invalid_argument (one line: the reason) for an unknown name or an
// implementation this CPU cannot run.
KernelChoice choose_kernel(std::string_view request);
// One line per implementation: name, lanes, instruction set, whether this CPU runs it, and
// which one auto picks.
std::string describe_kernels();

// Largest |ω_1 ΔD| of the Taylor lag rotation (lagged_dither); the kernel takes it for a batch
// whose every lane has 2π ρ_l / ε within it (same expression: batched_kernel_class relies on it).
inline constexpr double kBatchedSmallLag = 0.1;
inline bool batched_small_lag(double rho, double inv_eps) {
  constexpr double kTwoPi = 6.283185307179586476925;
  return kTwoPi * rho * inv_eps <= kBatchedSmallLag;
}

}  // namespace esv
