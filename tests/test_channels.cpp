// Channels (docs/theory.md §1): channel i is row i of U, with k_i, a_i, D_i^in, σ̄0_i, σ̄_i, ω_i.
// plant.U and plant.channel_order as read from a file, the bounds under each rule, and the
// simulator honouring the same pairing as the bounds.
#include <fmt/core.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>
#include <string>

#include "bounds/guarantee.h"
#include "core/diagonalisation.h"
#include "core/input_error.h"
#include "io/campaign_file.h"
#include "sim/simulate.h"

namespace {

// The issue's plant: H̄ = diag(3.0, 1.5, 0.8) with its vectors written in θ's order.
const std::string kIssuePlant = R"(
version = 1
name = "issue16"
[plant]
theta_lo = [-0.05, -0.05, -0.05]
theta_hi = [0.05, 0.05, 0.05]
Q_M = 0.01
H_bar = [[3.0, 0.0, 0.0], [0.0, 1.5, 0.0], [0.0, 0.0, 0.8]]
kappa = 0.0
output_delay = 0.3
input_delays = [0.2, 0.7, 1.2]
mu = 0.005
#CHANNELS#
[algorithm]
dither = "sine"
gains = [-0.002, -0.004, -0.006]
amplitudes = [0.2, 0.2, 0.25]
[guarantee]
theorem = "theorem1"
sigma0 = [0.1, 0.1, 0.1]
sigma = [0.6, 0.6, 0.6]
)";

std::string with(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  REQUIRE(pos != std::string::npos);
  return text.replace(pos, from.size(), to);
}

esv::Guarantee bounds_of(const std::string& channels) {
  return esv::compute_guarantee(
      esv::parse_campaign(with(kIssuePlant, "#CHANNELS#", channels), "issue16.toml"));
}

std::string error_of(const std::string& text) {
  try {
    esv::parse_campaign(text, "bad.toml");
  } catch (const esv::InputError& e) {
    const std::string msg = e.what();
    CHECK(msg.find('\n') == std::string::npos);
    CHECK(msg.rfind("bad.toml", 0) == 0);
    return msg;
  }
  FAIL("no InputError was thrown");
  return {};
}

std::string matrix_toml(const Eigen::MatrixXd& M) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    s += i ? ", [" : "[";
    for (Eigen::Index j = 0; j < M.cols(); ++j)
      s += (j ? ", " : "") + fmt::format("{:.17g}", M(i, j));
    s += "]";
  }
  return s + "]";
}

void check_same(const esv::Guarantee& a, const esv::Guarantee& b) {
  REQUIRE(a.eps_star.has_value() == b.eps_star.has_value());
  if (a.eps_star) CHECK(*a.eps_star == *b.eps_star);
  CHECK(a.delta == b.delta);
  CHECK(a.h_bar == b.h_bar);
  CHECK(a.U == b.U);
  CHECK(a.epsilon == b.epsilon);
  REQUIRE(a.refined_B.has_value() == b.refined_B.has_value());
  if (a.refined_B) {
    CHECK(*a.refined_B == *b.refined_B);
    CHECK(*a.refined_B_theta == *b.refined_B_theta);
  }
}

}  // namespace

TEST_CASE("the issue's plant: no plant.U is the same as U = I, and feasible", "[channels]") {
  const esv::Guarantee none = bounds_of("");
  const esv::Guarantee eye = bounds_of("U = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]");
  const esv::Guarantee aligned = bounds_of("channel_order = \"aligned\"");
  check_same(none, eye);
  check_same(none, aligned);
  CHECK(none.h_bar == Eigen::Vector3d(3.0, 1.5, 0.8));
  CHECK(none.delta.isApprox(Eigen::Vector3d(0.006, 0.006, 0.0048), 1e-12));
  CHECK(none.pairing == std::vector<int>{0, 1, 2});
  CHECK(none.pairing_warning.empty());
  REQUIRE(none.eps_star.has_value());
  REQUIRE(none.refined_B.has_value());
  // What the issue saw, now only on request: the ascending order pairs k_1 with h̄ = 0.8.
  const esv::Guarantee asc = bounds_of("channel_order = \"ascending\"");
  CHECK(asc.delta.isApprox(Eigen::Vector3d(0.0016, 0.006, 0.018), 1e-12));
  CHECK(asc.pairing == std::vector<int>{2, 1, 0});
  CHECK_THAT(asc.pairing_warning, Catch::Contains("channel 1 <-> theta_3"));
  CHECK(!asc.eps_star.has_value());  // the "infeasible" of the issue
  // An explicit U that permutes a diagonal H̄ is honoured, and warned about.
  const esv::Guarantee perm = bounds_of("U = [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]");
  CHECK(perm.delta == asc.delta);
  CHECK_THAT(perm.pairing_warning, Catch::Contains("plant.U pairs channel 1 <-> theta_3"));
}

