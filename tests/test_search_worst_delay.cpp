// engine/search/linear_response.h and worst_delay.h: the pulse responses superpose to the full
// loop's response, a deliberately wrong kernel is caught, a 1-D loop's worst offset matches its
// closed form, ΔD* lies in the assumed set and the bracket holds what the full loop reaches.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/delay_profile.h"
#include "esv_source_dir.h"
#include "io/campaign_file.h"
#include "judge/evaluate_case.h"
#include "search/linear_response.h"
#include "search/parameter_space.h"
#include "search/worst_delay.h"
#include "sim/loop_spec.h"
#include "sim/simulate.h"

using namespace esv;

namespace {

// Example 3.2's file with ten times its gains (time constant ~17 s instead of ~170 s), a 300 s
// horizon and 16 steps per dither period: the kernel's physics at a unit test's cost. (Its
// guarantee is infeasible at ε = 0.25; the loop alone is what these tests need.)
std::string fast_campaign(const std::string& from, const std::string& tag,
                          const std::vector<std::pair<std::string, std::string>>& lines) {
  std::ifstream in(std::string(ESV_SOURCE_DIR) + "/campaigns/paper/" + from + ".toml");
  std::string text, line;
  while (std::getline(in, line)) {
    for (const auto& [key, value] : lines)
      if (line.rfind(key + " =", 0) == 0) line = key + " = " + value;
    text += line + "\n";
  }
  const auto path = std::filesystem::temp_directory_path() /
                    ("esv_worst_delay_" + tag + "_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(path) << text;
  return path.string();
}

LoopSpec fast_loop_2d() {
  const std::string file = fast_campaign(
      "ex3_2_theorem1", "2d",
      {{"gains", "[-0.03, -0.03]"}, {"horizon", "300.0"}, {"steps_per_period", "16"}});
  const CampaignSpec spec = load_campaign(file);
  std::filesystem::remove(file);
  return make_loop_spec(spec, 0.25);
}

Case centred_nominal(const LoopSpec& loop, const std::string& from) {
  (void)loop;
  const CampaignSpec spec =
      load_campaign(std::string(ESV_SOURCE_DIR) + "/campaigns/paper/" + from + ".toml");
  Case c = nominal_case(spec);
  c.theta_hat0 = c.theta_star;
  return c;
}

// ϑ̃ over the last whole period of the full loop with ΔD = d.
std::vector<double> last_period(const LoopSpec& loop, Case c, const DelayProfileSpec& d,
                                int phases) {
  c.delay = d;
  LastPeriodRecorder rec = last_period_recorder(loop, phases);
  REQUIRE(simulate(loop, c, rec).status == SimStatus::Completed);
  return rec.values;
}

// max_m |(full - base) - prediction| / max_m |prediction| for the periodic ΔD = amp·ρ·levels,
// the prediction from the kernel with its bins shifted by `shift` (0: the kernel as computed).
double superposition_error(const LoopSpec& loop, const Case& c, const LinearResponse& r,
                           const std::vector<double>& levels, double amp, int shift,
                           double* size = nullptr) {
  DelayProfileSpec d = periodic_bins_profile(r, levels);
  d.amplitude = amp;
  const std::vector<double> full = last_period(loop, c, d, r.phases);
  double err = 0.0, top = 0.0;
  for (int i = 0; i < r.n; ++i)
    for (int m = 0; m < r.phases; ++m) {
      double pred = 0.0;
      for (int j = 0; j < r.bins; ++j)
        pred += amp * levels[static_cast<std::size_t>(j)] * r.g(i, m, (j + shift) % r.bins);
      const double got = full[static_cast<std::size_t>(i * r.phases + m)] - r.at(r.base, i, m);
      err = std::max(err, std::abs(got - pred));
      top = std::max(top, std::abs(pred));
    }
  if (size) *size = top;
  return err / top;
}

}  // namespace

TEST_CASE("linear response: pulses superpose to the full loop's response (<= 1e-3)",
          "[search][worst_delay]") {
  const LoopSpec loop = fast_loop_2d();
  const Case c = centred_nominal(loop, "ex3_2_theorem1");
  LinearResponseSettings s;
  s.bins = 16;
  s.threads = 2;
  const LinearResponse r = compute_linear_response(loop, c, s);
  REQUIRE(r.phases == 32);  // n · steps_per_period steps per ε
  REQUIRE(r.simulations == 17);
  // The base is periodic where the kernel assumes it (centred start).
  for (double d : r.periodicity_defect) CHECK(d < 1e-5);
  // A random ±1 pattern on the bins at ρ / 512 (the full loop's second-order part then below
  // 1e-4 of the first).
  std::mt19937 gen(7);
  std::vector<double> levels(static_cast<std::size_t>(r.bins));
  for (double& v : levels) v = gen() % 2 ? 1.0 : -1.0;
  double size = 0.0;
  const double err = superposition_error(loop, c, r, levels, 1.0 / 512, 0, &size);
  CHECK(size > 1e-8);  // a response well above rounding
  CHECK(err <= 1e-3);
  // The check of the check: the same kernel with its bins shifted by one is caught.
  CHECK(superposition_error(loop, c, r, levels, 1.0 / 512, 1) > 1e-2);
  // Deterministic: the same sums for any thread count.
  s.threads = 1;
  const LinearResponse r1 = compute_linear_response(loop, c, s);
  CHECK(r1.l1 == r.l1);
  CHECK(r1.periodic == r.periodic);
}

TEST_CASE("linear response: a 1-D loop's worst averaged offset is 4 a ω ρ / (3π)",
          "[search][worst_delay]") {
  // θ̂' = k (2/a) sin(ωt) y(t - D_in), y = h/2 (θ(t - D - ΔD) - θ*)², D = D_in = 1 s, ε = 0.25 s:
  // ω D̄ = 16π. To first order in ΔD the measured output gains -h a² ω ΔD sin(2ω(t - D̄))/2,
  // which the demodulation averages to a bias -k h a ω <p ΔD>, p(s) = sin(ωs) sin(2ωs) (s the
  // profile time), against the loop's gain k h cos(ω D̄) = k h. The worst |ΔD| <= ρ is
  // ρ sign p = ρ sign cos(ωs) (p = 2 sin² cos: two switches per period) and offsets θ̃ by
  // a ω ρ <|p|> = 4 a ω ρ / (3π).
  const std::string file = fast_campaign("ex3_1_theorem1", "1d",
                                         {{"gains", "[-0.03]"},
                                          {"horizon", "300.0"},
                                          {"steps_per_period", "32"},
                                          {"input_delays", "[1.0]"},
                                          {"output_delay", "1.0"},
                                          {"epsilon", "0.25"},
                                          {"mu", "0.005"},
                                          {"amplitudes", "[0.3]"}});
  const CampaignSpec spec = load_campaign(file);
  std::filesystem::remove(file);
  const LoopSpec loop = make_loop_spec(spec, 0.25);
  Case c = nominal_case(spec);
  c.theta_hat0 = c.theta_star;
  LinearResponseSettings s;
  s.bins = 32;
  s.threads = 2;
  const LinearResponse r = compute_linear_response(loop, c, s);
  const double a = 0.3, omega = 2.0 * M_PI / 0.25, rho = loop.rho;
  const double closed = 4.0 * a * omega * rho / (3.0 * M_PI);
  // The kernel's averaged L1: mean over the period of Σ_j |g_j(m)| (the ripple averages out).
  double l1_mean = 0.0;
  for (int m = 0; m < r.phases; ++m) {
    double v = 0.0;
    for (int j = 0; j < r.bins; ++j) v += std::abs(r.g(0, m, j));
    l1_mean += v / r.phases;
  }
  CHECK(l1_mean == Approx(closed).epsilon(0.03));
  const DelayProfileSpec worst = worst_delay_profile(r, 0, worst_phase(r, 0), 1.0);
  CHECK(worst.breaks.size() == 2);
  // The full loop under ΔD*: its mean offset over the last period.
  const std::vector<double> v = last_period(loop, c, worst, r.phases);
  double mean = 0.0;
  for (double x : v) mean += x / static_cast<double>(v.size());
  CHECK(std::abs(mean) == Approx(closed).epsilon(0.03));
}

TEST_CASE("worst delay: ΔD* lies in the assumed set and the bracket holds the full loop",
          "[search][worst_delay]") {
  const CampaignSpec spec =
      load_campaign(std::string(ESV_SOURCE_DIR) + "/campaigns/paper/ex3_2_theorem1.toml");
  const CampaignContext ctx = prepare_campaign(spec);
  LinearResponseSettings s;
  s.threads = 2;  // 64 bins, as esv falsify
  const WorstDelayBracket b = worst_delay_bracket(ctx, nominal_case(ctx.spec), s, true, 8);
  REQUIRE(b.coordinates.size() == 2);
  for (const CoordinateBracket& cb : b.coordinates) {
    // |ΔD*| <= ρ: the profile's own bound, its values on a fine grid, and the theorem's test.
    DelayProfile p(cb.worst, ctx.loop.rho, ctx.loop.dt);
    CHECK(p.bound() <= ctx.loop.rho);
    for (double t = 0; t < 2.0; t += 1e-4) CHECK(std::abs(p(t)) <= ctx.loop.rho);
    Case inside = b.at;
    inside.delay = cb.worst;
    CHECK_FALSE(outside_theorem(ctx.spec, ctx.guarantee, inside, ctx.loop.rho, ctx.loop.horizon));
    // The bracket: ordered, both ends near the first-order figure, the simulated ΔD* inside.
    REQUIRE(!std::isnan(cb.lower));
    CHECK(cb.lower <= cb.upper);
    CHECK(cb.simulated <= cb.upper);
    CHECK(cb.width() < 0.05);
    CHECK(cb.lower > 10.0 * cb.base);  // ΔD*, not the dither's ripple, makes the amplitude
    CHECK(cb.step_error < 1e-3 * cb.simulated);
    // The polish starts from (and keeps) the computed profile: never worse than it.
    Case computed = b.at;
    computed.delay = cb.computed;
    LastPeriodRecorder rec = last_period_recorder(ctx.loop, b.response.phases);
    simulate(ctx.loop, computed, rec);
    double top = 0.0;
    for (int m = 0; m < b.response.phases; ++m)
      top = std::max(
          top,
          std::abs(rec.values[static_cast<std::size_t>(cb.coordinate * b.response.phases + m)]));
    CHECK(cb.simulated >= top);
  }
}

TEST_CASE("worst delay: bad settings are refused with the key", "[search][worst_delay]") {
  const LoopSpec loop = fast_loop_2d();
  const Case c = centred_nominal(loop, "ex3_2_theorem1");
  LinearResponseSettings s;
  s.bins = 3;
  CHECK_THROWS_WITH(compute_linear_response(loop, c, s), Catch::Contains("bins"));
  s.bins = 128;
  CHECK_THROWS_WITH(compute_linear_response(loop, c, s), Catch::Contains("[2, 64]"));
  LoopSpec short_loop = loop;
  short_loop.horizon = 3.5;  // 6 periods after D_M
  s.bins = 16;
  CHECK_THROWS_WITH(compute_linear_response(short_loop, c, s), Catch::Contains("8 periods"));
}

TEST_CASE("linear response: a pulse of height ρ is not linear on every bin (why ρ/1024)",
          "[search][worst_delay]") {
  // The measured reason for kPulseHeight (linear_response.h): on some bin of the fast loop the
  // response per unit height of a +ρ pulse is more than twice that of a -ρ one.
  const LoopSpec loop = fast_loop_2d();
  const Case c = centred_nominal(loop, "ex3_2_theorem1");
  LinearResponseSettings s;
  s.bins = 16;
  s.threads = 2;
  const LinearResponse r = compute_linear_response(loop, c, s);
  const auto total = [&](const DelayProfileSpec& d) {  // Σ over the tail of ϑ̃_1
    Case cc = c;
    cc.delay = d;
    double sum = 0.0;
    const auto add = [&](const StepView& v) {
      if (v.t >= r.pulse_start) sum += v.vartheta_err[0];
    };
    REQUIRE(simulate(loop, cc, add).status == SimStatus::Completed);
    return sum;
  };
  DelayProfileSpec zero = pulse_profile(r, 0, loop.horizon);
  zero.amplitude = 0.0;
  const double base = total(zero);
  double widest = 1.0;
  for (int j = 0; j < r.bins; ++j) {
    DelayProfileSpec up = pulse_profile(r, j, loop.horizon), down = up;
    up.amplitude = 1.0;
    down.amplitude = -1.0;
    const double ratio = (total(up) - base) / (base - total(down));
    widest = std::max({widest, ratio, 1.0 / ratio});
  }
  CHECK(widest > 2.0);
}
