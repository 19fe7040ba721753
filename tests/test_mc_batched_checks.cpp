// The lane-wide checks (judge/batched_case_checks.h) against the per-lane CaseChecks they replace:
// fed the same BatchedStepViews, every record must be the same bit for bit, and a bound that is
// too small must still be caught when most steps take the quick floor test.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "esv_source_dir.h"
#include "io/campaign_file.h"
#include "judge/batch_evaluate.h"
#include "judge/batched_case_checks.h"
#include "judge/case_checks.h"
#include "judge/evaluate_case.h"
#include "results/cases_csv.h"
#include "sample/sampler.h"
#include "sim/batched_simulate.h"
#include "test_kernels.h"

using namespace esv;

namespace {

CampaignSpec ex3_2_lanes() {
  CampaignSpec spec =
      load_campaign(std::string(ESV_SOURCE_DIR "/campaigns/paper/ex3_2_theorem1.toml"));
  spec.sampling.profiles = {DelayProfileKind::None, DelayProfileKind::Constant,
                            DelayProfileKind::Sine};
  spec.checks.audit_fraction = 0.3;
  return spec;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * 8) == 0);
}

// Everything the verdict reads from the checks, compared bit for bit.
void require_same(const CaseChecks& got, const CaseChecks& want, int n) {
  const EnvelopeRecord &a = got.env.record(), &b = want.env.record();
  CHECK(same_bits(a.worst_ratio, b.worst_ratio));
  CHECK(a.worst_coordinate == b.worst_coordinate);
  CHECK(same_bits(a.worst_time, b.worst_time));
  CHECK(same_bits(a.worst_ratio_by_coordinate, b.worst_ratio_by_coordinate));
  CHECK(same_bits(a.worst_time_by_coordinate, b.worst_time_by_coordinate));
  CHECK(same_bits(a.worst_theta_ratio, b.worst_theta_ratio));
  CHECK(same_bits(a.worst_theta_time, b.worst_theta_time));
  CHECK(same_bits(a.min_margin, b.min_margin));
  CHECK(a.saw_nonfinite == b.saw_nonfinite);
  CHECK(a.samples == b.samples);
  for (int i = 0; i < n; ++i) {
    CHECK(same_bits(got.tail.max(i), want.tail.max(i)));
    CHECK(same_bits(got.tail.theta_max(i), want.tail.theta_max(i)));
    CHECK(got.tail.samples(i) == want.tail.samples(i));
    CHECK(same_bits(got.decay.window_maxima(i), want.decay.window_maxima(i)));
    CHECK(same_bits(got.decay.rate(i), want.decay.rate(i)));
  }
  CHECK(same_bits(got.decay.window_times(), want.decay.window_times()));
}

// Feeds each view to the lane-wide checks and, lane by lane, to the scalar CaseChecks.
struct Both final : BatchObserver {
  Both(BatchedCaseChecks& l, std::span<CaseChecks> s) : lanes(l), scalar(s) {}
  BatchedCaseChecks& lanes;
  PerCaseObservers<2, CaseChecks> scalar;
  void observe(std::span<const BatchedStepView> steps) override {
    lanes.observe(steps);
    scalar.observe(steps);
  }
  // A synthetic step of kL = 8 lanes (arrays [i * kL + l]) starting at case first8, as the views
  // of the kernels of w lanes show it: kL / w batches, fed in turn (the checks keep each batch's
  // state apart), those past the last case left out.
  static constexpr int kL = 8;
  void step8(double t, int n, std::uint32_t live, std::int64_t first8, const double* th,
             const double* err, const double* verr, const double* y, int w, std::size_t cases) {
    double bth[kMaxBatchedDimension * kL], berr[kMaxBatchedDimension * kL];
    double bverr[kMaxBatchedDimension * kL], by[kL];
    for (int b = 0; b < kL / w; ++b) {
      const std::int64_t first = first8 + b * w;
      if (first >= static_cast<std::int64_t>(cases)) break;
      for (int l = 0; l < w; ++l) {
        by[l] = y[b * w + l];
        for (int i = 0; i < n; ++i) {
          bth[i * w + l] = th[i * kL + b * w + l];
          berr[i * w + l] = err[i * kL + b * w + l];
          bverr[i * w + l] = verr[i * kL + b * w + l];
        }
      }
      const std::uint32_t bl = (live >> (b * w)) & ((1u << w) - 1u);
      const BatchedStepView v{t, n, bl, first, bth, berr, bverr, by, w};
      observe(std::span<const BatchedStepView>(&v, 1));
    }
  }
};

}  // namespace

