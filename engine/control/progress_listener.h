// A process-wide listener of long work's progress (cases or points done of a total), for an
// embedder such as the Python module; the terminal's progress line is separate. Unset (the
// command-line tool), each report is one test of an empty std::function.
#pragma once

#include <cstdint>
#include <functional>

namespace esv {

using ProgressListener = std::function<void(std::int64_t done, std::int64_t total)>;

// Replaces the listener (an empty one removes it); not to be called while work runs.
void set_progress_listener(ProgressListener listener);

// Called by `run` and `map` under their writer's lock after each chunk of rows.
void notify_progress(std::int64_t done, std::int64_t total);

}  // namespace esv
