// Batched kernel cost: ns per case-step (continuous) or per case-event (sampled), one core, on
// the paper's campaign files, with the scalar simulate() on the same cases in the same run for
// the ratio. Cases differ per lane as a Monte Carlo batch does: θ*, θ̂0 and the ΔD(t) phase and
// frequency, so lanes read different history intervals. The rate counters use CPU time
// (Google Benchmark's default), which on this shared machine is the cost on one core.
//
// Floating-point operations (a fused multiply-add counts 2), n = 2, per case:
//   continuous step (Ex 3.2, sine ΔD, small-lag path): 2 stages x (2 channels x ~69: ΔD
//   rotation 7, history coordinate 2, Hermite read 13, lagged dither rotation 23, harmonics 3,
//   θ = θ̂ + U^T S 12, ½ e^T H e 8, demodulation 1; + U^T v 8 + shared phases ~4) + Simpson and
//   divergence test 14 + Hermite coefficients 22  =  ~336 flop;
//   sampled event (Ex 4.2): anchors and slopes 8, θ̂ = U^T ϑ̂ 6, θ 4, |θ̂|² 3, y 11, slopes 2
//   = ~34 flop.
// Peak of one core: 2 AVX-512 FMA units x 8 doubles x 2 = 32 flop/cycle (83 Gflop/s at 2.6 GHz).
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "io/campaign_file.h"
#include "sim/batched_simulate.h"
#include "sim/simulate.h"

namespace {

struct Problem {
  esv::LoopSpec loop;
  std::vector<esv::Case> cases;
};

Problem problem(const char* file, double horizon, int count) {
  esv::CampaignSpec spec =
      esv::load_campaign(std::string(ESV_SOURCE_DIR) + "/campaigns/paper/" + file);
  spec.simulation.horizon = horizon;
  Problem p{esv::make_loop_spec(spec, *spec.algorithm.epsilon), {}};
  const esv::Case base = esv::nominal_case(spec);
  for (int c = 0; c < count; ++c) {
    esv::Case k = base;
    k.id = c;
    for (Eigen::Index i = 0; i < k.theta_star.size(); ++i) {
      k.theta_star(i) += 0.05 * std::sin(1.3 * c + static_cast<double>(i));
      k.theta_hat0(i) += 0.05 * std::cos(2.1 * c + static_cast<double>(i));
    }
    k.delay.phi = 0.77 * c;
    k.delay.nu = 1.0 + 0.1 * c;
    p.cases.push_back(k);
  }
  return p;
}

const Problem& ex3_2() {
  static const Problem p = problem("ex3_2_theorem1.toml", 200.0, esv::batch::kLanes);
  return p;
}
const Problem& ex4_2() {
  static const Problem p = problem("ex4_2_theorem2.toml", 2000.0, esv::batch::kLanes);
  return p;
}

void report(benchmark::State& state, std::int64_t case_steps) {
  state.counters["ns_per_case_step"] = benchmark::Counter(
      static_cast<double>(case_steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// range(0): 0 = portable build of the kernel, 1 = AVX-512 (when the CPU has it).
void batched(benchmark::State& state, const Problem& p) {
  const auto isa = state.range(0) ? esv::BatchIsa::Avx512 : esv::BatchIsa::Portable;
  if (isa == esv::BatchIsa::Avx512 && !esv::cpu_has_avx512()) {
    state.SkipWithError("no AVX-512 on this CPU");
    return;
  }
  std::int64_t steps = 0;
  for (auto _ : state) {
    const auto r = esv::simulate_batched(p.loop, std::span<const esv::Case>(p.cases), isa);
    benchmark::DoNotOptimize(r.data());
    for (const auto& x : r) steps += x.steps;
  }
  report(state, steps);
}

void scalar(benchmark::State& state, const Problem& p) {
  std::int64_t steps = 0;
  for (auto _ : state) {
    for (const auto& c : p.cases) {
      const esv::SimResult r = esv::simulate(p.loop, c);
      benchmark::DoNotOptimize(r.time);
      steps += r.steps;
    }
  }
  report(state, steps);
}

void BM_BatchedContinuousEx32(benchmark::State& s) { batched(s, ex3_2()); }
void BM_ScalarContinuousEx32(benchmark::State& s) { scalar(s, ex3_2()); }
void BM_BatchedSampledEx42(benchmark::State& s) { batched(s, ex4_2()); }
void BM_ScalarSampledEx42(benchmark::State& s) { scalar(s, ex4_2()); }

BENCHMARK(BM_BatchedContinuousEx32)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ScalarContinuousEx32)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BatchedSampledEx42)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ScalarSampledEx42)->Unit(benchmark::kMillisecond);

}  // namespace
