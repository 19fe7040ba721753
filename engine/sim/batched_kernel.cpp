#include "sim/batched_kernel.h"

#include <fmt/core.h>

#include <array>
#include <cstdlib>
#include <stdexcept>

#include "sim/simd/kernels.h"

namespace esv {

namespace {

constexpr std::array kAll = {
#if defined(__x86_64__)
    &simd::kKernelAvx512,
    &simd::kKernelAvx2,
#endif
    &simd::kKernelBaseline,
    &simd::kKernelGeneric8,
};

// What auto picks: the first of these the CPU runs, else the scalar loops. Measured on an AMD
// EPYC Zen 3 (README "Kernels"): Ex 3.2 continuous, per case-step, AVX2 lanes 3.1x and SSE2 lanes
// 1.25x faster than the scalar loop; AVX-512 lanes 6.4x on an AVX-512 machine
// (results/bench/baseline-avx512.json).
constexpr std::array<const char*, 4> kAutoOrder = {"avx512", "avx2", "sse2", "neon"};

KernelChoice auto_choice() {
  for (const char* name : kAutoOrder)
    if (const BatchedKernel* k = find_batched_kernel(name); k && k->supported()) return {k};
  return {};
}

}  // namespace

std::span<const BatchedKernel* const> batched_kernels() { return kAll; }

const BatchedKernel* find_batched_kernel(std::string_view name) {
  for (const BatchedKernel* k : kAll)
    if (name == k->name) return k;
  return nullptr;
}

const BatchedKernel& widest_batched_kernel() {
  for (const BatchedKernel* k : kAll)
    if (!k->checks_only && k->supported()) return *k;
  return simd::kKernelBaseline;
}

KernelChoice choose_kernel(std::string_view request) {
  std::string_view r = request;
  if (r == "auto")
    if (const char* env = std::getenv("ESV_KERNEL"); env && *env) r = env;
  if (r == "auto") return auto_choice();
  if (r == "scalar") return {};
  if (r == "batched") return {&widest_batched_kernel()};
  const BatchedKernel* k = find_batched_kernel(r);
  std::string names = "auto, scalar, batched";
  for (const BatchedKernel* b : kAll) names += fmt::format(", {}", b->name);
  if (!k) throw std::invalid_argument(fmt::format("unknown kernel '{}' (one of: {})", r, names));
  if (!k->supported())
    throw std::invalid_argument(
        fmt::format("kernel '{}' needs {}, which this CPU lacks", k->name, k->isa));
  return {k};
}

std::string describe_kernels() {
  const KernelChoice a = auto_choice();
  std::string out =
      fmt::format("{:<8} {:>5}  {:<36} {}\n", "kernel", "lanes", "instruction set", "this CPU");
  for (const BatchedKernel* k : kAll)
    out += fmt::format("{:<8} {:>5}  {:<36} {}{}\n", k->name, k->lanes, k->isa,
                       k->supported() ? "yes" : "no", a.batched == k ? " (auto)" : "");
  out += fmt::format("{:<8} {:>5}  {:<36} {}{}\n", "scalar", 1, "any (the reference loops)", "yes",
                     a.batched ? "" : " (auto)");
  return out;
}

}  // namespace esv
