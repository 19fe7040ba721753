#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "judge/checks.h"

using namespace esv;

namespace {
// Feeds an observer ϑ̃(t) (and θ̃ = U^T ϑ̃) on a grid.
template <class Obs, class F>
void drive(Obs& obs, const Eigen::MatrixXd& U, double t0, double t1, double dt, F vartheta) {
  const int n = static_cast<int>(U.rows());
  Eigen::VectorXd th(n), zero = Eigen::VectorXd::Zero(n);
  for (std::int64_t k = 0; t0 + k * dt <= t1; ++k) {
    const double t = t0 + k * dt;
    const Eigen::VectorXd v = vartheta(t);
    th = U.transpose() * v;
    obs(t, zero.data(), th.data(), v.data(), 0.0);
  }
}
Eigen::MatrixXd rotation(double a) {
  Eigen::MatrixXd U(2, 2);
  U << std::cos(a), std::sin(a), -std::sin(a), std::cos(a);
  return U;
}
}  // namespace

TEST_CASE("envelope check: worst ratio and time, from t_start on, θ box", "[mc][checks]") {
  const auto B = [](int i, double t) { return (i + 1.0) * (1.0 + std::exp(-0.1 * t)); };
  const Eigen::MatrixXd U = rotation(0.3);
  EnvelopeCheck check(2, B, U, 2.0);
  drive(check, U, 0.0, 50.0, 0.01, [&](double t) {
    Eigen::VectorXd v(2);
    v << 0.5 * B(0, t), -0.25 * B(1, t);
    if (std::abs(t - 30.0) < 1e-9) v(1) = -0.9 * B(1, t);  // one spike
    if (t < 2.0) v(0) = 100.0;                             // before D_M: not checked
    return v;
  });
  const auto& r = check.record();
  CHECK(r.worst_ratio == Approx(0.9).epsilon(1e-12));
  CHECK(r.worst_coordinate == 1);
  CHECK(r.worst_time == Approx(30.0));
  CHECK(r.worst_ratio_by_coordinate[0] == Approx(0.5).epsilon(1e-12));
  CHECK(!r.saw_nonfinite);
  CHECK(r.worst_theta_ratio < 1.0);
  CHECK(r.worst_theta_ratio > 0.0);
  CHECK(r.min_margin > 0);
  CHECK(r.samples == 4801);
}

TEST_CASE("envelope check: a bound scaled too small is caught", "[mc][checks]") {
  const auto B = [](int, double t) { return 0.1 + std::exp(-0.01 * t); };
  const Eigen::MatrixXd U = Eigen::MatrixXd::Identity(2, 2);
  const auto error = [&](double t) {
    Eigen::VectorXd v(2);
    v << 0.7 * B(0, t) * std::cos(t), 0.2 * B(1, t);
    return v;
  };
  EnvelopeCheck honest(2, B, U, 0.0, 1.0), scaled(2, B, U, 0.0, 0.5);
  drive(honest, U, 0.0, 100.0, 0.01, error);
  drive(scaled, U, 0.0, 100.0, 0.01, error);
  CHECK(honest.record().worst_ratio < 1.0);
  CHECK(scaled.record().worst_ratio > 1.0);  // 0.7 / 0.5 = 1.4
  CHECK(scaled.record().worst_ratio == Approx(1.4).epsilon(1e-6));
  CHECK(scaled.record().min_margin < 0);
  CHECK(scaled.record().worst_theta_ratio > 1.0);
}

TEST_CASE("envelope check: NaN errors count as violations", "[mc][checks]") {
  const auto B = [](int, double) { return 1.0; };
  const Eigen::MatrixXd U = Eigen::MatrixXd::Identity(1, 1);
  EnvelopeCheck check(1, B, U, 0.0);
  drive(check, U, 0.0, 1.0, 0.1, [](double t) {
    return Eigen::VectorXd::Constant(1, t > 0.5 ? std::numeric_limits<double>::quiet_NaN() : 0.1);
  });
  CHECK(check.record().saw_nonfinite);
  CHECK(std::isinf(check.record().worst_ratio));
  CHECK(check.record().worst_time == Approx(0.6));
}

