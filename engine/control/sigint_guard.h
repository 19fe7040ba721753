// The SIGINT contract of every long command (run, map): the first signal stops handing out new
// work and lets what is in flight finish; the second sets g_abort_cases (interruption.h), so the
// in-flight cases throw CaseAborted at their next check and are simply not written.
#pragma once

#include <atomic>
#include <csignal>

namespace esv {

// Installs the handler for its lifetime and restores the previous one; one at a time.
class SigintGuard {
 public:
  // What a second SIGINT does: abort the cases in flight (run, map), or nothing more than the
  // first (falsify, whose batches are short).
  enum class Second { AbortsCases, Ignored };
  explicit SigintGuard(Second second = Second::AbortsCases);
  ~SigintGuard();
  SigintGuard(const SigintGuard&) = delete;
  SigintGuard& operator=(const SigintGuard&) = delete;

  // A first SIGINT arrived since this guard was installed.
  static bool interrupted();
  // How many SIGINTs have arrived since: 0, 1 or 2 (a third changes nothing).
  static int received();
  // The flag itself, for work that polls it (FalsifyOptions::stop).
  static const std::atomic<bool>& flag();

 private:
  struct sigaction previous_ {};
};

}  // namespace esv
