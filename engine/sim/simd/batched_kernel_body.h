// The body of one batched-kernel implementation of lane width W: included once by each
// sim/simd/kernel_*.cpp, after that file's `#pragma GCC target` (so every vector operation here
// and in the loops is lowered for that target), and by no other translation unit. Each unit's
// instantiations live in its own inline namespace (sim/simd/kernel_target.h), so none is shared
// between two instruction sets, even of the same width.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <stdexcept>

#include "sim/batched_kernel.h"
#include "sim/simd/batched_continuous_loop.h"
#include "sim/simd/batched_sampled_loop.h"
#include "sim/simd/kernel_target.h"
#include "sim/simd/step_block.h"

namespace esv::simd::inline ESV_KERNEL_NAMESPACE {

// Sampled loop: Run(loop, results, block) calls run<Observe, true>; continuous: run<Observe>
// with want_y at run time (batched_continuous_loop.h).
template <class Loop, int N, int W, bool Observe, class Run>
void run_batches(const LoopSpec& loop, std::span<const Case> cases, SimResult* results,
                 BatchObserver* obs, Run run) {
  if constexpr (Observe) {
    StepBlock<N, W> block(*obs, u_is_identity(loop));
    for (std::size_t first = 0; first < cases.size(); first += W) {
      const std::size_t count = std::min<std::size_t>(W, cases.size() - first);
      Loop batch_loop(loop, cases.subspan(first, count), static_cast<std::int64_t>(first));
      run(batch_loop, results + first, &block);
      block.flush();  // a block never spans two batches
    }
  } else {
    for (std::size_t first = 0; first < cases.size(); first += W) {
      const std::size_t count = std::min<std::size_t>(W, cases.size() - first);
      Loop batch_loop(loop, cases.subspan(first, count), static_cast<std::int64_t>(first));
      run(batch_loop, results + first, nullptr);
    }
  }
}

template <int N, int W>
void run_n(const LoopSpec& loop, std::span<const Case> cases, SimResult* results,
           BatchObserver* obs) {
  const bool want_y = obs && obs->needs_output();
  if (loop.kind == LoopKind::SampledSquare) {
    using L = BatchedSampledLoop<N, W>;
    if (obs)
      run_batches<L, N, W, true>(
          loop, cases, results, obs,
          [](L& l, SimResult* r, StepBlock<N, W>* b) { l.template run<true, true>(r, b); });
    else
      run_batches<L, N, W, false>(
          loop, cases, results, obs,
          [](L& l, SimResult* r, StepBlock<N, W>* b) { l.template run<false, false>(r, b); });
  } else {
    using L = BatchedContinuousLoop<N, W>;
    if (!obs)
      run_batches<L, N, W, false>(
          loop, cases, results, obs,
          [](L& l, SimResult* r, StepBlock<N, W>* b) { l.template run<false>(r, b, false); });
    else
      run_batches<L, N, W, true>(
          loop, cases, results, obs,
          [want_y](L& l, SimResult* r, StepBlock<N, W>* b) { l.template run<true>(r, b, want_y); });
  }
}

template <int W>
void run_batched(const LoopSpec& loop, std::span<const Case> cases, SimResult* results,
                 BatchObserver* obs) {
  switch (loop.n) {
    case 1:
      return run_n<1, W>(loop, cases, results, obs);
    case 2:
      return run_n<2, W>(loop, cases, results, obs);
    case 3:
      return run_n<3, W>(loop, cases, results, obs);
    case 4:
      return run_n<4, W>(loop, cases, results, obs);
    default:
      throw std::logic_error("run_batched: n above kMaxBatchedDimension");
  }
}

}  // namespace esv::simd::inline ESV_KERNEL_NAMESPACE