TEST_CASE("tail max: per coordinate start, NaN for an empty tail", "[mc][checks]") {
  TailMax tail({10.0, 20.0, 1e9});
  const Eigen::MatrixXd U = Eigen::MatrixXd::Identity(3, 3);
  drive(tail, U, 0.0, 30.0, 0.5, [](double t) {
    Eigen::VectorXd v(3);
    v << std::exp(-0.1 * t), -std::exp(-0.1 * t), 1.0;
    return v;
  });
  CHECK(tail.max(0) == Approx(std::exp(-1.0)));
  CHECK(tail.max(1) == Approx(std::exp(-2.0)));
  CHECK(std::isnan(tail.max(2)));
  CHECK(tail.samples(2) == 0);
  CHECK(tail.samples(0) == 41);
}

TEST_CASE("decay fit: recovers the rate of a rippling exponential, ignores the plateau",
          "[mc][checks]") {
  const double lambda = 0.006, w = 8 * std::numbers::pi;
  const Eigen::MatrixXd U = Eigen::MatrixXd::Identity(1, 1);
  DecayFit fit(1, 2.0, 10.0);
  drive(fit, U, 0.0, 1500.0, 0.01, [&](double t) {
    // transient · dither ripple + a steady ripple of 1e-3 (the ultimate level)
    return Eigen::VectorXd::Constant(
        1, 0.5 * std::exp(-lambda * t) * std::cos(0.05 * t) + 1e-3 * std::sin(w * t));
  });
  CHECK(fit.window_times().size() == 150);
  // The rate of the envelope is λ (the cos(0.05 t) carrier has peaks every 63 s; windows of
  // 10 s catch its envelope only approximately, hence 10%).
  CHECK(fit.rate(0) == Approx(lambda).epsilon(0.1));
  DecayFit flat(1, 0.0, 10.0);
  drive(flat, U, 0.0, 100.0, 0.1, [](double) { return Eigen::VectorXd::Constant(1, 0.3); });
  CHECK(std::isnan(flat.rate(0)));  // nothing above the plateau: no transient to fit
  DecayFit shortrun(1, 0.0, 10.0);
  drive(shortrun, U, 0.0, 15.0, 0.1,
        [](double t) { return Eigen::VectorXd::Constant(1, std::exp(-t)); });
  CHECK(std::isnan(shortrun.rate(0)));
  CHECK_THROWS_AS(DecayFit(1, 0.0, 0.0), std::invalid_argument);
}

TEST_CASE("observe_all fans a step out to every observer", "[mc][checks]") {
  const Eigen::MatrixXd U = Eigen::MatrixXd::Identity(1, 1);
  TailMax a({0.0}), b({5.0});
  auto both = observe_all(a, b);
  drive(both, U, 0.0, 10.0, 1.0, [](double t) { return Eigen::VectorXd::Constant(1, 10 - t); });
  CHECK(a.max(0) == 10.0);
  CHECK(b.max(0) == 5.0);
}

TEST_CASE("envelope check: the floor shortcut leaves the record bitwise unchanged",
          "[mc][checks]") {
  int calls_plain = 0, calls_floor = 0;
  const auto shape = [](int i, double t) {
    return t < 10 ? 1.0 + 0.1 * i : 0.3 * std::exp(-0.05 * (t - 10)) + 0.05 + 0.01 * i;
  };
  const auto plain_env = [&](int i, double t) {
    ++calls_plain;
    return shape(i, t);
  };
  const auto floor_env = [&](int i, double t) {
    ++calls_floor;
    return shape(i, t);
  };
  const Eigen::MatrixXd U = rotation(0.7);
  EnvelopeCheck plain(2, plain_env, U, 1.0, 0.9);
  EnvelopeCheck fast(2, floor_env, U, 1.0, 0.9, {0.05, 0.06});
  const auto traj = [](double t) {
    Eigen::VectorXd v(2);
    v << 0.4 * std::exp(-0.06 * t) * std::cos(3 * t) + 0.01 * std::sin(40 * t),
        -0.3 * std::exp(-0.07 * t) + 0.02 * std::cos(25 * t + (t > 150 ? 0.3 : 0.0));
    return v;
  };
  drive(plain, U, 0.0, 300.0, 0.01, traj);
  drive(fast, U, 0.0, 300.0, 0.01, traj);
  const auto &a = plain.record(), &b = fast.record();
  CHECK(a.worst_ratio == b.worst_ratio);
  CHECK(a.worst_time == b.worst_time);
  CHECK(a.worst_coordinate == b.worst_coordinate);
  CHECK(a.worst_ratio_by_coordinate == b.worst_ratio_by_coordinate);
  CHECK(a.worst_time_by_coordinate == b.worst_time_by_coordinate);
  CHECK(a.worst_theta_ratio == b.worst_theta_ratio);
  CHECK(a.worst_theta_time == b.worst_theta_time);
  CHECK(a.min_margin == b.min_margin);
  CHECK(a.samples == b.samples);
  CHECK(calls_floor < calls_plain / 2);  // the shortcut did skip most steps
}

