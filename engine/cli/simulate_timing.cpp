#include "cli/simulate_timing.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/batched_simulate.h"
#include "sim/simulate.h"

namespace esv::cli {

namespace {

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

struct Timed {
  std::vector<double> wall, cpu;
  std::int64_t steps = 0;  // of the first case of the last call
  std::string status;
};

// One untimed warm-up call (page faults of the history ring, the CPU's clock ramp), then
// `repeats` timed calls.
template <class Call>
Timed time_calls(int repeats, Call&& call) {
  Timed t;
  call(t);
  for (int r = 0; r < repeats; ++r) {
    const double c0 = thread_cpu_seconds();
    const auto w0 = std::chrono::steady_clock::now();
    call(t);
    const auto w1 = std::chrono::steady_clock::now();
    t.cpu.push_back(thread_cpu_seconds() - c0);
    t.wall.push_back(std::chrono::duration<double>(w1 - w0).count());
  }
  return t;
}

nlohmann::json figures(const Timed& t, int cases_per_call) {
  const double w = median(t.wall), c = median(t.cpu);
  return {{"cases_per_call", cases_per_call},
          {"wall_s_per_call", w},
          {"cpu_s_per_call", c},
          {"wall_s_per_case", w / cases_per_call},
          {"cpu_s_per_case", c / cases_per_call},
          {"wall_s_min_per_case", *std::min_element(t.wall.begin(), t.wall.end()) / cases_per_call},
          {"wall_s_all", t.wall},
          {"cpu_s_all", t.cpu},
          {"steps", t.steps},
          {"ns_per_case_step_cpu",
           t.steps > 0 ? 1e9 * c / cases_per_call / static_cast<double>(t.steps) : 0.0},
          {"status", t.status}};
}

}  // namespace

nlohmann::json time_kernels(const LoopSpec& loop, const Case& c, const KernelTimingOptions& o) {
  if (o.copies < 1) throw std::invalid_argument("time_kernels: copies must be >= 1");
  if (o.repeats < 1) throw std::invalid_argument("time_kernels: repeats must be >= 1");
  const std::vector<Case> copies(static_cast<std::size_t>(o.copies), c);
  const BatchedKernel& kernel = o.kernel ? *o.kernel : default_batched_kernel();
  const Timed batched = time_calls(o.repeats, [&](Timed& t) {
    const std::vector<SimResult> r = simulate_batched(loop, std::span<const Case>(copies), &kernel);
    t.steps = r.front().steps;
    t.status = to_string(r.front().status);
  });
  const Timed scalar = time_calls(o.repeats, [&](Timed& t) {
    const SimResult r = simulate(loop, c);
    t.steps = r.steps;
    t.status = to_string(r.status);
  });
  const bool lanes = loop.n <= kMaxBatchedDimension;
  return {
      {"batched",
       {{"kernel", lanes ? "simulate_batched (SIMD lanes)" : "simulate_batched (scalar fallback)"},
        {"isa", lanes ? kernel.name : "scalar"},
        {"instruction_set", lanes ? kernel.isa : "any"},
        {"lanes", lanes ? kernel.lanes : 1},
        {"timing", figures(batched, o.copies)}}},
      {"scalar", {{"kernel", "simulate (scalar)"}, {"timing", figures(scalar, 1)}}},
      {"repeats", o.repeats},
      {"statistic", "median over repeats after one untimed warm-up call"},
      {"clock", "wall: steady_clock; cpu: CLOCK_THREAD_CPUTIME_ID"},
      {"excluded",
       "process start-up, campaign parsing, the guarantee computation, writing the "
       "trajectory (the kernels run bare: no observer, no output)"},
      {"dt", loop.dt},
      {"horizon", loop.horizon}};
}

}  // namespace esv::cli
