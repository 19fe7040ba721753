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

// ΔD profiles with jumps (square, switching): the scalar loop cuts its steps at every jump (else
// Simpson across it is first order); the lanes do not, so such cases take the scalar path. They
// gain little from lanes anyway: their profile is evaluated per lane by the scalar DelayProfile.
inline bool needs_scalar_path(const LoopSpec& loop, const Case& c) {
  return loop.kind == LoopKind::ContinuousSine &&
         (c.delay.kind == DelayProfileKind::Square || c.delay.kind == DelayProfileKind::Switching);
}

// Forwards to an observer held elsewhere, so that a subset of cases can be batched.
template <class Obs>
struct ObserverRef {
  static constexpr bool needs_output = esv::needs_output<Obs>();
  Obs* target;
  void operator()(const StepView& v) { (*target)(v); }
};

// Runs the cases that need the scalar path one by one and the rest through `batched`
// (callable(span<const Case>, span<ObserverRef<Obs>>) -> results); results in input order.
template <class Obs, class Batched>
std::vector<SimResult> split_by_path(const LoopSpec& loop, std::span<const Case> cases,
                                     std::span<Obs> observers, Batched&& batched) {
  std::vector<SimResult> results(cases.size());
  std::vector<Case> lane_cases;
  std::vector<ObserverRef<Obs>> lane_obs;
  std::vector<std::size_t> lane_index;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    if (needs_scalar_path(loop, cases[c])) {
      results[c] = simulate(loop, cases[c], observers[c]);
    } else {
      lane_cases.push_back(cases[c]);
      lane_obs.push_back({&observers[c]});
      lane_index.push_back(c);
    }
  }
  if (!lane_cases.empty()) {
    const auto got = batched(std::span<const Case>(lane_cases),
                             std::span<ObserverRef<Obs>>(lane_obs));
    for (std::size_t k = 0; k < got.size(); ++k) results[lane_index[k]] = got[k];
  }
  return results;
}

struct NoObserver {
  void operator()(const StepView&) {}
};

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
  bool any_scalar = false;
  for (const Case& c : cases) any_scalar = any_scalar || detail::needs_scalar_path(loop, c);
  if (!any_scalar)
    return detail::dispatch_batched<1>(loop, cases, resolve(isa), []<int N>(auto&& go) { go(); });
  std::vector<detail::NoObserver> none(cases.size());
  return detail::split_by_path(
      loop, cases, std::span<detail::NoObserver>(none), [&](auto sub_cases, auto) {
        return detail::dispatch_batched<1>(loop, sub_cases, resolve(isa),
                                           []<int N>(auto&& go) { go(); });
      });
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
  return detail::split_by_path(
      loop, cases, observers, [&](auto sub_cases, auto sub_observers) {
        using Ref = typename decltype(sub_observers)::value_type;
        return detail::dispatch_batched<1>(loop, sub_cases, resolve(isa), [&]<int N>(auto&& go) {
          PerCaseObservers<N, Ref> adapter{sub_observers};
          go(adapter);
        });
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
  for (const Case& c : cases)
    if (detail::needs_scalar_path(loop, c))
      throw std::invalid_argument("batched view: square/switching ΔD needs the scalar path");
  return detail::dispatch_batched<1>(loop, cases, resolve(isa), [&]<int N>(auto&& go) { go(obs); });
}

}  // namespace esv
