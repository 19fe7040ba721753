// Simulator cost: ns per simulated step (continuous) or per sample event (sampled), one case,
// one core. Counters: steps/s and the bytes of state one case holds (history ring + loop).
#include <benchmark/benchmark.h>

#include <Eigen/Dense>

#include "sim/simulate.h"

namespace {

// Example 3.2 generalised to n channels: H̄ = 2 I, D = 1, D_i^in from .5 to 1, ΔD = ρ sin t.
esv::CampaignSpec continuous_spec(int n, double horizon) {
  esv::CampaignSpec s;
  s.plant.n = n;
  s.plant.H_bar = 2.0 * Eigen::MatrixXd::Identity(n, n);
  s.plant.output_delay = 1.0;
  s.plant.input_delays = Eigen::VectorXd::LinSpaced(n, 0.5, 1.0);
  s.plant.mu = 0.005;
  s.algorithm.dither = esv::Dither::Sine;
  s.algorithm.gains = Eigen::VectorXd::Constant(n, -0.003);
  s.algorithm.amplitudes = Eigen::VectorXd::Constant(n, 0.3);
  s.algorithm.epsilon = 0.25;
  s.guarantee.theorem = esv::Theorem::Theorem1;
  s.simulation.horizon = horizon;
  s.simulation.theta_star = Eigen::VectorXd::Zero(n);
  s.simulation.theta_hat0 = Eigen::VectorXd::Constant(n, 0.5);
  s.simulation.delay.kind = esv::DelayProfileKind::Sine;
  return s;
}

// Example 4.2: sampled-data, n = 2, D = 2, ε = .1 (samples every .025 s).
esv::CampaignSpec sampled_spec(int n, double horizon) {
  esv::CampaignSpec s = continuous_spec(n, horizon);
  s.plant.output_delay = 0.0;
  s.plant.mu = 0.0;
  s.plant.input_delays = Eigen::VectorXd::LinSpaced(n, 2.0, 2.5);
  s.algorithm.dither = esv::Dither::Square;
  s.algorithm.gains = Eigen::VectorXd::Constant(n, -0.01);
  s.algorithm.amplitudes = Eigen::VectorXd::Constant(n, 0.2);
  s.algorithm.epsilon = 0.1;
  s.guarantee.theorem = esv::Theorem::Theorem2;
  s.simulation.delay.kind = esv::DelayProfileKind::None;
  return s;
}

void run(benchmark::State& state, const esv::CampaignSpec& spec, bool dynamic = false) {
  const esv::LoopSpec loop = esv::make_loop_spec(spec, *spec.algorithm.epsilon);
  const esv::Case c = esv::nominal_case(spec);
  std::int64_t steps = 0;
  std::size_t bytes = 0;
  for (auto _ : state) {
    const esv::SimResult r = dynamic ? esv::simulate_dynamic(loop, c) : esv::simulate(loop, c);
    benchmark::DoNotOptimize(r.time);
    steps += r.steps;
    bytes = r.state_bytes;
  }
  state.counters["ns_per_step"] = benchmark::Counter(
      static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["state_bytes"] = static_cast<double>(bytes);
}

void BM_SimContinuous(benchmark::State& state) {
  run(state, continuous_spec(static_cast<int>(state.range(0)), 200.0));
}
BENCHMARK(BM_SimContinuous)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);

// n = 8: the largest fixed-size loop; n = 12: the run-time-n loop (n > kMaxSimDimension).
void BM_SimContinuousLarge(benchmark::State& state) {
  run(state, continuous_spec(static_cast<int>(state.range(0)), 50.0));
}
BENCHMARK(BM_SimContinuousLarge)->Arg(8)->Arg(12)->Unit(benchmark::kMillisecond);

// The run-time-n loop forced at n <= 8: its cost against the fixed-size loop of the same n.
void BM_SimContinuousDynamic(benchmark::State& state) {
  run(state, continuous_spec(static_cast<int>(state.range(0)), 50.0), true);
}
BENCHMARK(BM_SimContinuousDynamic)->Arg(4)->Arg(8)->Arg(12)->Unit(benchmark::kMillisecond);

void BM_SimSampled(benchmark::State& state) {
  run(state, sampled_spec(static_cast<int>(state.range(0)), 2000.0));
}
BENCHMARK(BM_SimSampled)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);

}  // namespace
