// ε* plus the refined UB (Remark 3) for each paper example: the cost of compute_guarantee.
// Target: under 1 ms each on one core.
#include <benchmark/benchmark.h>

#include "bounds/assumptions.h"
#include "bounds/epsilon_star.h"
#include "bounds/guarantee.h"
#include "bounds/paper_examples.h"
#include "bounds/refined_bound.h"

namespace {

// The whole entry point: assumption checks, ε*, Φ at ε, Remark 3.
void BM_compute_guarantee(benchmark::State& state, const std::string& name) {
  const esv::CampaignSpec spec = esv::paper_example(name);
  for (auto _ : state) benchmark::DoNotOptimize(esv::compute_guarantee(spec));
}

// ε* alone and Remark 3 alone.
void BM_epsilon_star(benchmark::State& state, const std::string& name) {
  const esv::CampaignSpec spec = esv::paper_example(name);
  const auto in = esv::check_assumptions(spec, spec.guarantee.variant).formula;
  for (auto _ : state)
    benchmark::DoNotOptimize(esv::epsilon_star(in, spec.guarantee.sigma0, spec.guarantee.sigma));
}

void BM_refined_bound(benchmark::State& state, const std::string& name) {
  const esv::CampaignSpec spec = esv::paper_example(name);
  const auto in = esv::check_assumptions(spec, spec.guarantee.variant).formula;
  const double eps = esv::compute_guarantee(spec).epsilon;
  for (auto _ : state)
    benchmark::DoNotOptimize(esv::refine_bound(in, eps, spec.guarantee.sigma0, spec.guarantee.beta,
                                               spec.guarantee.gamma));
}

const int registered = [] {
  for (const auto& name : esv::paper_example_names()) {
    benchmark::RegisterBenchmark(("compute_guarantee/" + name).c_str(), BM_compute_guarantee, name)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("epsilon_star/" + name).c_str(), BM_epsilon_star, name)
        ->Unit(benchmark::kMicrosecond);
    if (name != "ex4_1_115_theorem2")
      benchmark::RegisterBenchmark(("refined_bound/" + name).c_str(), BM_refined_bound, name)
          ->Unit(benchmark::kMicrosecond);
  }
  return 0;
}();

}  // namespace