namespace {
// B_i(t) of the floor tests: constant to t = 10, then decaying slowly to its floor; lower_bound
// as CaseEnvelope's (the least over [a, b], the decreasing part at b), or, with `wrong`, the
// value at a (the largest: a floor above B for most of each window).
struct WindowedShape {
  int* calls;
  bool wrong = false;
  static double shape(int i, double t) {
    return t < 10 ? 1.0 + 0.1 * i : 0.9 * std::exp(-0.01 * (t - 10)) + 0.05 + 0.01 * i;
  }
  double operator()(int i, double t) const {
    ++*calls;
    return shape(i, t);
  }
  double lower_bound(int i, double a, double b) const {
    const double at = wrong ? a : b;
    return a < 10 ? std::min(shape(i, a), shape(i, std::max(at, 10.0))) : shape(i, at);
  }
};
}  // namespace

TEST_CASE("envelope check: window floors leave the record bitwise unchanged, skip the transient",
          "[mc][checks]") {
  // The error decays faster than B: with the constant floor (B's limit) nearly every step of
  // the long transient takes the exact path; with window floors almost none does, and the
  // record is the same bit for bit. A window floor above B (the value at the window's start
  // instead of its end) is caught: the record differs.
  int calls_plain = 0, calls_const = 0, calls_window = 0, calls_wrong = 0;
  const Eigen::MatrixXd U = rotation(0.4);
  const std::vector<double> floor{0.05, 0.06};
  EnvelopeCheck plain(2, WindowedShape{&calls_plain}, U, 1.0, 0.9);
  EnvelopeCheck fixed(2, WindowedShape{&calls_const}, U, 1.0, 0.9, floor);
  EnvelopeCheck window(2, WindowedShape{&calls_window}, U, 1.0, 0.9, floor, 2.0);
  EnvelopeCheck wrong(2, WindowedShape{&calls_wrong, true}, U, 1.0, 0.9, floor, 2.0);
  const auto traj = [](double t) {
    Eigen::VectorXd v(2);
    // (ratio ~0.95 at t ~ 1: the least margin is set early, so later steps change nothing)
    v << 0.88 * std::exp(-0.03 * t) * std::cos(3 * t),
        -0.7 * std::exp(-0.025 * t) + 0.01 * std::cos(25 * t);
    // Late, near the end of the window [149, 151] (where B_2(149) > B_2(t) by ~1.6%): a new worst
    // ratio of coordinate 2 (0.705 against ~0.697) at a margin far above the least one.
    if (std::abs(t - 150.99) < 1e-9) v(1) = 0.705 * 0.9 * WindowedShape::shape(1, t);
    return v;
  };
  for (auto* c : {&plain, &fixed, &window, &wrong}) drive(*c, U, 0.0, 400.0, 0.01, traj);
  const auto same = [](const EnvelopeRecord& a, const EnvelopeRecord& b) {
    return a.worst_ratio == b.worst_ratio && a.worst_time == b.worst_time &&
           a.worst_ratio_by_coordinate == b.worst_ratio_by_coordinate &&
           a.worst_time_by_coordinate == b.worst_time_by_coordinate &&
           a.worst_theta_ratio == b.worst_theta_ratio && a.worst_theta_time == b.worst_theta_time &&
           a.min_margin == b.min_margin && a.samples == b.samples;
  };
  CHECK(same(plain.record(), fixed.record()));
  CHECK(same(plain.record(), window.record()));
  CHECK(plain.record().worst_time_by_coordinate[1] == Approx(150.99));
  CHECK_FALSE(same(plain.record(), wrong.record()));
  const int windows = 2 * 200;           // slack: one call per coordinate and 2-s window
  CHECK(calls_const > calls_plain / 3);  // the constant floor: the transient takes update()
  CHECK(calls_window - windows < calls_const / 20);  // the window floors skip the transient
  CHECK(window.floor_until() > 400.0);
}