TEST_CASE("rotated H_bar: results follow the rows of an explicit U, in any order", "[channels]") {
  // H̄ = R^T diag(h) R, R a rotation near I: row i of R is channel i's eigenvector (aligned).
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Vector3d h(3.0, 1.5, 0.8);
  const Eigen::Matrix3d H = R.transpose() * h.asDiagonal() * R;
  // Theorem 2 (sampled): its formulas do not weight channels by their index, so a reordering of
  // the channels must reorder every per-channel result and leave ε* and the θ-bounds as they are.
  auto text = [&](const Eigen::MatrixXd& U, const std::vector<int>& p) {
    auto pick = [&](std::initializer_list<double> v) {
      const std::vector<double> x(v);
      return fmt::format("[{}, {}, {}]", x[p[0]], x[p[1]], x[p[2]]);
    };
    std::string t = R"(
version = 1
[plant]
theta_lo = [-0.05, -0.05, -0.05]
theta_hi = [0.05, 0.05, 0.05]
Q_M = 0.01
H_bar = )" + matrix_toml(H) +
                    "\n" + (U.size() ? "U = " + matrix_toml(U) + "\n" : "") +
                    "input_delays = " + pick({0.5, 1.0, 1.5}) + R"(
[algorithm]
dither = "square"
gains = )" + pick({-0.002, -0.004, -0.006}) +
                    "\namplitudes = " + pick({0.2, 0.2, 0.25}) + R"(
[guarantee]
theorem = "theorem2"
sigma0 = )" + pick({0.1, 0.12, 0.14}) +
                    "\nsigma = " + pick({0.6, 0.7, 0.8}) + "\n";
    return esv::compute_guarantee(esv::parse_campaign(t, "rot.toml"));
  };
  const esv::Guarantee base = text(Eigen::MatrixXd(), {0, 1, 2});  // aligned rule
  REQUIRE(base.eps_star.has_value());
  REQUIRE(base.refined_B.has_value());
  CHECK(base.h_bar.isApprox(h, 1e-12));
  CHECK((base.U.cwiseAbs() - R.cwiseAbs()).cwiseAbs().maxCoeff() < 1e-12);
  // The same U written out, to four digits: the same results.
  const Eigen::MatrixXd R4 = (R.array() * 1e4).round() / 1e4;
  const esv::Guarantee typed = text(R4, {0, 1, 2});
  CHECK(*typed.eps_star == Approx(*base.eps_star).epsilon(1e-12));
  CHECK(typed.delta.isApprox(base.delta, 1e-12));
  CHECK(typed.refined_B_theta->isApprox(*base.refined_B_theta, 1e-10));
  std::vector<int> p{0, 1, 2};
  int tried = 0;
  while (std::next_permutation(p.begin(), p.end())) {
    Eigen::MatrixXd U(3, 3);
    for (int i = 0; i < 3; ++i) U.row(i) = (i == 1 ? -1.0 : 1.0) * R4.row(p[i]);  // signs free
    const esv::Guarantee g = text(U, p);
    INFO("rows in order " << p[0] << p[1] << p[2]);
    REQUIRE(g.eps_star.has_value());
    CHECK(*g.eps_star == Approx(*base.eps_star).epsilon(1e-12));
    for (int i = 0; i < 3; ++i) {
      CHECK(g.h_bar(i) == Approx(base.h_bar(p[i])).epsilon(1e-12));
      CHECK(g.delta(i) == Approx(base.delta(p[i])).epsilon(1e-12));
      CHECK((*g.refined_B)(i) == Approx((*base.refined_B)(p[i])).epsilon(1e-9));
    }
    CHECK(g.refined_B_theta->isApprox(*base.refined_B_theta, 1e-9));
    ++tried;
  }
  CHECK(tried == 5);
  // Rows reordered but the vectors not: a different design, and the bounds say so.
  Eigen::MatrixXd swapped = R4;
  swapped.row(0).swap(swapped.row(2));
  const esv::Guarantee other = text(swapped, {0, 1, 2});
  CHECK(other.delta(0) == Approx(0.002 * 0.8).epsilon(1e-6));
  CHECK(std::abs(other.delta(0) - base.delta(0)) > 1e-3);
}

TEST_CASE("bad input: plant.U and plant.channel_order", "[channels][bad-input]") {
  const std::string t = with(kIssuePlant, "#CHANNELS#", "#C#");
  auto bad = [&](const std::string& line) { return error_of(with(t, "#C#", line)); };
  CHECK_THAT(
      bad("U = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.1, 1.0]]"),
      Catch::Contains("bad.toml: plant.U: is not orthogonal: max |U U^T - I| = 0.1 > 0.001"));
  const double c = std::cos(0.1), s = std::sin(0.1);
  CHECK_THAT(bad(fmt::format("U = [[{}, {}, 0.0], [{}, {}, 0.0], [0.0, 0.0, 1.0]]", c, s, -s, c)),
             Catch::Contains("plant.U: does not diagonalise H_bar: max off-diagonal") &&
                 Catch::Contains("= 0.0497 > 0.001"));
  CHECK_THAT(bad("U = [[1.0, 0.0], [0.0, 1.0]]"),
             Catch::Contains("plant.U: is 2x2 but H_bar is 3x3"));
  CHECK_THAT(bad("channel_order = \"sorted\""), Catch::Contains("plant.channel_order"));
  CHECK_THAT(bad("channel_order = \"ascending\"\nU = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, "
                 "1.0]]"),
             Catch::Contains("plant.channel_order: give either U or channel_order"));
}

