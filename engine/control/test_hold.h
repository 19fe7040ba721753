// A hook for the tests of signals, kills, resume and locks, not a feature: with the environment
// variable ESV_TEST_HOLD set, run, map and falsify stop at a fixed point of their work and wait for
// a signal, so that a test reaches the state it tests whatever the machine's speed. No campaign
// file or option can set it; unset (the production path), each hold point is one predicted branch.
//
//   ESV_TEST_HOLD=rows:N   once the work loop has written N rows (cases of `run`, points of `map`,
//                          simulations of `falsify`), under the writer's lock: wait for SIGINT
//                          (the command then stops as on any SIGINT) or SIGUSR1 (it goes on).
//   ESV_TEST_HOLD=inflight before the first case of `run` is simulated: wait for two SIGINTs, so
//                          that the case starts with the second one already received (after 30 s
//                          without the second, the case starts anyway: a broken signal path then
//                          shows as a case that runs).
//
// A process holds once, at the first hold point it reaches (an MPI rank that works through
// several blocks holds in the first). Each wait announces itself on stderr in one line that starts
// "esv: test hold (pid P)", and ends with an error after 600 s without a signal: a forgotten hold
// fails, it never hangs.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>

namespace esv {

class TestHold {
 public:
  enum class Kind { None, Rows, InFlight };

  // Reads ESV_TEST_HOLD (InputError naming it when malformed); installs the SIGUSR1 handler when
  // a hold is set.
  static TestHold from_environment();

  Kind kind() const { return kind_; }

  // `written` rows so far; `released` tells whether the command's SIGINT flag is set.
  void after_rows(std::int64_t written, const std::function<bool()>& released) {
    if (kind_ == Kind::Rows && !fired_ && written >= rows_) [[unlikely]]
      wait_rows(written, released);
  }
  // Before the first case is simulated; `signals` counts the SIGINTs received so far.
  void before_work(const std::function<int()>& signals) {
    if (kind_ == Kind::InFlight && !fired_) [[unlikely]]
      wait_in_flight(signals);
  }

 private:
  void wait_rows(std::int64_t written, const std::function<bool()>& released);
  void wait_in_flight(const std::function<int()>& signals);

  Kind kind_ = Kind::None;
  std::int64_t rows_ = 0;
  bool fired_ = false;
};

}  // namespace esv
