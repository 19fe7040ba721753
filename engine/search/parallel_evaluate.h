// Evaluates a chunk of candidates on `threads` OpenMP threads, results placed by index, so the
// chunk is the same for any thread count. An exception may not leave an OpenMP region
// (std::terminate): the first one is kept and rethrown after it, e.g. CaseAborted from a second
// SIGINT (control/interruption.h). Shared by the falsifier and the search beyond the assumptions.
#pragma once

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <exception>
#include <vector>

namespace esv {

// out[k] = evaluate(items[k]); `evaluate` must be pure in its item (thread-safe).
template <class Item, class Evaluate>
auto evaluate_in_parallel(const std::vector<Item>& items, int threads, const Evaluate& evaluate)
    -> std::vector<decltype(evaluate(items.front()))> {
  std::vector<decltype(evaluate(items.front()))> out(items.size());
  const auto count = static_cast<std::int64_t>(items.size());
  std::exception_ptr failure;
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::max(1, threads))
  for (std::int64_t k = 0; k < count; ++k) {
    try {
      out[static_cast<std::size_t>(k)] = evaluate(items[static_cast<std::size_t>(k)]);
    } catch (...) {
#pragma omp critical(esv_evaluate_in_parallel_failure)
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  return out;
}

}  // namespace esv
