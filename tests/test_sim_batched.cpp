// The batched kernel against the scalar reference: every lane of simulate_batched() must show
// the same steps as simulate() on the same case, values within 1e-12 relative, on Example 3.2,
// Example 3.3, Example 3.1 (Corollary 2), a sampled-data example (4.2) and mixed ΔD kinds, for
// both instruction-set paths. One test proves the comparison catches a 1e-9 difference.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "esv_source_dir.h"
#include "io/campaign_file.h"
#include "sim/batched_simulate.h"
#include "sim/simulate.h"
#include "sim/work_estimate.h"
#include "sim_test_cases.h"
#include "test_kernels.h"

namespace {

constexpr double kRelTol = 1e-12;

// Every step of one case (test only).
struct Recorder {
  static constexpr bool needs_output = true;
  std::vector<double> t, theta_hat, theta_err, vartheta_err, y;
  void operator()(const esv::StepView& s) {
    t.push_back(s.t);
    theta_hat.insert(theta_hat.end(), s.theta_hat.begin(), s.theta_hat.end());
    theta_err.insert(theta_err.end(), s.theta_err.begin(), s.theta_err.end());
    vartheta_err.insert(vartheta_err.end(), s.vartheta_err.begin(), s.vartheta_err.end());
    y.push_back(s.y);
  }
};

// Cases that differ in everything a lane owns: θ*, Q*, H (symmetric ΔH), θ̂0, ΔD(t).
std::vector<esv::Case> lane_cases(const esv::CampaignSpec& spec, int count) {
  const esv::Case base = esv::nominal_case(spec);
  const auto n = base.theta_star.size();
  std::vector<esv::Case> cases;
  for (int c = 0; c < count; ++c) {
    esv::Case k = base;
    k.id = c;
    const double u = (c + 1.0) / (count + 1.0);
    for (Eigen::Index i = 0; i < n; ++i) {
      k.theta_star(i) += 0.2 * (u - 0.5) * (i % 2 ? -1.0 : 1.0);
      k.theta_hat0(i) += 0.1 * std::sin(3.0 * c + static_cast<double>(i));
    }
    k.Q_star += 0.05 * c;
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j) k.H(i, j) += 0.02 * u * (i == j ? 1.0 : 0.5);
    if (k.delay.kind != esv::DelayProfileKind::None) {
      k.delay.amplitude = 1.0 - 0.15 * c;
      k.delay.nu = 1.0 + 0.3 * c;
      k.delay.phi = 0.7 * c;
    }
    cases.push_back(k);
  }
  return cases;
}

struct Mismatch {
  double worst = 0.0;  // largest relative difference seen
  std::string where;
};

// Largest difference of b against the reference a, relative to the size of what the step
// computes with: θ̂, θ̃, ϑ̃ against max(|θ̂(t)|_inf, a) (the plant sees θ̂ + U^T S, so the dither
// amplitude a is the floor of the scale rounding acts on; θ̂ itself crosses zero); y against
// |y(t)|, at least 1e-3 of the run's largest |y|.
Mismatch compare(const Recorder& a, const Recorder& b, int n, double amplitude) {
  Mismatch m;
  REQUIRE(a.t.size() == b.t.size());
  double y_scale = 0;
  for (double y : a.y) y_scale = std::max(y_scale, std::abs(y));
  for (std::size_t k = 0; k < a.t.size(); ++k) {
    REQUIRE(a.t[k] == b.t[k]);
    double size = amplitude, diff = 0;
    for (int i = 0; i < n; ++i) {
      const std::size_t at = k * static_cast<std::size_t>(n) + static_cast<std::size_t>(i);
      size = std::max(size, std::abs(a.theta_hat[at]));
      diff = std::max({diff, std::abs(a.theta_hat[at] - b.theta_hat[at]),
                       std::abs(a.theta_err[at] - b.theta_err[at]),
                       std::abs(a.vartheta_err[at] - b.vartheta_err[at])});
    }
    double rel = diff / size;
    const double y_size = std::max(std::abs(a.y[k]), 1e-3 * y_scale);
    rel = std::max(rel, std::abs(a.y[k] - b.y[k]) / y_size);
    if (!(rel <= m.worst)) {
      m.worst = rel;
      m.where = "step " + std::to_string(k) + " t = " + std::to_string(a.t[k]) + " y " +
                std::to_string(a.y[k]);
    }
  }
  return m;
}

