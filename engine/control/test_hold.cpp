#include "control/test_hold.h"

#include <fmt/core.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>

#include "core/input_error.h"

namespace esv {

namespace {

constexpr auto kHoldLimit = std::chrono::seconds(600);
// The wait for the second SIGINT of `inflight`: the handler counts it within microseconds, so the
// limit is reached only when the signal path is broken, and then the case runs, to be caught.
constexpr auto kSecondSignalLimit = std::chrono::seconds(30);
constexpr auto kPoll = std::chrono::milliseconds(1);

std::atomic<bool> g_usr1{false};
std::atomic<bool> g_held{false};  // once per process: an MPI rank runs its share in several blocks
static_assert(std::atomic<bool>::is_always_lock_free);
extern "C" void on_sigusr1(int) { g_usr1.store(true); }

void announce(const std::string& what) {
  fmt::print(stderr, "esv: test hold (pid {}): {}\n", ::getpid(), what);
  std::fflush(stderr);
}

// Polls `done` until it holds; an error once kHoldLimit has passed without it.
template <class Done>
void wait_until(const Done& done) {
  const auto t0 = std::chrono::steady_clock::now();
  while (!done()) {
    if (std::chrono::steady_clock::now() - t0 > kHoldLimit)
      throw std::runtime_error("ESV_TEST_HOLD: no signal within 600 s");
    std::this_thread::sleep_for(kPoll);
  }
}

// Polls `done` for at most `limit`; whether it came.
template <class Done>
bool wait_for(const Done& done, std::chrono::seconds limit) {
  const auto t0 = std::chrono::steady_clock::now();
  while (!done()) {
    if (std::chrono::steady_clock::now() - t0 > limit) return false;
    std::this_thread::sleep_for(kPoll);
  }
  return true;
}

}  // namespace

TestHold TestHold::from_environment() {
  TestHold h;
  const char* raw = std::getenv("ESV_TEST_HOLD");
  if (!raw || !*raw || g_held.load()) return h;
  const std::string v(raw);
  const auto bad = [&](const std::string& why) {
    return InputError("ESV_TEST_HOLD", "environment", "'" + v + "': " + why);
  };
  if (v == "inflight") {
    h.kind_ = Kind::InFlight;
  } else if (v.rfind("rows:", 0) == 0) {
    const std::string n = v.substr(5);
    if (n.empty() || n.size() > 9 || n.find_first_not_of("0123456789") != std::string::npos)
      throw bad("N of rows:N must be a whole number from 1 to 999999999");
    h.rows_ = std::stoll(n);
    if (h.rows_ < 1) throw bad("N of rows:N must be a whole number from 1 to 999999999");
    h.kind_ = Kind::Rows;
  } else {
    throw bad("expected rows:N or inflight");
  }
  struct sigaction sa {};
  sa.sa_handler = on_sigusr1;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGUSR1, &sa, nullptr);
  return h;
}

void TestHold::wait_rows(std::int64_t written, const std::function<bool()>& released) {
  fired_ = true;
  g_held.store(true);
  g_usr1.store(false);
  announce(fmt::format("{} rows written; waiting for SIGINT or SIGUSR1", written));
  wait_until([&] { return released() || g_usr1.load(); });
}

void TestHold::wait_in_flight(const std::function<int()>& signals) {
  fired_ = true;
  g_held.store(true);
  announce("first case not started; waiting for SIGINT 1");
  wait_until([&] { return signals() >= 1; });
  announce("SIGINT 1 received; waiting for SIGINT 2");
  if (!wait_for([&] { return signals() >= 2; }, kSecondSignalLimit))
    announce("SIGINT 2 not counted within 30 s; the case starts");
}

}  // namespace esv
