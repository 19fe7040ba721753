#include "sim/batched_simulate.h"

#include <algorithm>
#include <cstdlib>
#include <string_view>

#include "core/delay_profile.h"

namespace esv {

namespace {
// An implementation the CPU cannot run would stop the process on its first instruction.
const BatchedKernel& checked(const BatchedKernel* kernel) {
  const BatchedKernel& k = kernel ? *kernel : default_batched_kernel();
  if (!k.supported())
    throw std::invalid_argument(
        fmt::format("kernel '{}' needs {}, which this CPU lacks", k.name, k.isa));
  return k;
}
}  // namespace

const BatchedKernel& default_batched_kernel() {
  if (const char* env = std::getenv("ESV_KERNEL"); env && *env) {
    const std::string_view name(env);
    if (name != "auto" && name != "scalar" && name != "batched") {
      const KernelChoice c = choose_kernel(name);  // throws for an unknown or unsupported one
      if (c.batched) return *c.batched;
    }
  }
  return widest_batched_kernel();
}

int batched_kernel_class(const LoopSpec& loop, const Case& c) {
  if (loop.kind == LoopKind::SampledSquare) return 0;
  const DelayProfileKind kind = c.delay.kind;
  const int path = kind == DelayProfileKind::Sine        ? 1
                   : kind == DelayProfileKind::MultiSine ? 3  // term by term, continuous
                   : kind == DelayProfileKind::None || kind == DelayProfileKind::Constant
                       ? 2   // held, no jumps
                       : 0;  // held with jumps: square, switching, pieces
  const double rho = std::max(0.0, DelayProfile(c.delay, loop.rho, loop.dt, loop.file).bound());
  return path + (batched_small_lag(rho, 1.0 / loop.epsilon) ? 4 : 0);
}

std::vector<SimResult> simulate_batched(const LoopSpec& loop, std::span<const Case> cases,
                                        const BatchedKernel* kernel) {
  for (const Case& c : cases) validate(loop, c);
  std::vector<SimResult> results(cases.size());
  if (loop.n > kMaxBatchedDimension) {
    for (std::size_t c = 0; c < cases.size(); ++c) results[c] = simulate(loop, cases[c]);
    return results;
  }
  const BatchedKernel& k = checked(kernel);
  k.run(loop, cases, results.data(), nullptr);
  return results;
}

std::vector<SimResult> simulate_batched_view(const LoopSpec& loop, std::span<const Case> cases,
                                             BatchObserver& obs, const BatchedKernel* kernel) {
  for (const Case& c : cases) validate(loop, c);
  if (loop.n > kMaxBatchedDimension)
    throw InputError(loop.file, "algorithm.gains",
                     fmt::format("batched view: n = {} exceeds {}", loop.n, kMaxBatchedDimension));
  std::vector<SimResult> results(cases.size());
  const BatchedKernel& k = checked(kernel);
  k.run(loop, cases, results.data(), &obs);
  return results;
}

}  // namespace esv