TEST_CASE("batched checks: the kernel's views give the scalar CaseChecks' records bit for bit",
          "[mc][batchchecks]") {
  const auto spec = ex3_2_lanes();
  const auto ctx = prepare_campaign(spec);
  for (const BatchedKernel* kernel : test::test_kernels()) {
    INFO("kernel " << kernel->name);
    std::vector<Case> cases;
    for (std::int64_t id = 0; cases.size() < 11; ++id) {
      const Case c = draw_case(spec, id, ctx.guarantee.epsilon);
      if (!outside_hypothesis(ctx, c)) cases.push_back(c);
    }
    std::vector<CaseChecks> lane_checks, scalar_checks;
    for (const Case& c : cases) {
      lane_checks.push_back(make_case_checks(ctx, c));
      scalar_checks.push_back(make_case_checks(ctx, c));
    }
    BatchedCaseChecks lanes(lane_checks, kernel->lanes, 1000);
    Both both(lanes, std::span<CaseChecks>(scalar_checks));
    const auto sims = simulate_batched_view(ctx.loop, std::span<const Case>(cases), both, kernel);
    lanes.finish();
    std::int64_t samples = 0;
    int audited = 0;
    for (std::size_t c = 0; c < cases.size(); ++c) {
      INFO("case " << c);
      require_same(lane_checks[c], scalar_checks[c], 2);
      samples += scalar_checks[c].env.record().samples;
      CHECK(judge_checks(ctx, cases[c], lane_checks[c], sims[c], NAN).status ==
            judge_checks(ctx, cases[c], scalar_checks[c], sims[c], NAN).status);
      if (scalar_checks[c].audited) {  // the recorded coarse trajectory, as AuditRecorder
        ++audited;
        const AuditRecorder& r = *scalar_checks[c].coarse;
        const auto t = lanes.recorded_times(c);
        CHECK(same_bits(std::vector<double>(t.begin(), t.end()), r.t));
        CHECK(same_bits(lanes.recorded_values(c), r.v));
      }
    }
    CHECK(audited > 0);
    // The quick path did the work: far fewer exact lane-steps than steps checked, but some.
    CHECK(lanes.exact_steps() > 0);
    // 0.004% here with the window floors (EnvelopeCheck::advance_floor), 1.3% with the constant
    // floor alone: the transient's steps no longer take the exact path
    CHECK(lanes.exact_steps() < samples / 2000);
  }
}

