// Costs of the Monte Carlo layer beside the simulation: observers per step, drawing a case,
// writing a row, summarising. The budget: checks and statistics at most 10% over bare
// simulation (compare BM_ChecksPerStep with the simulator's cost per step).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "judge/checks.h"
#include "mc/runner.h"
#include "mc/summary.h"
#include "results/cases_csv.h"
#include "sample/sampler.h"

namespace {

esv::CampaignSpec bench_spec(std::int64_t cases) {
  esv::CampaignSpec s;
  s.name = "bench";
  s.plant.n = 2;
  s.plant.theta_lo = Eigen::Vector2d(-0.3, 0.7);
  s.plant.theta_hi = Eigen::Vector2d(0.3, 1.3);
  s.plant.Q_M = 1.0;
  s.plant.H_bar = Eigen::Matrix2d{{-2.0, -2.0}, {-2.0, -4.0}};
  s.plant.kappa = 0.2;
  s.plant.input_delays = Eigen::Vector2d(0.5, 1.5);
  s.algorithm.gains = Eigen::Vector2d(0.2e-3, 1.35e-3);
  s.algorithm.amplitudes = Eigen::Vector2d(0.3, 0.3);
  s.simulation.horizon = 1500;
  s.simulation.theta_hat0 = Eigen::Vector2d(0.3, 0.7);
  s.sampling.cases = cases;
  s.sampling.profiles = {esv::DelayProfileKind::Sine, esv::DelayProfileKind::Switching};
  return s;
}

// Three-window envelope of Theorem 1's shape (one exp per coordinate and step, as the real one).
struct Envelope {
  double dm = 3.0, w = 1e-4, g = 0.001, delta = 0.006, x0 = 0.5;
  double operator()(int, double t) const {
    if (t < dm + 0.25) return x0 + 2 * g;
    if (t < 2 * dm + 0.25) return (1 + delta * dm) * (x0 + 3 * g) + dm * w + g;
    return std::exp(-delta * (t - 3 * dm - 0.25)) * (x0 + 3 * g) +
           std::exp(delta * dm) * w / delta + g;
  }
};

void BM_ChecksPerStep(benchmark::State& state) {
  const Eigen::MatrixXd U = Eigen::Matrix2d{{0.5257, 0.8507}, {-0.8507, 0.5257}};
  esv::EnvelopeCheck env(2, Envelope{}, U, 3.0);
  esv::TailMax tail({500.0, 500.0});
  esv::DecayFit decay(2, 3.0, 10.0);
  auto all = esv::observe_all(env, tail, decay);
  double th[2] = {0.3, 0.7}, err[2] = {0.2, -0.1}, verr[2] = {0.1, 0.2};
  std::int64_t k = 0;
  for (auto _ : state) {
    const double t = 3.0 + 0.25 / 64 * static_cast<double>(k++ % 384000);  // 1500 s at ε/64
    all(t, th, err, verr, 0.0);
    benchmark::DoNotOptimize(err);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ChecksPerStep);

// The same on a realistic decaying error: arg 0 checks, 1 checks with the envelope floor,
// 2 the trajectory alone (subtract it to get the checks' cost).
void BM_ChecksDecayingError(benchmark::State& state) {
  const Eigen::MatrixXd U = Eigen::Matrix2d{{0.5257, 0.8507}, {-0.8507, 0.5257}};
  const Envelope e;
  std::vector<double> floor;
  if (state.range(0) == 1) floor.assign(2, std::exp(e.delta * e.dm) * e.w / e.delta + e.g);
  const std::int64_t steps = 384000;  // 1500 s at ε/64, ε = 1/4
  for (auto _ : state) {
    esv::EnvelopeCheck env(2, e, U, 3.0, 1.0, floor);
    esv::TailMax tail({500.0, 500.0});
    esv::DecayFit decay(2, 3.0, 10.0);
    auto all = esv::observe_all(env, tail, decay);
    double th[2] = {0.3, 0.7}, err[2], verr[2];
    for (std::int64_t k = 0; k < steps; ++k) {
      const double t = 3.0 + 0.25 / 64 * static_cast<double>(k);
      const double d = std::exp(-0.006 * t);
      verr[0] = 0.3 * d + 0.01 * std::sin(25.1 * t);
      verr[1] = -0.2 * d + 0.01 * std::cos(50.2 * t);
      err[0] = 0.5257 * verr[0] - 0.8507 * verr[1];
      err[1] = 0.8507 * verr[0] + 0.5257 * verr[1];
      if (state.range(0) < 2) all(t, th, err, verr, 0.0);
      benchmark::DoNotOptimize(verr);
    }
    benchmark::DoNotOptimize(env.record());
  }
  state.SetItemsProcessed(state.iterations() * steps);
}
BENCHMARK(BM_ChecksDecayingError)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_DrawCase(benchmark::State& state) {
  auto spec = bench_spec(1 << 20);
  if (state.range(0)) spec.sampling.design = esv::SamplingDesign::LatinHypercube;
  std::int64_t id = 100;
  for (auto _ : state) benchmark::DoNotOptimize(esv::draw_case(spec, id++ % (1 << 20), 0.25));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DrawCase)->Arg(0)->Arg(1);

// Runner overhead per case: draw, outside-assumption check, write + flush one row.
void BM_RunnerPerCase(benchmark::State& state) {
  const auto spec = bench_spec(2000);
  const auto dir =
      std::filesystem::temp_directory_path() / ("esv_bm_mc_" + std::to_string(::getpid()));
  const auto eval = [](const esv::Case& c) {
    esv::CaseResult r = esv::blank_case_result(c, 2);
    r.status = esv::CaseStatus::Pass;
    r.worst_ratio = 0.5;
    return r;
  };
  for (auto _ : state) {
    esv::RunOptions o;
    o.out_dir = dir.string();
    o.epsilon = 0.25;
    o.threads = 1;
    o.force = true;
    o.progress = esv::ProgressMode::Never;
    o.summary.max_replicates = o.summary.min_replicates = 200;
    benchmark::DoNotOptimize(esv::run_campaign(spec, {0, 2000}, eval, o));
  }
  std::filesystem::remove_all(dir);
  state.SetItemsProcessed(state.iterations() * 2000);
}
BENCHMARK(BM_RunnerPerCase)->Unit(benchmark::kMillisecond);

}  // namespace

namespace {
template <int Which>
void BM_OneCheck(benchmark::State& state) {
  const Eigen::MatrixXd U = Eigen::Matrix2d{{0.5257, 0.8507}, {-0.8507, 0.5257}};
  esv::EnvelopeCheck env(2, Envelope{}, U, 3.0);
  esv::TailMax tail({500.0, 500.0});
  esv::DecayFit decay(2, 3.0, 10.0);
  double th[2] = {0.3, 0.7}, err[2] = {0.2, -0.1}, verr[2] = {0.1, 0.2};
  std::int64_t k = 0;
  for (auto _ : state) {
    const double t = 3.0 + 0.25 / 64 * static_cast<double>(k++ % 384000);
    if constexpr (Which == 0) env(t, th, err, verr, 0.0);
    if constexpr (Which == 1) tail(t, th, err, verr, 0.0);
    if constexpr (Which == 2) decay(t, th, err, verr, 0.0);
    benchmark::DoNotOptimize(err);
  }
}
BENCHMARK_TEMPLATE(BM_OneCheck, 0);
BENCHMARK_TEMPLATE(BM_OneCheck, 1);
BENCHMARK_TEMPLATE(BM_OneCheck, 2);
}  // namespace
