#include "control/progress_listener.h"

#include <utility>

namespace esv {

namespace {
ProgressListener g_listener;
}  // namespace

void set_progress_listener(ProgressListener listener) { g_listener = std::move(listener); }

void notify_progress(std::int64_t done, std::int64_t total) {
  if (g_listener) [[unlikely]]
    g_listener(done, total);
}

}  // namespace esv