// Runs the cases through simulate() one by one and through simulate_batched(); returns the
// worst lane's mismatch and checks the results match.
double worst_lane(const esv::LoopSpec& loop, const std::vector<esv::Case>& cases,
                  const esv::BatchedKernel* isa) {
  INFO("kernel " << isa->name);
  std::vector<Recorder> scalar(cases.size()), batched(cases.size());
  std::vector<esv::SimResult> ref;
  for (std::size_t c = 0; c < cases.size(); ++c)
    ref.push_back(esv::simulate(loop, cases[c], scalar[c]));
  const auto got = esv::simulate_batched(loop, std::span<const esv::Case>(cases),
                                         std::span<Recorder>(batched), isa);
  REQUIRE(got.size() == cases.size());
  double worst = 0;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    INFO("case " << c);
    CHECK(got[c].status == ref[c].status);
    CHECK(got[c].steps == ref[c].steps);
    CHECK(got[c].time == ref[c].time);
    const Mismatch m =
        compare(scalar[c], batched[c], loop.n, loop.amplitudes.cwiseAbs().minCoeff());
    INFO(m.where << ": relative difference " << m.worst);
    CHECK(m.worst <= kRelTol);
    worst = std::max(worst, m.worst);
  }
  return worst;
}

std::vector<const esv::BatchedKernel*> isas() { return esv::test::test_kernels(); }

// Example 3.2 grown to n = 3 (continuous, sine dither) with the given input delays.
esv::CampaignSpec example_3_2_n3(double horizon, const Eigen::Vector3d& input_delays) {
  esv::CampaignSpec c = esv::test::example_3_2(horizon);
  c.plant.n = 3;
  c.plant.H_bar = Eigen::Matrix3d{{3.0, 0.5, 0.2}, {0.5, 2.0, 0.1}, {0.2, 0.1, 1.5}};
  c.plant.input_delays = input_delays;
  c.algorithm.gains = Eigen::Vector3d::Constant(-0.003);
  c.algorithm.amplitudes = Eigen::Vector3d(0.3, 0.25, 0.2);
  c.simulation.theta_star = Eigen::Vector3d(0.1, -0.1, 0.2);
  c.simulation.theta_hat0 = Eigen::Vector3d(0.5, -0.5, 0.3);
  return c;
}

}  // namespace

TEST_CASE("batched continuous loop matches simulate() lane by lane: Example 3.2 file",
          "[sim][batched]") {
  esv::CampaignSpec spec =
      esv::load_campaign(std::string(ESV_SOURCE_DIR "/campaigns/paper/ex3_2_theorem1.toml"));
  spec.simulation.horizon = 40.0;
  const esv::LoopSpec loop = esv::make_loop_spec(spec, *spec.algorithm.epsilon);
  const auto cases = lane_cases(spec, 11);  // one full batch and a partial one
  for (const auto isa : isas()) worst_lane(loop, cases, isa);
}

TEST_CASE("batched continuous loop matches simulate(): Example 3.3 and Corollary 2",
          "[sim][batched]") {
  for (const auto& spec : {esv::test::example_3_3(30.0), esv::test::example_3_1(30.0)}) {
    INFO(spec.source_file);
    const esv::LoopSpec loop = esv::make_loop_spec(spec, *spec.algorithm.epsilon);
    const auto cases = lane_cases(spec, 8);
    for (const auto isa : isas()) worst_lane(loop, cases, isa);
  }
}

