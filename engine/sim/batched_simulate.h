// simulate_batched(loop, cases, ...): simulate() for many cases of one campaign, batch::kLanes
// cases at a time in SIMD lanes (batched_continuous_loop.h, batched_sampled_loop.h). Same
// inputs, same physics, same step times as simulate(loop, cases[c]); the values agree with it to
// rounding (tests/test_sim_batched.cpp holds every lane to 1e-12 relative). simulate() stays
// the reference path.
//
// Instruction set: the kernels are compiled twice from one source, once for AVX-512 (a function
// built with target("avx512f,...") into which they are inlined) and once portable; Auto picks
// AVX-512 when the running CPU has it, so the default build stays portable.
// n above kMaxBatchedDimension falls back to the scalar simulate() per case.
#pragma once

#include <fmt/core.h>

#include <algorithm>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

#include "sim/batched_continuous_loop.h"
#include "sim/batched_lanes.h"
#include "sim/batched_sampled_loop.h"
#include "sim/batched_step_view.h"
#include "sim/simulate.h"

namespace esv {

inline constexpr int kMaxBatchedDimension = 4;

enum class BatchIsa { Auto, Portable, Avx512 };

inline bool cpu_has_avx512() {
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
}

inline BatchIsa resolve(BatchIsa isa) {
  if (isa == BatchIsa::Auto) return cpu_has_avx512() ? BatchIsa::Avx512 : BatchIsa::Portable;
  if (isa == BatchIsa::Avx512 && !cpu_has_avx512())
    throw std::runtime_error("simulate_batched: this CPU has no AVX-512 (avx512f, avx512dq)");
  return isa;
}

// The batched continuous kernel picks two code paths per batch, not per lane: the rotated sine
// ΔD only when every lane's profile is none, constant or sine (square and switching lanes hold
// their value between jumps instead), and the Taylor lag rotation only when every lane's
// 2π ρ_l / ε <= kBatchedSmallLag (batched_continuous_loop.h). The paths agree to rounding, not
// bitwise, so a case's bits depend on its batch mates unless every batch holds cases of one
// class: the class is the pair of paths the case takes in a batch of its own.
inline constexpr int kBatchedKernelClasses = 4;
inline int batched_kernel_class(const LoopSpec& loop, const Case& c) {
  if (loop.kind == LoopKind::SampledSquare) return 0;
  const bool sine_like = c.delay.kind == DelayProfileKind::None ||
                         c.delay.kind == DelayProfileKind::Constant ||
                         c.delay.kind == DelayProfileKind::Sine;
  const double rho = std::max(0.0, DelayProfile(c.delay, loop.rho, loop.dt, loop.file).bound());
  return (sine_like ? 1 : 0) + (batched_small_lag(rho, 1.0 / loop.epsilon) ? 2 : 0);
}

namespace detail {

template <class Loop, class... Obs>
[[gnu::always_inline]] inline void run_batches(const LoopSpec& loop, std::span<const Case> cases,
                                               SimResult* results, Obs&... obs) {
  for (std::size_t first = 0; first < cases.size(); first += batch::kLanes) {
    const std::size_t count = std::min<std::size_t>(batch::kLanes, cases.size() - first);
    Loop batch_loop(loop, cases.subspan(first, count), static_cast<std::int64_t>(first));
    batch_loop.run(results + first, obs...);
  }
}

template <class Loop, class... Obs>
__attribute__((target("avx512f,avx512dq,avx512vl,avx512bw,fma"))) void run_batches_avx512(
    const LoopSpec& loop, std::span<const Case> cases, SimResult* results, Obs&... obs) {
  run_batches<Loop>(loop, cases, results, obs...);
}

template <class Loop, class... Obs>
void run_batches_portable(const LoopSpec& loop, std::span<const Case> cases, SimResult* results,
                          Obs&... obs) {
  run_batches<Loop>(loop, cases, results, obs...);
}

template <int N, class... Obs>
void batched_n(const LoopSpec& loop, std::span<const Case> cases, BatchIsa isa, SimResult* results,
               Obs&... obs) {
  if (loop.kind == LoopKind::SampledSquare) {
    if (isa == BatchIsa::Avx512)
      run_batches_avx512<BatchedSampledLoop<N>>(loop, cases, results, obs...);
    else
      run_batches_portable<BatchedSampledLoop<N>>(loop, cases, results, obs...);
  } else {
    if (isa == BatchIsa::Avx512)
      run_batches_avx512<BatchedContinuousLoop<N>>(loop, cases, results, obs...);
    else
      run_batches_portable<BatchedContinuousLoop<N>>(loop, cases, results, obs...);
  }
}

// Batch observers (taking a BatchedStepView) for dimension N.
template <int N, class MakeObs>
std::vector<SimResult> dispatch_batched(const LoopSpec& loop, std::span<const Case> cases,
                                        BatchIsa isa, MakeObs&& make_obs) {
  std::vector<SimResult> results(cases.size());
  if constexpr (N > kMaxBatchedDimension) {
    throw std::logic_error("dispatch_batched: n above kMaxBatchedDimension");
  } else {
    if (loop.n != N) return dispatch_batched<N + 1>(loop, cases, isa, make_obs);
    make_obs.template operator()<N>(
        [&](auto&... obs) { batched_n<N>(loop, cases, isa, results.data(), obs...); });
  }
  return results;
}

inline void validate_all(const LoopSpec& loop, std::span<const Case> cases) {
  for (const Case& c : cases) validate(loop, c);
}

}  // namespace detail

// The bare kernel (no observers): the benchmark path. results[c] belongs to cases[c].
inline std::vector<SimResult> simulate_batched(const LoopSpec& loop, std::span<const Case> cases,
                                               BatchIsa isa = BatchIsa::Auto) {
  detail::validate_all(loop, cases);
  if (loop.n > kMaxBatchedDimension) {
    std::vector<SimResult> results;
    for (const Case& c : cases) results.push_back(simulate(loop, c));
    return results;
  }
  return detail::dispatch_batched<1>(loop, cases, resolve(isa), []<int N>(auto&& go) { go(); });
}

// Per-case observers: observers[c] is called with case c's StepView at every step, as
// simulate(loop, cases[c], observers[c]) calls it (Obs::needs_output is honoured). Bundle
// several checks of one case into one callable.
template <class Obs>
std::vector<SimResult> simulate_batched(const LoopSpec& loop, std::span<const Case> cases,
                                        std::span<Obs> observers, BatchIsa isa = BatchIsa::Auto) {
  if (observers.size() != cases.size())
    throw std::invalid_argument(
        fmt::format("simulate_batched: {} observers for {} cases", observers.size(), cases.size()));
  detail::validate_all(loop, cases);
  if (loop.n > kMaxBatchedDimension) {
    std::vector<SimResult> results;
    for (std::size_t c = 0; c < cases.size(); ++c)
      results.push_back(simulate(loop, cases[c], observers[c]));
    return results;
  }
  return detail::dispatch_batched<1>(loop, cases, resolve(isa), [&]<int N>(auto&& go) {
    PerCaseObservers<N, Obs> adapter{observers};
    go(adapter);
  });
}

// Batch observer: obs(const BatchedStepView&) at every step of every batch (n <= 4 only).
template <class BatchObs>
std::vector<SimResult> simulate_batched_view(const LoopSpec& loop, std::span<const Case> cases,
                                             BatchObs& obs, BatchIsa isa = BatchIsa::Auto) {
  detail::validate_all(loop, cases);
  if (loop.n > kMaxBatchedDimension)
    throw InputError(loop.file, "algorithm.gains",
                     fmt::format("batched view: n = {} exceeds {}", loop.n, kMaxBatchedDimension));
  return detail::dispatch_batched<1>(loop, cases, resolve(isa), [&]<int N>(auto&& go) { go(obs); });
}

}  // namespace esv
