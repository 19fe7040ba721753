// Batched kernel cost: ns per case-step (continuous) or per case-event (sampled), one core, on
// the paper's campaign files, with the scalar simulate() on the same cases in the same run for
// the ratio. Cases differ per lane as a Monte Carlo batch does: θ*, θ̂0 and the ΔD(t) phase and
// frequency, so lanes read different history intervals. The rate counters use CPU time
// (Google Benchmark's default), which on this shared machine is the cost on one core.
//
// Floating-point operations (a fused multiply-add counts 2; conversions, compares and blends
// not counted), n = 2, per case (lane):
//   continuous step (Ex 3.2, sine ΔD, small-lag path; its input delays 0.5 s apart, a whole
//   number of half steps, so y is evaluated once per stage and the second channel reads it from
//   the outputs ring, sim/loop_spec.h shared_output): 2 stages x (one output evaluation: ΔD
//   rotation 6, history coordinate and fraction 3, Hermite read 12, lagged dither rotation 23
//   (its cos to degree 8; the φ^8 coefficient is 0 where 2π ρ/ε <= 0.035, as here, but still
//   issued), dither sum U^T S by Chebyshev-Horner 8, Q* + ½ e^T H e 8; v = k M y and U^T v for
//   both channels 8) + Simpson 10 + divergence test 3 + Hermite coefficients 20 + ΔD
//   re-anchoring ~5 = ~174 flop (294 when each channel evaluated its own output; the phases the
//   lanes share, one vector for all of them, are not counted);
//   sampled event (Ex 4.2): anchors and slopes 8, θ̂ = U^T ϑ̂ 6, θ 4, |θ̂|² 3, y 11, slopes 2
//   = ~34 flop.
// Peak of one core of the AVX-512 machine, measured: 2.5 AVX-512 FMA instructions per ns (a loop of
// 12 independent zmm FMA chains; on this VM 512-bit FMAs issue once per cycle at ~2.5 GHz), i.e. 40
// Gflop/s in double precision. The nominal figure of the core (2 FMA units x 8 doubles x 2 at 2.6
// GHz) is 83 Gflop/s. There 9.9 ns per case-step (then ~282 flop, before the outputs ring) was
// 28.5 Gflop/s, ~71% of the measured peak (34% of the nominal one). On the AVX2-only AMD EPYC
// (Zen 3, 2.45 GHz): 2 FMA pipes x 4 doubles x 2 = 16 flop per cycle, 39 Gflop/s nominal per core;
// 174 flop at 15 ns per case-step is 11.6 Gflop/s, 30% of it. The gflops counter of
// BM_BatchedContinuousEx32 is the flop count above over CPU time.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "esv_source_dir.h"
#include "io/campaign_file.h"
#include "judge/batch_evaluate.h"
#include "judge/case_checks.h"
#include "judge/evaluate_case.h"
#include "sample/sampler.h"
#include "sim/batched_simulate.h"
#include "sim/simulate.h"