TEST_CASE("batched continuous loop: mixed ΔD kinds use the per-lane profiles", "[sim][batched]") {
  esv::CampaignSpec spec = esv::test::example_3_2(30.0);
  const esv::LoopSpec loop = esv::make_loop_spec(spec, *spec.algorithm.epsilon);
  auto cases = lane_cases(spec, 6);
  cases[1].delay.kind = esv::DelayProfileKind::Square;
  cases[2].delay.kind = esv::DelayProfileKind::Switching;
  cases[2].delay.min_dwell = 0.3;
  cases[2].delay.max_dwell = 0.9;
  cases[2].delay.seed = 7;
  cases[3].delay.kind = esv::DelayProfileKind::Constant;
  cases[4].delay.kind = esv::DelayProfileKind::None;
  for (const auto isa : isas()) worst_lane(loop, cases, isa);
  // Sine-like kinds only (constant, none, sine): the rotation path.
  cases.erase(cases.begin() + 1, cases.begin() + 3);
  for (const auto isa : isas()) worst_lane(loop, cases, isa);
  // No sine lane (constant, none): ΔD held, its lag rotation taken once; a class of its own.
  std::vector<esv::Case> held;
  for (const auto& c : cases)
    if (c.delay.kind != esv::DelayProfileKind::Sine) held.push_back(c);
  REQUIRE(held.size() == 2);
  for (const auto isa : isas()) worst_lane(loop, held, isa);
  const esv::Case& sine = cases[0];
  REQUIRE(sine.delay.kind == esv::DelayProfileKind::Sine);
  CHECK(esv::batched_kernel_class(loop, held[0]) == esv::batched_kernel_class(loop, held[1]));
  CHECK(esv::batched_kernel_class(loop, held[0]) != esv::batched_kernel_class(loop, sine));
  esv::Case square = sine;
  square.delay.kind = esv::DelayProfileKind::Square;
  CHECK(esv::batched_kernel_class(loop, held[0]) != esv::batched_kernel_class(loop, square));
  CHECK(esv::batched_kernel_class(loop, sine) != esv::batched_kernel_class(loop, square));
}

TEST_CASE(
    "batched continuous loop: channels share y(t - D_j^in) where input delays differ by whole "
    "half steps",
    "[sim][batched]") {
  // The shared path (one output evaluation per stage, the other channels reading it later) and
  // the per-channel one must both give simulate()'s lanes: a lag off by one half step, or the
  // wrong first channel, moves y_j by ~ω a dt/2 and fails the 1e-12 comparison.
  esv::CampaignSpec spec = esv::test::example_3_2(20.0);
  const auto run = [&](const Eigen::Vector2d& delays) {
    spec.plant.input_delays = delays;
    const esv::LoopSpec loop = esv::make_loop_spec(spec, *spec.algorithm.epsilon);
    auto cases = lane_cases(spec, 6);
    cases[1].delay.kind = esv::DelayProfileKind::Square;
    cases[1].delay.nu = 4.0;
    cases[3].delay.kind = esv::DelayProfileKind::None;
    for (const auto isa : isas()) worst_lane(loop, cases, isa);
    return esv::shared_output(loop);
  };
  const double dt = esv::make_loop_spec(spec, *spec.algorithm.epsilon).dt;
  {
    const auto plan = run(Eigen::Vector2d(0.5, 1.0));  // the file's: 0.5 s = 512 half steps
    CHECK(plan.shared);
    CHECK(plan.first == 0);
    CHECK(plan.lag == std::vector<std::int64_t>{0, std::llround(1.0 / dt)});
    // The work estimate counts the ring: 513 half steps of y, a power of two, per lane.
    const esv::LoopSpec loop = esv::make_loop_spec(spec, *spec.algorithm.epsilon);
    CHECK(esv::estimate_case_work(loop).outputs_bytes == 1024 * sizeof(double));
  }
  {
    const auto plan = run(Eigen::Vector2d(1.0, 0.5));  // the first channel is the later one
    CHECK(plan.shared);
    CHECK(plan.first == 1);
    CHECK(plan.lag == std::vector<std::int64_t>{std::llround(1.0 / dt), 0});
  }
  {
    const auto plan = run(Eigen::Vector2d(0.7, 0.7));  // equal delays: lag 0
    CHECK(plan.shared);
    CHECK(plan.lag == std::vector<std::int64_t>{0, 0});
  }
  CHECK_FALSE(run(Eigen::Vector2d(0.5, 1.0 + dt / 3)).shared);  // each channel its own
  // n = 3 with a wide and a narrow lag.
  esv::CampaignSpec c = example_3_2_n3(12.0, Eigen::Vector3d(0.75, 0.5, 0.5));
  const double dt3 = esv::make_loop_spec(c, *c.algorithm.epsilon).dt;  // ε/192: not binary
  c.plant.input_delays(2) += 0.5 * dt3;                                // one half step
  const esv::LoopSpec loop3 = esv::make_loop_spec(c, *c.algorithm.epsilon);
  const auto plan3 = esv::shared_output(loop3);
  REQUIRE(plan3.shared);
  CHECK(plan3.first == 1);
  CHECK(plan3.lag[2] == 1);
  for (const auto isa : isas()) worst_lane(loop3, lane_cases(c, 5), isa);
}

