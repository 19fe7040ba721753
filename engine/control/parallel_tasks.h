// The one parallel loop of `run` and `map`, and their progress line. Tasks are handed out one at
// a time (dynamic schedule) to `threads` OpenMP threads. No task starts after a first SIGINT or
// after a task failed; a task that a second SIGINT aborted (CaseAborted) is dropped, so --resume
// redoes it; the first failure is rethrown once every thread is done (an exception may not leave
// an OpenMP region).
#pragma once

#include <omp.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <mutex>
#include <string>

#include "control/interruption.h"
#include "control/sigint_guard.h"

namespace esv {

// task(k) for k in [0, count), under a SigintGuard the caller holds.
template <class Task>
void run_tasks_in_parallel(std::int64_t count, int threads, const Task& task) {
  std::mutex failure_lock;
  std::exception_ptr failure;
  std::atomic<bool> stop{false};
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t k = 0; k < count; ++k) {
    if (stop.load() || SigintGuard::interrupted()) continue;
    try {
      task(k);
    } catch (const CaseAborted&) {
      // A second SIGINT: the task's results are not written.
    } catch (...) {
      const std::lock_guard lock(failure_lock);
      if (!failure) failure = std::current_exception();
      stop.store(true);
    }
  }
  if (failure) std::rethrow_exception(failure);
}

// "\r<text>" on stderr at most every 500 ms (and for the last item), when shown (a terminal);
// a newline once the work is done. Called under the writer's lock.
class ProgressLine {
 public:
  explicit ProgressLine(bool shown) : shown_(shown) {}
  ~ProgressLine() { finish(); }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  bool shown() const { return shown_; }
  // Whether a line is due now (then its clock restarts).
  bool due(bool last);
  void print(const std::string& text);
  // The newline after the last line (once; also on the way out of a failure).
  void finish();

 private:
  bool shown_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace esv