TEST_CASE("batched checks: NaN, inf, dying lanes and steps before D_M, bit for bit",
          "[mc][batchchecks]") {
  // A synthetic view sequence with what the kernel rarely shows: non-finite errors, lanes that
  // die mid-run (their values garbage afterwards: NaN, or larger than any before, which the
  // maxima must not take: checked by mutation, a maximum taken on dead lanes fails this),
  // jumps of the time step, and a partial batch.
  const auto spec = ex3_2_lanes();
  const auto ctx = prepare_campaign(spec);
  constexpr int W = Both::kL, n = 2;
  for (const BatchedKernel* kernel : test::test_kernels()) {
    INFO("kernel " << kernel->name);
    std::vector<Case> cases;
    for (std::int64_t id = 0; cases.size() < 13; ++id) {
      const Case c = draw_case(spec, id, ctx.guarantee.epsilon);
      if (!outside_hypothesis(ctx, c)) cases.push_back(c);
    }
    std::vector<CaseChecks> lane_checks, scalar_checks;
    for (const Case& c : cases) {
      lane_checks.push_back(make_case_checks(ctx, c));
      scalar_checks.push_back(make_case_checks(ctx, c));
    }
    BatchedCaseChecks lanes(lane_checks, kernel->lanes);
    Both both(lanes, std::span<CaseChecks>(scalar_checks));
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double horizon = ctx.loop.horizon, dt = ctx.loop.dt;
    alignas(64) double th[n * W], err[n * W], verr[n * W], y[W];
    for (double& v : y) v = NAN;
    for (std::int64_t first = 0; first < static_cast<std::int64_t>(cases.size()); first += W) {
      const int count = std::min<int>(W, static_cast<int>(cases.size() - first));
      std::uint32_t live = (1u << count) - 1u;
      double t = 0.0;
      // Events at given times (the tail starts near 430 s; D_M near 2 s).
      const auto crossed = [&](double at, double last) { return t >= at && t - last < at; };
      double step = 0.5;
      for (int k = 0; t <= horizon; ++k) {
        if (crossed(300.0, step)) live &= ~(1u << 3);  // lane 3 diverged: garbage afterwards
        if (crossed(900.0, step)) live &= ~(1u << 0);
        const double scale = 0.6 * std::exp(-t / 300.0) + 0.02;  // a decaying error, then ripple
        for (int j = 0; j < n * W; ++j) {
          err[j] = scale * u(rng);
          th[j] = err[j];
        }
        for (int j = 0; j < n * W; ++j)
          verr[j] = (j % W == 3 && !((live >> 3) & 1u)) ? NAN : scale * u(rng);
        if (!(live & 1u) && count > 0)  // lane 0 dead: larger than anything it showed alive
          for (int i = 0; i < n; ++i) err[i * W] = th[i * W] = verr[i * W] = 5.0 + u(rng);
        if (crossed(200.0, step)) verr[0 * W + 4] = NAN;  // before the tail: envelope, decay
        if (crossed(600.0, step)) verr[1 * W + 5] = NAN;  // in the tail
        if (crossed(700.0, step)) verr[0 * W + 6] = INFINITY;
        if (crossed(800.0, step)) err[1 * W + 2] = NAN;  // a NaN θ̃ only
        both.step8(t, n, live, first, th, err, verr, y, kernel->lanes, cases.size());
        step = (k % 997 == 0) ? 7.3 * dt : (k < 20 ? 0.5 : 20 * dt);  // uneven: reanchors
        t += step;
      }
    }
    lanes.finish();
    for (std::size_t c = 0; c < cases.size(); ++c) {
      INFO("case " << c);
      require_same(lane_checks[c], scalar_checks[c], n);
    }
    // The odd values were seen where they were put.
    CHECK(scalar_checks[4].env.record().saw_nonfinite);
    CHECK(std::isinf(scalar_checks[5].tail.max(1)));
    CHECK(std::isinf(scalar_checks[6].tail.max(0)));
    CHECK(std::isinf(scalar_checks[2].tail.theta_max(1)));
    CHECK(scalar_checks[0].tail.samples(0) < scalar_checks[1].tail.samples(0));  // died at 900 s
  }
}