// Square and switching ΔD lanes, each with its own jump times: ν, φ, amplitude per lane
// (lane_cases) and, for switching, seed, dwell range and level mode.
std::vector<esv::Case> jump_cases(const esv::CampaignSpec& spec, int count) {
  auto cases = lane_cases(spec, count);
  for (int c = 0; c < count; ++c) {
    esv::DelayProfileSpec& d = cases[static_cast<std::size_t>(c)].delay;
    d.nu = 3.0 + 1.7 * c;  // square: a jump every π/ν ≈ 0.2 .. 1 s
    if (c % 2) {
      d.kind = esv::DelayProfileKind::Switching;
      d.min_dwell = c % 3 ? 0.0 : 0.2;  // 0: one step, the shortest dwell allowed
      d.max_dwell = 0.3 + 0.1 * c;
      d.seed = 11u + static_cast<unsigned>(c);
      d.levels = c % 4 == 1 ? esv::SwitchingLevels::Extremes : esv::SwitchingLevels::Interval;
    } else {
      d.kind = esv::DelayProfileKind::Square;
    }
  }
  return cases;
}

TEST_CASE("batched continuous loop: square and switching ΔD on the lanes match simulate()",
          "[sim][batched]") {
  esv::CampaignSpec large = esv::test::example_3_2(25.0);
  large.plant.mu = 0.02;  // larger jumps of ΔD, the full lagged sincos, and ρ/dt > 2
  for (const auto& spec : {esv::test::example_3_2(25.0), esv::test::example_3_3(25.0), large}) {
    INFO(spec.source_file << " mu " << spec.plant.mu);
    const esv::LoopSpec loop = esv::make_loop_spec(spec, *spec.algorithm.epsilon);
    auto cases = jump_cases(spec, 11);  // a full batch and a partial one
    for (const auto isa : isas()) worst_lane(loop, cases, isa);
    // Square only, and with none/constant lanes in the batch (held values, no jumps).
    for (auto& c : cases) c.delay.kind = esv::DelayProfileKind::Square;
    cases[3].delay.kind = esv::DelayProfileKind::None;
    cases[4].delay.kind = esv::DelayProfileKind::Constant;
    for (const auto isa : isas()) worst_lane(loop, cases, isa);
  }
}

TEST_CASE("batched continuous loop: several jumps in one step match simulate()", "[sim][batched]") {
  // Square ΔD faster than the step: 2-3 jumps per step (several rounds of jump_integral) and ~12
  // (more than StepJumps keeps per channel: the step is cut instead, the lane on its own, the
  // profile asked directly), beside slow square lanes (one jump: one round) in the same batch.
  const esv::CampaignSpec spec = esv::test::example_3_2(6.0);
  const esv::LoopSpec loop = esv::make_loop_spec(spec, *spec.algorithm.epsilon);
  auto cases = jump_cases(spec, 8);
  const double pi = 3.14159265358979323846;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    esv::DelayProfileSpec& d = cases[c].delay;
    d.kind = esv::DelayProfileKind::Square;
    if (c % 4 == 1) d.nu = pi / (loop.dt / 2.6);  // half period dt/2.6
    if (c % 4 == 3) d.nu = pi / (loop.dt / 12.3);
  }
  for (const auto isa : isas()) worst_lane(loop, cases, isa);
}

