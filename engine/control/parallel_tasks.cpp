#include "control/parallel_tasks.h"

#include <cstdio>

namespace esv {

bool ProgressLine::due(bool last) {
  if (!shown_) return false;
  const auto now = std::chrono::steady_clock::now();
  if (!last && now - last_ <= std::chrono::milliseconds(500)) return false;
  last_ = now;
  return true;
}

void ProgressLine::print(const std::string& text) {
  std::fprintf(stderr, "\r%s", text.c_str());
  std::fflush(stderr);
}

void ProgressLine::finish() {
  if (shown_) std::fprintf(stderr, "\n");
  shown_ = false;
}

}  // namespace esv