namespace {

// Rate λ of x'(t) = -δ x(t - τ): the real root of λ = δ e^(λτ) (exists for δτ < 1/e).
double delayed_rate(double delta, double tau) {
  double lambda = delta;
  for (int i = 0; i < 200; ++i) lambda = delta * std::exp(lambda * tau);
  return lambda;
}

}  // namespace

TEST_CASE("simulation and bounds agree on the pairing: each channel decays at its own rate",
          "[channels][sim]") {
  // A rotated H̄ with unsorted eigenvalues and distinct gains and delays: under `aligned` the
  // decay rates are δ = (0.06, 0.12, 0.24); the eigenvalue order would give (0.016, 0.12, 0.9).
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Matrix3d H = R.transpose() * Eigen::Vector3d(3.0, 1.5, 0.8).asDiagonal() * R;
  {
    std::string t = R"(
version = 1
[plant]
theta_lo = [-1.0, -1.0, -1.0]
theta_hi = [1.0, 1.0, 1.0]
Q_M = 0.0
H_bar = )" + matrix_toml(H) +
                    R"(
output_delay = 0.1
input_delays = [0.1, 0.2, 0.3]
mu = 0.0
[algorithm]
dither = "sine"
gains = [-0.02, -0.08, -0.3]
amplitudes = [0.2, 0.2, 0.25]
epsilon = 0.1
[guarantee]
theorem = "theorem1"
sigma0 = [1.0, 1.0, 1.0]
sigma = [2.0, 2.0, 2.0]
[simulation]
horizon = 45.0
steps_per_period = 16
[simulation.delay]
kind = "none"
)";
    const esv::CampaignSpec spec = esv::parse_campaign(t, "pairing.toml");
    const esv::Guarantee g = esv::compute_guarantee(spec);
    const esv::LoopSpec loop = esv::make_loop_spec(spec, 0.1);
    REQUIRE((loop.U - g.U).cwiseAbs().maxCoeff() == 0.0);  // one U for both
    esv::Case c = esv::nominal_case(spec);
    c.theta_hat0 = c.theta_star + g.U.transpose() * Eigen::Vector3d(0.5, 0.5, 0.5);  // ϑ̃0
    // Least-squares slope of ln|ϑ̃_i| over [D_M + 5, ...] while |ϑ̃_i| > 0.02 (well above the
    // dither ripple and the O(ε) offset).
    const double t0 = esv::estimator_start(loop) + 5.0;
    double sx[3] = {}, sy[3] = {}, sxx[3] = {}, sxy[3] = {}, cnt[3] = {};
    auto fit = [&](const esv::StepView& v) {
      if (v.t < t0) return;
      for (std::size_t i = 0; i < v.vartheta_err.size() && i < 3; ++i) {  // n = 3 here
        const double e = std::abs(v.vartheta_err[i]);
        if (e < 0.02) continue;
        const double y = std::log(e);
        sx[i] += v.t, sy[i] += y, sxx[i] += v.t * v.t, sxy[i] += v.t * y, cnt[i] += 1;
      }
    };
    REQUIRE(esv::simulate(loop, c, fit).status == esv::SimStatus::Completed);
    // The pairing a wrong rule would give: rates off by a factor ~4 on channels 1 and 3.
    const esv::Diagonalisation wrong = esv::diagonalise(H, esv::ChannelOrder::Ascending);
    for (int i = 0; i < 3; ++i) {
      REQUIRE(cnt[i] > 1000);
      const double slope = (cnt[i] * sxy[i] - sx[i] * sy[i]) / (cnt[i] * sxx[i] - sx[i] * sx[i]);
      const double tau = spec.plant.input_delays(i) + spec.plant.output_delay;
      const double expected = delayed_rate(g.delta(i), tau);
      INFO("channel " << i + 1 << ": fitted " << -slope << ", delta " << g.delta(i)
                      << ", delayed rate " << expected);
      CHECK(-slope == Approx(expected).epsilon(0.05));
      const double wrong_rate =
          delayed_rate(std::abs(spec.algorithm.gains(i) * wrong.h_bar(i)), tau);
      if (i != 1) CHECK(std::abs(wrong_rate / expected - 1.0) > 0.5);
    }
  }
}