TEST_CASE("batched checks: a bound 0.1% too small is caught through the quick path",
          "[mc][batchchecks]") {
  // Run honest, then shrink the bounds so that only the worst step crosses B: the verdict turns
  // to violation only if that step took the exact path.
  auto spec = ex3_2_lanes();
  spec.checks.audit_fraction = 0.0;
  std::vector<Case> cases;
  const auto ctx1 = prepare_campaign(spec);
  for (std::int64_t id = 0; cases.size() < 4; ++id) {
    const Case c = draw_case(spec, id, ctx1.guarantee.epsilon);
    if (!outside_hypothesis(ctx1, c)) cases.push_back(c);
  }
  const auto honest = evaluate_batch(ctx1, cases);
  for (std::size_t k = 0; k < cases.size(); ++k) {
    INFO("case " << k);
    REQUIRE(honest[k].status == CaseStatus::Pass);
    auto tight = spec;
    tight.checks.bound_scale = honest[k].worst_ratio * 0.999;
    const auto ctx = prepare_campaign(tight);
    const CaseResult r = evaluate_batch(ctx, std::span<const Case>(&cases[k], 1))[0];
    CHECK(r.status == CaseStatus::Violation);
    CHECK(r.worst_ratio > 1.0);
    CHECK(r.worst_time == honest[k].worst_time);  // the same step, found by the exact path
    CHECK(evaluate_case(ctx, cases[k]).status == CaseStatus::Violation);
  }
}

TEST_CASE("batched checks: a late margin and a late 0.1% crossing are found amid quick steps",
          "[mc][batchchecks]") {
  // Errors far inside B everywhere, except: lane 2 comes to 95% of B early (worst ratio) and to
  // 94.5% of B late, where B is smaller (a new least margin, not a new worst ratio); lane 5 crosses
  // B by 0.1% at t = 1100 s. Both late steps must leave the quick floor test for the exact path
  // (here many steps take it: B_i decays slowly to its floor, each step a new least margin).
  const auto spec = ex3_2_lanes();
  const auto ctx = prepare_campaign(spec);
  const Guarantee& g = ctx.guarantee;
  constexpr int W = Both::kL, n = 2;
  for (const BatchedKernel* kernel : test::test_kernels()) {
    INFO("kernel " << kernel->name);
    std::vector<Case> cases;
    for (std::int64_t id = 0; cases.size() < W; ++id) {
      const Case c = draw_case(spec, id, ctx.guarantee.epsilon);
      if (!outside_hypothesis(ctx, c)) cases.push_back(c);
    }
    std::vector<CaseChecks> lane_checks, scalar_checks;
    std::vector<CaseEnvelope> bound;
    for (const Case& c : cases) {
      lane_checks.push_back(make_case_checks(ctx, c));
      scalar_checks.push_back(make_case_checks(ctx, c));
      bound.emplace_back(g, (g.U * (c.theta_hat0 - c.theta_star)).cwiseAbs(), 0.0);  // exp() always
    }
    BatchedCaseChecks lanes(lane_checks, kernel->lanes);
    Both both(lanes, std::span<CaseChecks>(scalar_checks));
    const double dt = ctx.loop.dt, t_early = g.D_M + 0.5 * g.epsilon;
    const double t_margin = 1000.0, t_cross = 1100.0;
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    alignas(64) double th[n * W], err[n * W], verr[n * W], y[W];
    double b_early = 0, b_margin = 0, b_cross = 0;
    for (double& v : y) v = NAN;
    for (std::int64_t k = 0;; ++k) {
      const double t = g.D_M + static_cast<double>(k) * dt;
      if (t > ctx.loop.horizon) break;
      for (int l = 0; l < W; ++l)
        for (int i = 0; i < n; ++i) {
          // θ̃ = ϑ̃ (U = I here): far inside both the ϑ box and the θ box (B_i >= Ω_i ~ 0.4).
          verr[i * W + l] = err[i * W + l] = th[i * W + l] = 0.02 * u(rng);
        }
      const auto put = [&](int l, double fraction, double& b) {
        b = bound[l](0, t);
        verr[l] = err[l] = fraction * b;
      };
      if (std::abs(t - t_early) < 0.5 * dt) put(2, 0.95, b_early);
      if (std::abs(t - t_margin) < 0.5 * dt) put(2, 0.945, b_margin);
      if (std::abs(t - t_cross) < 0.5 * dt) put(5, 1.001, b_cross);
      both.step8(t, n, (1u << W) - 1u, 0, th, err, verr, y, kernel->lanes, cases.size());
    }
    lanes.finish();
    REQUIRE(g.U.isIdentity());
    REQUIRE(0.055 * b_margin < 0.05 * b_early);  // the late margin is the least one
    for (std::size_t c = 0; c < cases.size(); ++c) {
      INFO("case " << c);
      require_same(lane_checks[c], scalar_checks[c], n);
    }
    const EnvelopeRecord &r2 = lane_checks[2].env.record(), &r5 = lane_checks[5].env.record();
    CHECK(r2.worst_ratio == Approx(0.95).epsilon(1e-9));
    CHECK(r2.min_margin == Approx(0.055 * b_margin).epsilon(1e-6));
    CHECK(r5.worst_ratio == Approx(1.001).epsilon(1e-9));
    CHECK(std::abs(r5.worst_time - t_cross) < dt);
    CHECK(judge_checks(ctx, cases[5], lane_checks[5], SimResult{}, NAN).status ==
          CaseStatus::Violation);
    CHECK(lanes.exact_steps() > 0);
  }
}

