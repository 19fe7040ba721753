#include "sample/sampler.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/diagonalisation.h"
#include "core/symmetric_eigen.h"
#include "sample/permutation.h"
#include "sample/rng.h"

namespace esv {

namespace {

int dimension(const CampaignSpec& spec) {
  return static_cast<int>(spec.algorithm.gains.size() > 0 ? spec.algorithm.gains.size()
                                                          : spec.plant.theta_lo.size());
}

// Scalar dimensions of one case (the Latin hypercube stratifies each of them).
struct Dims {
  int n;
  std::uint32_t theta(int i) const { return static_cast<std::uint32_t>(i); }
  std::uint32_t q() const { return n; }
  std::uint32_t h() const { return n + 1; }
  std::uint32_t eig(int j) const { return n + 2 + j; }
  std::uint32_t profile(int k) const { return 2 * n + 2 + k; }  // k < kProfileDims
};
enum ProfileDim {
  kFamily,
  kAmpFull,
  kAmpMag,
  kAmpSign,
  kNuMix,
  kNuPick,
  kNuValue,
  kPhase,
  kDwell,
  kDwellRatio,
  kLevels,
  kProfileDims
};

// Uniform in [0, 1) for scalar dimension `dim` of case `id`.
class ScalarDraws {
 public:
  ScalarDraws(const CampaignSpec& spec, std::int64_t id, std::int64_t extremes)
      : seed_(spec.sampling.seed), id_(id) {
    latin_ = spec.sampling.design == SamplingDesign::LatinHypercube && id >= extremes;
    rank_ = static_cast<std::uint64_t>(id - extremes);
    strata_ = static_cast<std::uint64_t>(spec.sampling.cases - extremes);
  }
  double operator()(std::uint32_t dim) const {
    const double jitter = CounterRng(seed_, id_, Stream::ScalarDraw, dim).uniform(0);
    if (!latin_) return jitter;
    const IndexPermutation perm(strata_, seed_, stream_id(Stream::LatinPermutation, dim));
    const double u = (static_cast<double>(perm(rank_)) + jitter) / static_cast<double>(strata_);
    return std::min(u, std::nextafter(1.0, 0.0));
  }