TEST_CASE("batched continuous loop: cut steps at coarse steps match simulate()", "[sim][batched]") {
  // Jumps in most steps (jump_integral) at 8 steps per period (the campaigns' "auto" step) and at
  // 4 with a large ρ (μ = 0.08: the lagged dither by full sines, not the small rotation); the
  // first breakpoints there are cut with channel_at's full sines (2π (dt + ρ)/ε exceeds
  // kCutRotation), not the small rotations from the step's end of 64 steps per period. Against
  // simulate(), 1e-12.
  for (const int steps : {8, 4}) {
    INFO("steps per period " << steps);
    esv::CampaignSpec spec = esv::test::example_3_2(40.0);
    spec.simulation.steps_per_period = steps;
    if (steps == 4) spec.plant.mu = 0.08;
    const esv::LoopSpec loop = esv::make_loop_spec(spec, *spec.algorithm.epsilon);
    auto cases = jump_cases(spec, 6);
    for (std::size_t c = 0; c < cases.size(); ++c) cases[c].delay.nu = 20.0 + 7.0 * c;
    for (const auto isa : isas()) worst_lane(loop, cases, isa);
  }
}

TEST_CASE("batched continuous loop: a square/switching lane's bits do not depend on its mates",
          "[sim][batched]") {
  // Within one kernel class (batched_kernel_class) the held ΔD values and the per-lane cuts are
  // the lane's own: the same case alone, beside others, in another lane gives the same bits.
  const esv::CampaignSpec spec = esv::test::example_3_2(15.0);
  const esv::LoopSpec loop = esv::make_loop_spec(spec, *spec.algorithm.epsilon);
  const auto all = jump_cases(spec, 8);
  REQUIRE(esv::batched_kernel_class(loop, all[3]) == esv::batched_kernel_class(loop, all[4]));
  for (const esv::BatchedKernel* kernel : isas()) {
    INFO("kernel " << kernel->name);
    auto run = [&](const std::vector<esv::Case>& cases) {
      std::vector<Recorder> rec(cases.size());
      esv::simulate_batched(loop, std::span<const esv::Case>(cases), std::span<Recorder>(rec),
                            kernel);
      return rec;
    };
    const auto full = run(all);
    const auto alone = run({all[3]});
    const auto pair = run({all[6], all[3]});
    // A mate with several jumps per step: jump_integral takes more rounds than all[3] needs.
    // Checked by mutation: with the rounds past a lane's own jumps added instead of masked off,
    // this fails (beside_fast differs). Earlier, with the cut path chosen per batch and one path
    // scaled by 1 + 1e-13, it failed too (3696 values), and at 1 + 1e-14 every bit of θ̂ stayed
    // the same (a step's integral is ~1e-5 of θ̂): it catches path differences of 1e-13 and more.
    esv::Case fast = all[2];
    fast.delay.kind = esv::DelayProfileKind::Square;
    fast.delay.nu = 3.14159265358979323846 / (loop.dt / 2.6);
    REQUIRE(esv::batched_kernel_class(loop, fast) == esv::batched_kernel_class(loop, all[3]));
    const auto beside_fast = run({fast, all[3]});
    for (const auto* other : {&alone[0], &pair[1], &beside_fast[1]}) {
      CHECK(other->t == full[3].t);
      CHECK(other->theta_hat == full[3].theta_hat);
      CHECK(other->y == full[3].y);
    }
  }
}

