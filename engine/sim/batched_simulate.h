// simulate_batched(loop, cases, ...): simulate() for many cases of one campaign, in SIMD lanes
// (one batched kernel implementation, sim/batched_kernel.h: W cases per batch, W the width of
// the instruction set's vectors). Same inputs, same physics, same step times as
// simulate(loop, cases[c]); the values agree with it to rounding (tests/test_sim_batched.cpp
// holds every lane of every implementation the CPU runs to 1e-12 relative). simulate() stays the
// reference path. n above kMaxBatchedDimension falls back to the scalar simulate() per case.
//
// kernel: the implementation to run; null = default_batched_kernel() (ESV_KERNEL when it names
// one, else the widest the CPU runs).
#pragma once

#include <fmt/core.h>

#include <span>
#include <stdexcept>
#include <vector>

#include "core/input_error.h"
#include "sim/batched_kernel.h"
#include "sim/batched_step_view.h"
#include "sim/simulate.h"

namespace esv {

// ESV_KERNEL when it names a batched implementation (std::invalid_argument when this CPU cannot
// run it), else widest_batched_kernel(). "scalar" and "auto" there leave the widest.
const BatchedKernel& default_batched_kernel();

// The batched continuous kernel picks its code paths per batch, not per lane: ΔD held between
// jumps when no lane has a sine or multisine profile (none and constant never jump; square,
// switching and pieces do), rotated per stage when every lane is none, constant or sine and some
// lane is a sine, rotated term by term when every lane is a multisine, per lane otherwise; and
// the Taylor lag rotation only when every lane's 2π ρ_l / ε <= kBatchedSmallLag
// (sim/simd/batched_continuous_loop.h). The paths agree to rounding, not bitwise, so a case's
// bits depend on its batch mates unless every batch holds cases of one class: the class is the
// pair of paths the case takes in a batch of its own (held constant, held with jumps, sine or
// multisine; small lag or not).
inline constexpr int kBatchedKernelClasses = 8;
int batched_kernel_class(const LoopSpec& loop, const Case& c);

// The bare kernel (no observers): the benchmark path. results[c] belongs to cases[c].
std::vector<SimResult> simulate_batched(const LoopSpec& loop, std::span<const Case> cases,
                                        const BatchedKernel* kernel = nullptr);

// Batch observer: obs.observe() with every step of every batch (n <= kMaxBatchedDimension only).
std::vector<SimResult> simulate_batched_view(const LoopSpec& loop, std::span<const Case> cases,
                                             BatchObserver& obs,
                                             const BatchedKernel* kernel = nullptr);

// Per-case observers: observers[c] is called with case c's StepView at every step, as
// simulate(loop, cases[c], observers[c]) calls it (Obs::needs_output is honoured). Bundle
// several checks of one case into one callable.
template <class Obs>
std::vector<SimResult> simulate_batched(const LoopSpec& loop, std::span<const Case> cases,
                                        std::span<Obs> observers,
                                        const BatchedKernel* kernel = nullptr) {
  if (observers.size() != cases.size())
    throw std::invalid_argument(
        fmt::format("simulate_batched: {} observers for {} cases", observers.size(), cases.size()));
  if (loop.n > kMaxBatchedDimension) {
    std::vector<SimResult> results;
    for (std::size_t c = 0; c < cases.size(); ++c)
      results.push_back(simulate(loop, cases[c], observers[c]));
    return results;
  }
  const auto go = [&]<int N>() {
    PerCaseObservers<N, Obs> adapter(observers);
    return simulate_batched_view(loop, cases, adapter, kernel);
  };
  switch (loop.n) {
    case 1:
      return go.template operator()<1>();
    case 2:
      return go.template operator()<2>();
    case 3:
      return go.template operator()<3>();
    default:
      return go.template operator()<4>();
  }
}

}  // namespace esv
