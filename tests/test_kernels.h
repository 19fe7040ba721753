// The batched implementations a test runs: the one ESV_KERNEL names (ctest runs the batched tests
// once per implementation built in, forcing it; tests/CMakeLists.txt), else every one this CPU
// runs. A forced implementation this CPU cannot run prints a line that ctest reads as "skipped".
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "sim/batched_kernel.h"

namespace esv::test {

inline std::vector<const BatchedKernel*> test_kernels() {
  std::vector<const BatchedKernel*> v;
  const char* env = std::getenv("ESV_KERNEL");
  const std::string_view forced = env ? env : "";
  for (const BatchedKernel* k : batched_kernels()) {
    if (!forced.empty() && forced != k->name) continue;
    if (k->supported())
      v.push_back(k);
    else if (!forced.empty())
      std::printf("ESV_KERNEL=%s: not supported by this CPU\n", k->name);
  }
  return v;
}

}  // namespace esv::test