TEST_CASE("batched audit: the dt/2 reruns in lanes give bits independent of the mates",
          "[mc][batchchecks]") {
  auto spec = ex3_2_lanes();
  spec.sampling.profiles = {DelayProfileKind::None, DelayProfileKind::Constant,
                            DelayProfileKind::Sine, DelayProfileKind::Square,
                            DelayProfileKind::Switching};
  spec.checks.audit_fraction = 0.5;
  const auto ctx = prepare_campaign(spec);
  std::vector<Case> audited, plain;
  for (std::int64_t id = 0; audited.size() < 5 || plain.size() < 3; ++id) {
    const Case c = draw_case(spec, id, ctx.guarantee.epsilon);
    if (outside_hypothesis(ctx, c)) continue;
    (is_audited(spec, id) ? audited : plain).push_back(c);
  }
  std::vector<Case> all = audited;
  all.insert(all.end(), plain.begin(), plain.end());
  const auto together = evaluate_batch(ctx, all);
  for (std::size_t k = 0; k < audited.size(); ++k) {
    INFO("audited case " << audited[k].id);
    const auto alone = evaluate_batch(ctx, std::span<const Case>(&audited[k], 1))[0];
    REQUIRE_FALSE(std::isnan(together[k].audit_error));
    CHECK(same_bits(alone.audit_error, together[k].audit_error));
    CHECK(format_case_row(alone, 2) == format_case_row(together[k], 2));
    // Against the scalar rerun: the same comparison, values equal to the kernels' rounding.
    const CaseResult scalar = evaluate_case(ctx, audited[k]);
    CHECK(together[k].audit_error == Approx(scalar.audit_error).epsilon(1e-3));
    CHECK(together[k].status == scalar.status);
  }
  for (std::size_t k = audited.size(); k < all.size(); ++k)
    CHECK(std::isnan(together[k].audit_error));
}