// The cuts at the jumps are what keeps the scheme's order: with them the error at dt against a
// fine run falls by well over the factor 2 of a first-order scheme when dt halves (Simpson
// across a jump of dθ̂/dt is first order, and the jumps dominate the error then).
TEST_CASE("batched continuous loop: jump cuts keep the order on a square ΔD", "[sim][batched]") {
  esv::CampaignSpec spec = esv::test::example_3_2(12.0);
  spec.plant.mu = 0.02;
  spec.algorithm.gains = Eigen::Vector2d(-0.03, -0.03);  // a larger dθ̂/dt, and its jumps
  auto cases = jump_cases(spec, 2);
  cases[1].delay.kind = esv::DelayProfileKind::Square;
  cases[1].delay.phi = 0.4;
  auto final_theta = [&](double dt) {
    spec.simulation.dt = dt;
    const esv::LoopSpec loop = esv::make_loop_spec(spec, *spec.algorithm.epsilon);
    std::vector<Recorder> rec(cases.size());
    esv::simulate_batched(loop, std::span<const esv::Case>(cases), std::span<Recorder>(rec));
    std::vector<double> out;
    for (const auto& r : rec) out.insert(out.end(), r.theta_hat.end() - 2, r.theta_hat.end());
    return out;
  };
  const double dt = 0.25 / 16;
  const auto coarse = final_theta(dt), half = final_theta(dt / 2), fine = final_theta(dt / 16);
  for (std::size_t i = 0; i < coarse.size(); ++i) {
    const double e1 = std::abs(coarse[i] - fine[i]), e2 = std::abs(half[i] - fine[i]);
    INFO("component " << i << ": error " << e1 << " at dt, " << e2 << " at dt/2");
    CHECK(e1 > 0.0);
    CHECK(e2 * 6.0 < e1);
  }
}

TEST_CASE("batched sampled loop matches simulate(): Example 4.2", "[sim][batched]") {
  esv::CampaignSpec spec = esv::test::example_4_2(200.0);
  spec.plant.input_delays = Eigen::Vector2d(2.0, 2.4);  // distinct lags and update offsets
  const esv::LoopSpec loop = esv::make_loop_spec(spec, *spec.algorithm.epsilon);
  const auto cases = lane_cases(spec, 9);
  for (const auto isa : isas()) worst_lane(loop, cases, isa);
}

TEST_CASE("batched loops: a diverging lane stops alone, as in simulate()", "[sim][batched]") {
  for (auto spec : {esv::test::example_3_2(80.0), esv::test::example_4_2(80.0)}) {
    INFO(spec.source_file);
    spec.simulation.blowup = 2.0;
    const esv::LoopSpec loop = esv::make_loop_spec(spec, *spec.algorithm.epsilon);
    auto cases = lane_cases(spec, 5);
    cases[2].H = -cases[2].H;  // k_i h_i > 0: θ̂ runs away from θ*
    cases[2].theta_hat0 = Eigen::Vector2d(1.2, 1.2);
    std::vector<esv::SimResult> ref;
    for (const auto& c : cases) ref.push_back(esv::simulate(loop, c));
    REQUIRE(ref[2].status == esv::SimStatus::Diverged);
    REQUIRE(ref[0].status == esv::SimStatus::Completed);
    for (const auto isa : isas()) {
      const auto got = esv::simulate_batched(loop, std::span<const esv::Case>(cases), isa);
      for (std::size_t c = 0; c < cases.size(); ++c) {
        CHECK(got[c].status == ref[c].status);
        CHECK(got[c].steps == ref[c].steps);
        CHECK(got[c].time == ref[c].time);
      }
      worst_lane(loop, cases, isa);
    }
  }
}

TEST_CASE("batched comparison catches a 1e-9 difference in one lane", "[sim][batched]") {
  const esv::CampaignSpec spec = esv::test::example_3_2(20.0);
  const esv::LoopSpec loop = esv::make_loop_spec(spec, *spec.algorithm.epsilon);
  auto cases = lane_cases(spec, 4);
  std::vector<Recorder> scalar(cases.size()), batched(cases.size());
  for (std::size_t c = 0; c < cases.size(); ++c) esv::simulate(loop, cases[c], scalar[c]);
  cases[3].theta_hat0(1) *= 1.0 + 1e-9;
  esv::simulate_batched(loop, std::span<const esv::Case>(cases), std::span<Recorder>(batched));
  CHECK(compare(scalar[0], batched[0], 2, 0.3).worst <= kRelTol);
  CHECK(compare(scalar[3], batched[3], 2, 0.3).worst > kRelTol);
}