namespace {

struct Problem {
  esv::LoopSpec loop;
  std::vector<esv::Case> cases;
};

Problem problem(const char* file, double horizon, int count) {
  esv::CampaignSpec spec = esv::load_campaign(
      (std::filesystem::path(ESV_SOURCE_DIR "/campaigns/paper") / file).string());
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
  static const Problem p = problem("ex3_2_theorem1.toml", 200.0, esv::batch::kMaxLanes);
  return p;
}
// Example 3.2 with the piecewise-constant ΔD kinds of its campaign (ex3_2_theorem1.toml: square
// and switching, 40% of its cases), alternating per lane, each with its own jump times.
const Problem& ex3_2_jumps() {
  static const Problem p = [] {
    Problem q = problem("ex3_2_theorem1.toml", 200.0, esv::batch::kMaxLanes);
    for (std::size_t c = 0; c < q.cases.size(); ++c) {
      esv::DelayProfileSpec& d = q.cases[c].delay;
      d.kind = c % 2 ? esv::DelayProfileKind::Switching : esv::DelayProfileKind::Square;
      d.min_dwell = 0.0;
      d.max_dwell = 1.0;
      d.seed = 3 + c;
    }
    return q;
  }();
  return p;
}
// Jumps as often as the campaigns draw them (sampler.cpp: square ν up to twice the highest dither
// resonance, switching dwell from ε/10): square at ω_2 (a jump every ε/4 = 32 steps at 64 steps per
// period), switching dwell in [ε/10, ε]. Most steps of some lane jump: the cost of the jump steps.
const Problem& ex3_2_fast_jumps() {
  static const Problem p = [] {
    Problem q = problem("ex3_2_theorem1.toml", 200.0, esv::batch::kMaxLanes);
    const double eps = 0.25;  // the file's ε
    for (std::size_t c = 0; c < q.cases.size(); ++c) {
      esv::DelayProfileSpec& d = q.cases[c].delay;
      d.kind = c % 2 ? esv::DelayProfileKind::Switching : esv::DelayProfileKind::Square;
      d.amplitude = 1.0;
      d.nu = 2.0 * (2.0 * std::numbers::pi / eps) * (1.0 + 0.01 * static_cast<double>(c));
      d.phi = 0.3 * static_cast<double>(c);
      d.min_dwell = eps / 10;
      d.max_dwell = eps;
      d.seed = 3 + c;
    }
    return q;
  }();
  return p;
}
const Problem& ex4_2() {
  static const Problem p = problem("ex4_2_theorem2.toml", 2000.0, esv::batch::kMaxLanes);
  return p;
}

// Skips the benchmark (with the reason) where the CPU cannot run this implementation.
bool skipped_here(benchmark::State& state, const esv::BatchedKernel* kernel) {
  if (kernel->supported()) return false;
  state.SkipWithError((std::string("this CPU cannot run ") + kernel->name).c_str());
  return true;
}

void report(benchmark::State& state, std::int64_t case_steps, double flop_per_step = 0.0) {
  state.counters["ns_per_case_step"] = benchmark::Counter(
      static_cast<double>(case_steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  if (flop_per_step > 0)  // Gflop/s over CPU time, from the operation count above
    state.counters["gflops"] = benchmark::Counter(
        1e-9 * flop_per_step * static_cast<double>(case_steps), benchmark::Counter::kIsRate);
}

// One batched implementation (sim/batched_kernel.h); skipped where the CPU cannot run it.
void batched(benchmark::State& state, const Problem& p, const esv::BatchedKernel* kernel,
             double flop_per_step = 0.0) {
  if (skipped_here(state, kernel)) return;
  std::int64_t steps = 0;
  for (auto _ : state) {
    const auto r = esv::simulate_batched(p.loop, std::span<const esv::Case>(p.cases), kernel);
    benchmark::DoNotOptimize(r.data());
    for (const auto& x : r) steps += x.steps;
  }
  report(state, steps, flop_per_step);
}

// The kernel with an observer that reads nothing: against BM_BatchedContinuousEx32, what handing
// every step to the observers costs (sim/simd/step_block.h).
struct IgnoringObserver final : esv::BatchObserver {
  double last_t = 0.0;
  void observe(std::span<const esv::BatchedStepView> steps) override { last_t = steps.back().t; }
};
void observed(benchmark::State& state, const Problem& p, const esv::BatchedKernel* kernel) {
  if (skipped_here(state, kernel)) return;
  IgnoringObserver obs;
  std::int64_t steps = 0;
  for (auto _ : state) {
    const auto r =
        esv::simulate_batched_view(p.loop, std::span<const esv::Case>(p.cases), obs, kernel);
    benchmark::DoNotOptimize(r.data());
    for (const auto& x : r) steps += x.steps;
  }
  report(state, steps);
}

// One chunk of the committed Example 3.2 campaign as `esv run` evaluates it
// (judge/batch_evaluate.h: kernel, checks, judgement; 1,500 s at 64 steps per period): its first
// kMaxLanes cases of one ΔD profile that are inside the hypothesis and not audited (the runner
// keeps a chunk to one kernel class). ns per case-step: the campaign's cost per simulated step,
// checks included.
struct CampaignChunk {
  esv::CampaignContext ctx;
  std::vector<esv::Case> cases;
  std::int64_t case_steps = 0;
};
const CampaignChunk& campaign_chunk(esv::DelayProfileKind kind) {
  static std::map<esv::DelayProfileKind, CampaignChunk> made;  // node-based: references stay
  if (auto it = made.find(kind); it != made.end()) return it->second;
  const esv::CampaignSpec spec =
      esv::load_campaign(ESV_SOURCE_DIR "/campaigns/paper/ex3_2_theorem1.toml");
  CampaignChunk chunk{esv::prepare_campaign(spec), {}, 0};
  for (std::int64_t id = 0;
       id < spec.sampling.cases && static_cast<int>(chunk.cases.size()) < esv::batch::kMaxLanes;
       ++id) {
    const esv::Case c = esv::draw_case(spec, id, chunk.ctx.guarantee.epsilon);
    if (c.delay.kind == kind && !esv::is_audited(spec, id) &&
        !esv::outside_hypothesis(chunk.ctx, c))
      chunk.cases.push_back(c);
  }
  chunk.case_steps = static_cast<std::int64_t>(chunk.cases.size()) *
                     static_cast<std::int64_t>(chunk.ctx.loop.horizon / chunk.ctx.loop.dt);
  return made.emplace(kind, std::move(chunk)).first->second;
}
void campaign(benchmark::State& state, esv::DelayProfileKind kind,
              const esv::BatchedKernel* kernel) {
  if (skipped_here(state, kernel)) return;
  const CampaignChunk& chunk = campaign_chunk(kind);
  std::int64_t steps = 0;
  for (auto _ : state) {
    const auto r = esv::evaluate_batch(chunk.ctx, std::span<const esv::Case>(chunk.cases), kernel);
    benchmark::DoNotOptimize(r.data());
    steps += chunk.case_steps;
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

constexpr double kContinuousFlopPerStep = 174.0;  // n = 2, see above

void BM_ScalarContinuousEx32(benchmark::State& s) { scalar(s, ex3_2()); }
void BM_ScalarContinuousEx32Jumps(benchmark::State& s) { scalar(s, ex3_2_jumps()); }
void BM_ScalarSampledEx42(benchmark::State& s) { scalar(s, ex4_2()); }
BENCHMARK(BM_ScalarContinuousEx32)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ScalarContinuousEx32Jumps)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ScalarSampledEx42)->Unit(benchmark::kMillisecond);

// BM_Batched<Problem>/<kernel> for every implementation built in (avx512, avx2, sse2).
const int kRegistered = [] {
  for (const esv::BatchedKernel* k : esv::batched_kernels()) {
    if (k->checks_only) continue;  // generic8: a check of the 8-lane logic, not a contender
    const std::string suffix = std::string("/") + k->name;
    const auto add = [&](const char* name, const Problem& (*problem)(), double flop) {
      benchmark::RegisterBenchmark((name + suffix).c_str(), [k, problem,
                                                             flop](benchmark::State& s) {
        batched(s, problem(), k, flop);
      })->Unit(benchmark::kMillisecond);
    };
    add("BM_BatchedContinuousEx32", ex3_2, kContinuousFlopPerStep);
    add("BM_BatchedContinuousEx32Jumps", ex3_2_jumps, 0.0);
    add("BM_BatchedContinuousEx32FastJumps", ex3_2_fast_jumps, 0.0);
    add("BM_BatchedSampledEx42", ex4_2, 0.0);
    benchmark::RegisterBenchmark(("BM_BatchedContinuousObservedEx32" + suffix).c_str(),
                                 [k](benchmark::State& s) { observed(s, ex3_2(), k); })
        ->Unit(benchmark::kMillisecond);
    for (const auto& [kind, label] : {std::pair{esv::DelayProfileKind::None, "none"},
                                      {esv::DelayProfileKind::Constant, "constant"},
                                      {esv::DelayProfileKind::Sine, "sine"},
                                      {esv::DelayProfileKind::Square, "square"},
                                      {esv::DelayProfileKind::Switching, "switching"}})
      benchmark::RegisterBenchmark(
          (std::string("BM_BatchedContinuousCampaignEx32/") + label + suffix).c_str(),
          [k, kind = kind](benchmark::State& s) { campaign(s, kind, k); })
          ->Unit(benchmark::kMillisecond);
  }
  return 0;
}();

}  // namespace
