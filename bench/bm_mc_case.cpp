// One Example 3.2 case (horizon 1,500 s): bare simulation vs simulation + mc checks (the
// checks' target: at most 10% over bare simulation).
#include <benchmark/benchmark.h>

#include "esv_source_dir.h"
#include "io/campaign_file.h"
#include "judge/batch_evaluate.h"
#include "judge/checks.h"
#include "judge/evaluate_case.h"
#include "sample/sampler.h"
#include "sim/batched_simulate.h"
#include "sim/simulate.h"

namespace {

esv::CampaignSpec ex3_2() {
  auto spec =
      esv::load_campaign(std::string(ESV_SOURCE_DIR "/campaigns/paper/ex3_2_theorem1.toml"));
  spec.plant.theta_lo = Eigen::Vector2d(0.1, -0.5);
  spec.plant.theta_hi = Eigen::Vector2d(0.5, -0.1);
  spec.sampling.cases = 1000;
  spec.checks.audit_fraction = 0.0;
  return spec;
}

void BM_Ex32CaseBareSimulation(benchmark::State& state) {
  const auto spec = ex3_2();
  const auto ctx = esv::prepare_campaign(spec);
  std::int64_t id = 10;
  for (auto _ : state) {
    const esv::Case c = esv::draw_case(spec, id++ % 1000, ctx.guarantee.epsilon);
    double sink = 0;
    benchmark::DoNotOptimize(
        esv::simulate(ctx.loop, c, [&](const esv::StepView& s) { sink += s.vartheta_err[0]; }));
    benchmark::DoNotOptimize(sink);
  }
}
BENCHMARK(BM_Ex32CaseBareSimulation)->Unit(benchmark::kMillisecond);

void BM_Ex32CaseWithChecks(benchmark::State& state) {
  const auto spec = ex3_2();
  const auto ctx = esv::prepare_campaign(spec);
  std::int64_t id = 10;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        esv::evaluate_case(ctx, esv::draw_case(spec, id++ % 1000, ctx.guarantee.epsilon)));
}
BENCHMARK(BM_Ex32CaseWithChecks)->Unit(benchmark::kMillisecond);

// Eight cases through evaluate_batch (SIMD kernel, per-case checks); time per batch, rate per case.
void BM_Ex32BatchWithChecks(benchmark::State& state) {
  const auto spec = ex3_2();
  const auto ctx = esv::prepare_campaign(spec);
  std::int64_t id = 10;
  for (auto _ : state) {
    std::vector<esv::Case> cases;
    for (int k = 0; k < 8; ++k)
      cases.push_back(esv::draw_case(spec, id++ % 1000, ctx.guarantee.epsilon));
    benchmark::DoNotOptimize(esv::evaluate_batch(ctx, cases));
  }
  state.SetItemsProcessed(state.iterations() * 8);
}
BENCHMARK(BM_Ex32BatchWithChecks)->Unit(benchmark::kMillisecond);

// The checks' overhead on the lanes: eight cases of one ΔD kind (one kernel class, one full
// batch) through the bare kernel, through the kernel emitting views to an empty observer, and
// through evaluate_batch (lane-wide checks, judged). Time per batch; rate per case. Sine: the
// smooth kernel; square, as the campaign draws it (ν at or near a dither resonance or
// log-uniform): the cost of the jump steps.
esv::CampaignSpec ex3_2_only(esv::DelayProfileKind kind) {
  auto spec = ex3_2();
  spec.sampling.profiles = {kind};
  return spec;
}
std::vector<esv::Case> eight(const esv::CampaignSpec& spec, double eps, std::int64_t& id) {
  std::vector<esv::Case> cases;
  for (int k = 0; k < 8; ++k) cases.push_back(esv::draw_case(spec, id++ % 1000, eps));
  return cases;
}
struct EmptyView final : esv::BatchObserver {
  double sink = 0;
  void observe(std::span<const esv::BatchedStepView> steps) override {
    for (const auto& b : steps) sink += b.vartheta_err[0];
  }
};

void batch_bare(benchmark::State& state, esv::DelayProfileKind kind) {
  const auto spec = ex3_2_only(kind);
  const auto ctx = esv::prepare_campaign(spec);
  std::int64_t id = 10;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        esv::simulate_batched(ctx.loop, eight(spec, ctx.guarantee.epsilon, id)));
  state.SetItemsProcessed(state.iterations() * 8);
}
void batch_with_checks(benchmark::State& state, esv::DelayProfileKind kind) {
  const auto spec = ex3_2_only(kind);
  const auto ctx = esv::prepare_campaign(spec);
  std::int64_t id = 10;
  for (auto _ : state)
    benchmark::DoNotOptimize(esv::evaluate_batch(ctx, eight(spec, ctx.guarantee.epsilon, id)));
  state.SetItemsProcessed(state.iterations() * 8);
}

void BM_Ex32SineBatchBare(benchmark::State& state) {
  batch_bare(state, esv::DelayProfileKind::Sine);
}
BENCHMARK(BM_Ex32SineBatchBare)->Unit(benchmark::kMillisecond);

void BM_Ex32SineBatchViews(benchmark::State& state) {
  const auto spec = ex3_2_only(esv::DelayProfileKind::Sine);
  const auto ctx = esv::prepare_campaign(spec);
  std::int64_t id = 10;
  EmptyView obs;
  for (auto _ : state) {
    const auto cases = eight(spec, ctx.guarantee.epsilon, id);
    benchmark::DoNotOptimize(
        esv::simulate_batched_view(ctx.loop, std::span<const esv::Case>(cases), obs));
  }
  benchmark::DoNotOptimize(obs.sink);
  state.SetItemsProcessed(state.iterations() * 8);
}
BENCHMARK(BM_Ex32SineBatchViews)->Unit(benchmark::kMillisecond);

void BM_Ex32SineBatchWithChecks(benchmark::State& state) {
  batch_with_checks(state, esv::DelayProfileKind::Sine);
}
BENCHMARK(BM_Ex32SineBatchWithChecks)->Unit(benchmark::kMillisecond);

void BM_Ex32SquareBatchBare(benchmark::State& state) {
  batch_bare(state, esv::DelayProfileKind::Square);
}
BENCHMARK(BM_Ex32SquareBatchBare)->Unit(benchmark::kMillisecond);

void BM_Ex32SquareBatchWithChecks(benchmark::State& state) {
  batch_with_checks(state, esv::DelayProfileKind::Square);
}
BENCHMARK(BM_Ex32SquareBatchWithChecks)->Unit(benchmark::kMillisecond);

}  // namespace