TEST_CASE("batched checks: a new least margin at a small ratio near the floor takes the exact path",
          "[mc][batchchecks]") {
  // The lane-wide quick test folds the floor test's two ϑ conditions (|ϑ̃_i| <= worst_i floor_i,
  // floor_i - |ϑ̃_i| >= least margin) into one limit. Here a late step of lane 3 is well below its
  // worst ratio but, B_i being at its floor, makes a new least margin: a quick limit that
  // dropped the margin condition would skip it. The floor is the envelope at the last step (B is
  // non-increasing, so it is a floor), which puts B at the floor at the end of the run.
  const auto spec = ex3_2_lanes();
  const auto ctx = prepare_campaign(spec);
  const Guarantee& g = ctx.guarantee;
  REQUIRE(g.U.isIdentity());  // θ̃ = ϑ̃ below
  constexpr int W = Both::kL, n = 2, lane = 3;
  for (const BatchedKernel* kernel : test::test_kernels()) {
    INFO("kernel " << kernel->name);
    const double dt = ctx.loop.dt;
    const auto last = static_cast<std::int64_t>(std::floor((ctx.loop.horizon - g.D_M) / dt));
    const double t_last = g.D_M + static_cast<double>(last) * dt;
    std::vector<Case> cases;
    for (std::int64_t id = 0; cases.size() < W; ++id) {
      const Case c = draw_case(spec, id, g.epsilon);
      if (!outside_hypothesis(ctx, c)) cases.push_back(c);
    }
    std::vector<CaseChecks> lane_checks, scalar_checks;
    std::vector<CaseEnvelope> bound;
    for (const Case& c : cases) {
      const Eigen::VectorXd initial = (g.U * (c.theta_hat0 - c.theta_star)).cwiseAbs();
      bound.emplace_back(g, initial, 0.0);  // exp() always
      std::vector<double> floor(n);
      for (int i = 0; i < n; ++i) floor[i] = (1 - 1e-9) * bound.back()(i, t_last);
      for (auto* into : {&lane_checks, &scalar_checks})
        into->push_back(CaseChecks{
            EnvelopeCheck<CaseEnvelope>(n, CaseEnvelope(g, initial, dt), g.U, g.D_M, 1.0, floor),
            TailMax(ctx.figures.tail_start), DecayFit(n, g.D_M, ctx.decay_window), false,
            std::nullopt});
    }
    BatchedCaseChecks lanes(lane_checks, kernel->lanes);
    Both both(lanes, std::span<CaseChecks>(scalar_checks));
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    alignas(64) double th[n * W], err[n * W], verr[n * W], y[W];
    for (double& v : y) v = NAN;
    const double t_early = g.D_M + 0.5 * g.epsilon;
    double margin_before = NAN, late_value = NAN;
    for (std::int64_t k = 0; k <= last; ++k) {
      const double t = g.D_M + static_cast<double>(k) * dt;
      for (int l = 0; l < W; ++l)
        for (int i = 0; i < n; ++i)
          verr[i * W + l] = err[i * W + l] = th[i * W + l] = 0.02 * u(rng);
      if (std::abs(t - t_early) < 0.5 * dt) verr[lane] = err[lane] = 0.5 * bound[lane](0, t);
      if (k == last) {  // half the worst ratio's limit, but a margin below the least one
        margin_before = scalar_checks[lane].env.record().min_margin;
        late_value = 0.99 * 0.5 * lane_checks[lane].env.floor()[0];
        verr[lane] = err[lane] = late_value;
        verr[W + lane] = err[W + lane] = 0.0;
      }
      both.step8(t, n, (1u << W) - 1u, 0, th, err, verr, y, kernel->lanes, cases.size());
    }
    lanes.finish();
    for (std::size_t c = 0; c < cases.size(); ++c) {
      INFO("case " << c);
      require_same(lane_checks[c], scalar_checks[c], n);
    }
    const EnvelopeRecord& r = lane_checks[lane].env.record();
    REQUIRE(r.worst_ratio == Approx(0.5).epsilon(1e-12));  // the early step's
    CHECK(bound[lane](0, t_last) - late_value < margin_before);
    CHECK(r.min_margin == Approx(bound[lane](0, t_last) - late_value).epsilon(1e-9));
  }
}