TEST_CASE("batched: the bare kernel gives the observed kernel's results", "[sim][batched]") {
  const esv::CampaignSpec spec = esv::test::example_3_3(20.0);
  const esv::LoopSpec loop = esv::make_loop_spec(spec, *spec.algorithm.epsilon);
  const auto cases = lane_cases(spec, 3);
  const auto bare = esv::simulate_batched(loop, std::span<const esv::Case>(cases));
  std::vector<Recorder> rec(cases.size());
  const auto seen =
      esv::simulate_batched(loop, std::span<const esv::Case>(cases), std::span<Recorder>(rec));
  for (std::size_t c = 0; c < cases.size(); ++c) {
    CHECK(bare[c].steps == seen[c].steps);
    CHECK(bare[c].time == seen[c].time);
    CHECK(rec[c].t.size() > 0);
  }
}

TEST_CASE("batched loops match simulate() at n = 3 (continuous and sampled)", "[sim][batched]") {
  const esv::CampaignSpec c = example_3_2_n3(15.0, Eigen::Vector3d(0.5, 0.8, 1.0));
  esv::CampaignSpec s = esv::test::example_4_2(100.0);
  s.plant.n = 3;
  s.plant.H_bar = c.plant.H_bar;
  s.plant.input_delays = Eigen::Vector3d(2.0, 2.2, 2.45);
  s.algorithm.gains = Eigen::Vector3d::Constant(-0.01);
  s.algorithm.amplitudes = Eigen::Vector3d::Constant(0.2);
  s.simulation.theta_star = c.simulation.theta_star;
  s.simulation.theta_hat0 = c.simulation.theta_hat0;
  for (const auto& spec : {c, s}) {
    INFO(spec.source_file);
    const esv::LoopSpec loop = esv::make_loop_spec(spec, *spec.algorithm.epsilon);
    const auto cases = lane_cases(spec, 8);
    for (const auto isa : isas()) worst_lane(loop, cases, isa);
  }
}

// The worst-case search's ΔD families on the lanes (search/parameter_space.h): multisine
// (continuous: each term rotated as a sine profile) and pieces (bangbang and switching: held
// between jumps, as square and switching).
std::vector<esv::Case> multisine_cases(const esv::CampaignSpec& spec, int count) {
  auto cases = lane_cases(spec, count);
  for (int c = 0; c < count; ++c) {
    esv::DelayProfileSpec& d = cases[static_cast<std::size_t>(c)].delay;
    d.kind = esv::DelayProfileKind::MultiSine;
    d.amplitude = 1.0;
    const int terms = c == 1 ? 1 : c == 2 ? 5 : 3;  // lanes with fewer terms than their mates
    d.frequencies.clear(), d.phases.clear(), d.coefficients.clear();
    double sum = 0.0;
    for (int k = 0; k < terms; ++k) {
      d.frequencies.push_back(0.7 + 9.1 * k + 1.3 * c);  // up to ~ω_1 = 25 rad/s and beyond
      d.phases.push_back(0.4 * c + 1.1 * k);
      d.coefficients.push_back((k % 2 ? -1.0 : 1.0) * (0.5 + 0.1 * c) / (k + 1.0));
      sum += std::abs(d.coefficients.back());
    }
    if (sum > 1.0)
      for (double& x : d.coefficients) x /= sum;
  }
  return cases;
}

