// How `esv run` stops on SIGINT: the first signal stops handing out new cases and lets the
// in-flight ones finish; a second one aborts the in-flight cases too, at the next step their
// checks see (every step on the scalar path, every buffered block on the batched one). An
// aborted case is simply not written, so --resume redoes it.
#pragma once

#include <atomic>

namespace esv {

// Set by the runner's SIGINT handler on the second signal (lock-free: safe in a handler).
inline std::atomic<bool> g_abort_cases{false};
static_assert(std::atomic<bool>::is_always_lock_free);

// Thrown out of a simulation by its checks once g_abort_cases is set; the runner catches it.
struct CaseAborted {};

inline void throw_if_cases_aborted() {
  if (g_abort_cases.load(std::memory_order_relaxed)) [[unlikely]]
    throw CaseAborted{};
}

}  // namespace esv