TEST_CASE("batched audit comparer: each lane's max difference is TrajectoryComparer's, bit for bit",
          "[mc][batchchecks]") {
  // The dt/2 rerun's views go to the lane-wide comparer and, lane by lane, to the scalar one; the
  // coarse recordings are the scalar loop's. 11 cases: full batches (the comparer's unrolled path)
  // and a partial one (its general path) for every width. A short horizon: nothing here needs the
  // tails.
  const auto spec = ex3_2_lanes();
  const auto ctx = prepare_campaign(spec);
  LoopSpec coarse_loop = ctx.loop, fine_loop = ctx.audit_loop;
  coarse_loop.horizon = fine_loop.horizon = 40.0;
  const double tol = 1e-9 * coarse_loop.dt;
  std::vector<Case> cases;
  for (std::int64_t id = 0; cases.size() < 11; ++id) {
    const Case c = draw_case(spec, id, ctx.guarantee.epsilon);
    if (!outside_hypothesis(ctx, c)) cases.push_back(c);
  }
  std::vector<AuditRecorder> coarse;
  for (const Case& c : cases) {
    AuditRecorder r{2, {}, {}};
    simulate(coarse_loop, c, r);
    coarse.push_back(std::move(r));
  }
  struct BothComparers final : BatchObserver {
    BatchedTrajectoryComparer& lanes;
    PerCaseObservers<2, TrajectoryComparer> scalar;
    BothComparers(BatchedTrajectoryComparer& l, std::span<TrajectoryComparer> s)
        : lanes(l), scalar(s) {}
    void observe(std::span<const BatchedStepView> steps) override {
      lanes.observe(steps);
      scalar.observe(steps);
    }
  };
  for (const BatchedKernel* kernel : test::test_kernels()) {
    INFO("kernel " << kernel->name);
    std::vector<BatchedTrajectoryComparer::Coarse> spans;
    std::vector<TrajectoryComparer> scalar;
    for (const AuditRecorder& r : coarse) {
      spans.push_back({std::span<const double>(r.t), &r.v});
      scalar.push_back(TrajectoryComparer{r, tol});
    }
    BatchedTrajectoryComparer lanes(2, kernel->lanes, std::move(spans), tol);
    BothComparers both(lanes, std::span<TrajectoryComparer>(scalar));
    simulate_batched_view(fine_loop, std::span<const Case>(cases), both, kernel);
    for (std::size_t c = 0; c < cases.size(); ++c) {
      INFO("case " << c);
      CHECK(same_bits(lanes.max_diff(c), scalar[c].max_diff));
      CHECK(scalar[c].max_diff > 0.0);  // the runs differ: something was compared
      CHECK(scalar[c].max_diff < 1e-6);
    }
  }
}

TEST_CASE("case envelope: each window's lower bound is below B at every step of the window",
          "[mc][batchchecks]") {
  // EnvelopeCheck's window floors (the floor test's exactness rests on them), for the Ex 3.2
  // guarantee and windows of 1024 steps as make_case_checks takes them: against B as the
  // checks compute it (CaseEnvelope, advanced step by step), across the windows' joins
  // (D_M + ε, D_M + D_iM + ε fall inside the first windows), and tight where B decays.
  const auto spec = ex3_2_lanes();
  const auto ctx = prepare_campaign(spec);
  const Guarantee& g = ctx.guarantee;
  const double dt = ctx.loop.dt, w = 1024 * dt;
  for (std::int64_t id = 0; id < 3; ++id) {
    const Case c = draw_case(spec, id, g.epsilon);
    const Eigen::VectorXd initial = (g.U * (c.theta_hat0 - c.theta_star)).cwiseAbs();
    const CaseEnvelope stepwise(g, initial, dt);
    for (int i = 0; i < g.n; ++i) {
      INFO("case " << id << ", coordinate " << i);
      double worst_gap = 0;  // the largest B(t) / bound - 1 in the third window
      bool below = true;
      for (std::int64_t k = 0; g.D_M + static_cast<double>(k) * dt <= 400.0; ++k) {
        const double t = g.D_M + static_cast<double>(k) * dt;
        const double m = std::floor((t - g.D_M) / w);
        const double bound = stepwise.lower_bound(i, g.D_M + m * w, g.D_M + (m + 1) * w);
        const double b = stepwise(i, t);
        below = below && bound <= b;
        if (t > g.D_M + g.D_iM(i) + g.epsilon + w) worst_gap = std::max(worst_gap, b / bound - 1);
      }
      CHECK(below);
      CHECK(worst_gap > 0);
      CHECK(worst_gap < std::expm1(g.delta(i) * w) + 1e-8);  // B's decay over one window
    }
  }
}