std::vector<esv::Case> pieces_cases(const esv::CampaignSpec& spec, double dt, int count) {
  auto cases = lane_cases(spec, count);
  for (int c = 0; c < count; ++c) {
    esv::DelayProfileSpec& d = cases[static_cast<std::size_t>(c)].delay;
    d.kind = esv::DelayProfileKind::Pieces;
    d.amplitude = 1.0;
    if (c % 2) {  // bangbang: ±1, duty and phase per lane; some faster than the step
      d.period = c % 4 == 1 ? 2.7 * dt : 0.9 + 0.4 * c;
      d.phi = 0.3 * c;
      d.breaks = {0.0, 0.05 + 0.09 * c};
      d.piece_levels = {1.0, -1.0};
    } else {  // switching: free levels held for a period longer than the horizon
      d.period = 2.0 * spec.simulation.horizon;
      d.phi = 0.0;
      d.breaks = {0.0, 0.013 + 0.01 * c, 0.21, 0.37};
      d.piece_levels = {0.3 - 0.1 * c, -0.8, 1.0, -0.09 * c};
    }
  }
  return cases;
}

TEST_CASE("batched continuous loop: the search's multisine and pieces ΔD match simulate()",
          "[sim][batched]") {
  esv::CampaignSpec large = esv::test::example_3_2(20.0);
  large.plant.mu = 0.02;  // the full lagged sincos instead of the small rotation
  for (const auto& spec : {esv::test::example_3_2(20.0), esv::test::example_3_3(20.0), large}) {
    INFO(spec.source_file << " mu " << spec.plant.mu);
    const esv::LoopSpec loop = esv::make_loop_spec(spec, *spec.algorithm.epsilon);
    const auto multi = multisine_cases(spec, 11);  // a full batch and a partial one
    const auto pieces = pieces_cases(spec, loop.dt, 11);
    for (const auto isa : isas()) {
      worst_lane(loop, multi, isa);
      worst_lane(loop, pieces, isa);
    }
    // Their classes: multisine its own (continuous, term by term), pieces the held-with-jumps
    // one of square and switching.
    esv::Case sine = multi[0], square = multi[0];
    sine.delay.kind = esv::DelayProfileKind::Sine;
    square.delay.kind = esv::DelayProfileKind::Square;
    CHECK(esv::batched_kernel_class(loop, multi[0]) == esv::batched_kernel_class(loop, multi[2]));
    CHECK(esv::batched_kernel_class(loop, multi[0]) != esv::batched_kernel_class(loop, sine));
    CHECK(esv::batched_kernel_class(loop, multi[0]) != esv::batched_kernel_class(loop, pieces[0]));
    CHECK(esv::batched_kernel_class(loop, pieces[0]) == esv::batched_kernel_class(loop, square));
    CHECK(esv::batched_kernel_class(loop, pieces[0]) == esv::batched_kernel_class(loop, pieces[1]));
    // A batch of every kind (per-lane profiles): still simulate()'s.
    std::vector<esv::Case> mixed = {multi[0], pieces[1], sine, pieces[2], multi[2], square};
    for (const auto isa : isas()) worst_lane(loop, mixed, isa);
  }
}

TEST_CASE("batched continuous loop: a multisine lane's bits do not depend on its mates",
          "[sim][batched]") {
  // Mates with more terms (added as ±0 past a lane's own) leave the lane's bits as they are.
  const esv::CampaignSpec spec = esv::test::example_3_2(10.0);
  const esv::LoopSpec loop = esv::make_loop_spec(spec, *spec.algorithm.epsilon);
  const auto all = multisine_cases(spec, 8);
  for (const esv::BatchedKernel* kernel : isas()) {
    INFO("kernel " << kernel->name);
    auto run = [&](const std::vector<esv::Case>& cases) {
      std::vector<Recorder> rec(cases.size());
      esv::simulate_batched(loop, std::span<const esv::Case>(cases), std::span<Recorder>(rec),
                            kernel);
      return rec;
    };
    const auto full = run(all);
    for (const std::size_t c : {std::size_t{1}, std::size_t{3}}) {
      const auto alone = run({all[c]});
      const auto pair = run({all[2], all[c]});  // all[2] has 5 terms
      for (const auto* other : {&alone[0], &pair[1]}) {
        CHECK(other->t == full[c].t);
        CHECK(other->theta_hat == full[c].theta_hat);
        CHECK(other->y == full[c].y);
      }
    }
  }
}