 private:
  std::uint64_t seed_;
  std::int64_t id_;
  bool latin_ = false;
  std::uint64_t rank_ = 0, strata_ = 1;
};

// Pick one of `count` items with a uniform u in [0, 1).
std::size_t pick(double u, std::size_t count) {
  return std::min(count - 1, static_cast<std::size_t>(u * static_cast<double>(count)));
}

// Haar-distributed orthogonal matrix: QR of a Gaussian matrix with diag(R) made positive
// (Mezzadri 2007), so the distribution is invariant, not biased by the QR sign convention.
Eigen::MatrixXd haar_orthogonal(int n, const CounterRng& rng) {
  Eigen::MatrixXd G(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) G(i, j) = rng.normal(static_cast<std::uint64_t>(i * n + j));
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(G);
  Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd& R = qr.matrixQR();
  for (int j = 0; j < n; ++j)
    if (R(j, j) < 0) Q.col(j) = -Q.col(j);
  return Q;
}

// ΔD(t) family and parameters. Amplitude (fraction of ρ): ±1 with probability 1/2, else uniform
// in [-1, 1]. ν for sine/square: with probability 1/3 exactly a dither resonance, 1/3 within ±5% of
// one, 1/3 log-uniform in [2π/T_end, 2 max resonance]. Phase uniform in [0, 2π). Switching: minimum
// dwell log-uniform in [ε/10, 10ε], maximum dwell 1..10 times it, levels interval/extremes 1:1,
// its own seed.
DelayProfileSpec draw_delay_profile(const CampaignSpec& spec, const ScalarDraws& u, const Dims& d,
                                    std::int64_t id, double epsilon) {
  const auto& families = spec.sampling.profiles;
  if (families.empty()) return spec.simulation.delay;
  DelayProfileSpec p;
  p.kind = families[pick(u(d.profile(kFamily)), families.size())];
  const double magnitude = u(d.profile(kAmpFull)) < 0.5 ? 1.0 : u(d.profile(kAmpMag));
  p.amplitude = (u(d.profile(kAmpSign)) < 0.5 ? -1.0 : 1.0) * magnitude;
  p.phi = 2.0 * std::numbers::pi * u(d.profile(kPhase));
  p.nu = 0.0;
  p.seed = 0;
  switch (p.kind) {
    case DelayProfileKind::None:
      p.amplitude = 0.0;
      p.phi = 0.0;
      break;
    case DelayProfileKind::Constant:
      p.phi = 0.0;
      break;
    case DelayProfileKind::Sine:
    case DelayProfileKind::Square: {
      const auto res = dither_resonances(spec, epsilon);
      const double mix = u(d.profile(kNuMix));
      const double chosen = res[pick(u(d.profile(kNuPick)), res.size())];
      if (mix < 1.0 / 3.0) {
        p.nu = chosen;
      } else if (mix < 2.0 / 3.0) {
        p.nu = chosen * (1.0 + 0.1 * (u(d.profile(kNuValue)) - 0.5));
      } else {
        const double horizon = spec.simulation.horizon > 0 ? spec.simulation.horizon : 1000.0;
        const double lo = 2.0 * std::numbers::pi / horizon, hi = 2.0 * res.back();
        p.nu = lo * std::pow(hi / lo, u(d.profile(kNuValue)));
      }
      break;
    }
    case DelayProfileKind::Switching:
      p.phi = 0.0;
      p.min_dwell = epsilon * std::pow(10.0, 2.0 * u(d.profile(kDwell)) - 1.0);
      p.max_dwell = p.min_dwell * (1.0 + 9.0 * u(d.profile(kDwellRatio)));
      p.levels =
          u(d.profile(kLevels)) < 0.5 ? SwitchingLevels::Interval : SwitchingLevels::Extremes;
      p.seed = CounterRng(spec.sampling.seed, id, Stream::ProfileSeed).bits(0);
      break;
    case DelayProfileKind::MultiSine:  // the search's families: no campaign file names them
    case DelayProfileKind::Pieces:
      break;
  }
  return p;
}

}  // namespace

ExtremeCaseCounts extreme_case_levels(const CampaignSpec& spec) {
  const int n = dimension(spec);
  ExtremeCaseCounts e;
  e.corners = std::int64_t{1} << n;
  e.q_levels = spec.plant.Q_M > 0 ? 2 : 1;
  if (is_one_dimensional(spec.guarantee.theorem))
    e.curvature_levels = spec.plant.h_M > spec.plant.h_m ? 2 : 1;
  else
    e.curvature_levels = spec.plant.kappa > 0 ? (std::int64_t{1} << n) : 1;
  return e;
}

std::int64_t extreme_case_count(const CampaignSpec& spec) {
  if (!spec.sampling.include_extremes) return 0;
  return std::min(extreme_case_levels(spec).total(), spec.sampling.cases);
}

std::vector<double> dither_resonances(const CampaignSpec& spec, double epsilon) {
  if (!(epsilon > 0)) throw std::invalid_argument("dither_resonances: epsilon must be > 0");
  const int n = dimension(spec);
  const bool square = spec.algorithm.dither == Dither::Square;
  std::vector<double> w(n);
  for (int i = 0; i < n; ++i) {
    const double l = square ? std::ldexp(1.0, i) : i + 1.0;  // l_i = 2^(i-1) (eq93) or i (eq55)
    w[i] = 2.0 * std::numbers::pi * l / epsilon;
  }
  std::vector<double> r;
  for (int i = 0; i < n; ++i) {
    r.push_back(w[i]);
    r.push_back(2.0 * w[i]);
    for (int j = i + 1; j < n; ++j) {
      r.push_back(w[i] + w[j]);
      r.push_back(std::abs(w[i] - w[j]));
    }
  }
  std::sort(r.begin(), r.end());
  r.erase(std::unique(r.begin(), r.end(),
                      [](double a, double b) { return std::abs(a - b) <= 1e-12 * std::abs(b); }),
          r.end());
  return r;
}

Case draw_case(const CampaignSpec& spec, std::int64_t id, double epsilon) {
  if (id < 0 || id >= spec.sampling.cases)
    throw std::out_of_range("draw_case: case id outside [0, sampling.cases)");
  if (!(epsilon > 0)) throw std::invalid_argument("draw_case: epsilon must be > 0");
  const int n = dimension(spec);
  const auto& plant = spec.plant;
  const std::int64_t extremes = extreme_case_count(spec);
  const bool extreme = id < extremes;
  const ExtremeCaseCounts levels = extreme_case_levels(spec);
  const std::int64_t corner = id % levels.corners;
  const std::int64_t q_level = (id / levels.corners) % levels.q_levels;
  const std::int64_t k_level = id / (levels.corners * levels.q_levels);
  const ScalarDraws u(spec, id, extremes);
  const Dims d{n};

  Case c;
  c.id = id;
  c.theta_star.resize(n);
  for (int i = 0; i < n; ++i) {
    const double lo = plant.theta_lo(i), hi = plant.theta_hi(i);
    c.theta_star(i) = extreme ? (((corner >> i) & 1) ? hi : lo) : lo + u(d.theta(i)) * (hi - lo);
  }
  if (plant.Q_M > 0)
    c.Q_star = extreme ? (q_level ? plant.Q_M : -plant.Q_M) : plant.Q_M * (2.0 * u(d.q()) - 1.0);

  if (is_one_dimensional(spec.guarantee.theorem)) {
    const double magnitude = extreme ? (k_level ? plant.h_M : plant.h_m)
                                     : plant.h_m + u(d.h()) * (plant.h_M - plant.h_m);
    c.H = Eigen::MatrixXd::Constant(1, 1,
                                    plant.extremum == Extremum::Maximum ? -magnitude : magnitude);
  } else {
    c.H = plant.H_bar;
    if (plant.kappa > 0) {
      Eigen::VectorXd lambda(n);
      for (int j = 0; j < n; ++j)
        lambda(j) = extreme ? (((k_level >> j) & 1) ? plant.kappa : -plant.kappa)
                            : plant.kappa * (2.0 * u(d.eig(j)) - 1.0);
      const Eigen::MatrixXd V =
          haar_orthogonal(n, CounterRng(spec.sampling.seed, id, Stream::HaarEigenvectors));
      const Eigen::MatrixXd dH = V * lambda.asDiagonal() * V.transpose();
      c.H += 0.5 * (dH + dH.transpose());  // exactly symmetric
    }
  }
  c.theta_hat0 = spec.simulation.theta_hat0;
  c.delay = draw_delay_profile(spec, u, d, id, epsilon);
  if (extreme)
    c.tag = "extreme-c" + std::to_string(corner) + "-q" + std::to_string(q_level) + "-k" +
            std::to_string(k_level);
  else
    c.tag = spec.sampling.design == SamplingDesign::LatinHypercube ? "lhs" : "random";
  return c;
}

std::optional<std::string> assumption_violation(const CampaignSpec& spec, const Case& c) {
  const bool maximum = is_one_dimensional(spec.guarantee.theorem)
                           ? spec.plant.extremum == Extremum::Maximum
                           : plant_diagonalisation(spec.plant).h_bar.maxCoeff() < 0;
  const Eigen::VectorXd h = symmetric_eigenvalues(c.H);
  if (!maximum && !(h.minCoeff() > 0))
    return "H not positive definite (smallest eigenvalue " + std::to_string(h.minCoeff()) + ")";
  if (maximum && !(h.maxCoeff() < 0))
    return "H not negative definite (largest eigenvalue " + std::to_string(h.maxCoeff()) + ")";
  return std::nullopt;
}

bool is_audited(const CampaignSpec& spec, std::int64_t id) {
  return CounterRng(spec.sampling.seed, id, Stream::Audit).uniform(0) < spec.checks.audit_fraction;
}

}  // namespace esv
