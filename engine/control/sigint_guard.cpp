#include "control/sigint_guard.h"

#include <atomic>

#include "control/interruption.h"

namespace esv {

namespace {

std::atomic<bool> g_interrupted{false};
std::atomic<bool> g_second_aborts{true};
static_assert(std::atomic<bool>::is_always_lock_free, "flag must be safe in a signal handler");

extern "C" void on_sigint(int) {
  if (g_interrupted.exchange(true) && g_second_aborts.load()) g_abort_cases.store(true);
}

}  // namespace

SigintGuard::SigintGuard(Second second) {
  g_interrupted.store(false);
  g_second_aborts.store(second == Second::AbortsCases);
  g_abort_cases.store(false);
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &previous_);
}

SigintGuard::~SigintGuard() {
  sigaction(SIGINT, &previous_, nullptr);
  g_abort_cases.store(false);
}

bool SigintGuard::interrupted() { return g_interrupted.load(); }

int SigintGuard::received() {
  return static_cast<int>(g_interrupted.load()) + static_cast<int>(g_abort_cases.load());
}

const std::atomic<bool>& SigintGuard::flag() { return g_interrupted; }

}  // namespace esv
