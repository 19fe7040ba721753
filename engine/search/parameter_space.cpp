#include "search/parameter_space.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/delay_profile.h"
#include "core/symmetric_eigen.h"
#include "sample/sampler.h"

namespace esv {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kShrink = 1.0 - 1e-12;  // keeps rounding inside closed bounds
double clamp01(double x) { return std::isnan(x) ? 0.5 : std::clamp(x, 0.0, 1.0); }
int pairs(int n) { return n * (n - 1) / 2; }
}  // namespace

const char* to_string(DelayFamily f) {
  switch (f) {
    case DelayFamily::None:
      return "none";
    case DelayFamily::MultiSine:
      return "multisine";
    case DelayFamily::BangBang:
      return "bangbang";
    case DelayFamily::Switching:
      return "switching";
  }
  return "?";
}

SearchSpace::SearchSpace(const CampaignSpec& spec, const Guarantee& g, double horizon, double rho)
    : n_(g.n), spec_(spec), U_(g.U), sigma0_(g.sigma0), horizon_(horizon), rho_(rho) {
  const bool one_d = is_one_dimensional(spec.guarantee.theorem);
  plant_dims_ = n_ + (spec.plant.Q_M > 0 ? 1 : 0) + n_;
  if (one_d)
    plant_dims_ += spec.plant.h_M > spec.plant.h_m ? 1 : 0;
  else if (spec.plant.kappa > 0)
    plant_dims_ += n_ + pairs(n_);
  if (rho > 0) {
    resonances_ = dither_resonances(spec, g.epsilon);
    const std::size_t base = resonances_.size();
    for (std::size_t k = 0; k < base && k < static_cast<std::size_t>(n_); ++k)
      resonances_.push_back(
          3.0 * 2.0 * kPi *
          (is_sampled(spec.guarantee.theorem) ? std::ldexp(1.0, static_cast<int>(k)) : k + 1.0) /
          g.epsilon);
    std::sort(resonances_.begin(), resonances_.end());
    nu_lo_ = 2.0 * kPi / horizon;
    nu_hi_ = 4.0 * resonances_.back();
    families_ = {DelayFamily::MultiSine, DelayFamily::BangBang, DelayFamily::Switching};
  } else {
    families_ = {DelayFamily::None};
  }
}

int SearchSpace::dimension(DelayFamily f) const {
  switch (f) {
    case DelayFamily::None:
      return plant_dims_;
    case DelayFamily::MultiSine:
      return plant_dims_ + 4 * kSines;
    case DelayFamily::BangBang:
      return plant_dims_ + 4;
    case DelayFamily::Switching:
      return plant_dims_ + 2 * kSwitches + 1;
  }
  return plant_dims_;
}

double SearchSpace::frequency(double ua, double ub) const {
  constexpr double kResonant = 0.7;
  if (ua < kResonant) {
    const auto r = std::min(resonances_.size() - 1,
                            static_cast<std::size_t>(ua / kResonant * resonances_.size()));
    // Locked (no detuning) on the middle half of u_b: a positive share of the box, so that
    // neither the search nor random sampling needs to hit a needle; detuned up to ±2% outside.
    const double off = std::max(0.0, std::abs(ub - 0.5) - 0.25) / 0.25;
    return resonances_[r] * (1.0 + std::copysign(0.02 * off * off, ub - 0.5));
  }
  return nu_lo_ * std::pow(nu_hi_ / nu_lo_, ub);
}

Case SearchSpace::decode(std::span<const double> raw, DelayFamily f, std::int64_t id) const {
  std::vector<double> u(raw.size());
  for (std::size_t k = 0; k < raw.size(); ++k) u[k] = clamp01(raw[k]);
  if (static_cast<int>(u.size()) != dimension(f))
    throw std::invalid_argument("SearchSpace::decode: point of the wrong dimension");
  std::size_t k = 0;
  const auto next = [&]() { return u[k++]; };
  const auto& plant = spec_.plant;
  Case c;
  c.id = id;
  c.tag = std::string("search-") + to_string(f);
  c.theta_star.resize(n_);
  for (int i = 0; i < n_; ++i)
    c.theta_star(i) = plant.theta_lo(i) + next() * (plant.theta_hi(i) - plant.theta_lo(i));
  if (plant.Q_M > 0) c.Q_star = plant.Q_M * (2.0 * next() - 1.0);
  if (is_one_dimensional(spec_.guarantee.theorem)) {
    double h = plant.h_m;
    if (plant.h_M > plant.h_m)
      h = std::min(plant.h_M, plant.h_m + next() * (plant.h_M - plant.h_m));
    c.H = Eigen::MatrixXd::Constant(1, 1, plant.extremum == Extremum::Maximum ? -h : h);
  } else {
    c.H = plant.H_bar;
    if (plant.kappa > 0) {
      Eigen::VectorXd lambda(n_);
      for (int j = 0; j < n_; ++j) lambda(j) = plant.kappa * (2.0 * next() - 1.0) * kShrink;
      Eigen::MatrixXd V = Eigen::MatrixXd::Identity(n_, n_);
      for (int a = 0; a < n_; ++a)
        for (int b = a + 1; b < n_; ++b) {
          const double angle = kPi * next();
          Eigen::MatrixXd G = Eigen::MatrixXd::Identity(n_, n_);
          G(a, a) = G(b, b) = std::cos(angle);
          G(a, b) = -std::sin(angle);
          G(b, a) = std::sin(angle);
          V = V * G;
        }
      const Eigen::MatrixXd dH = V * lambda.asDiagonal() * V.transpose();
      c.H += 0.5 * (dH + dH.transpose());
    }
  }
  Eigen::VectorXd start(n_);
  for (int i = 0; i < n_; ++i) start(i) = sigma0_(i) * (2.0 * next() - 1.0) * kShrink;
  c.theta_hat0 = c.theta_star + U_.transpose() * start;

  DelayProfileSpec& d = c.delay;
  d.amplitude = 1.0;
  switch (f) {
    case DelayFamily::None:
      d.kind = DelayProfileKind::None;
      d.amplitude = 0.0;
      break;
    case DelayFamily::MultiSine: {
      d.kind = DelayProfileKind::MultiSine;
      double sum = 0.0;
      for (int j = 0; j < kSines; ++j) {
        const double ua = next(), ub = next();
        d.frequencies.push_back(frequency(ua, ub));
        d.phases.push_back(2.0 * kPi * next());
        d.coefficients.push_back(2.0 * next() - 1.0);
        sum += std::abs(d.coefficients.back());
      }
      if (sum > 1.0)
        for (double& x : d.coefficients) x = x / sum * kShrink;
      break;
    }
    case DelayFamily::BangBang: {
      d.kind = DelayProfileKind::Pieces;
      const double ua = next(), ub = next();
      d.period = 2.0 * kPi / frequency(ua, ub);
      const double duty = 0.05 + 0.9 * next();
      d.phi = 2.0 * kPi * next();
      d.breaks = {0.0, duty};
      d.piece_levels = {1.0, -1.0};
      break;
    }
    case DelayFamily::Switching: {
      // One period longer than the horizon: kSwitches free times, then the last level held.
      d.kind = DelayProfileKind::Pieces;
      d.period = 2.0 * horizon_;
      d.phi = 0.0;
      std::vector<double> times(kSwitches);
      for (double& t : times) t = 0.5 * next();  // fractions of the period: [0, T_end]
      std::vector<double> levels(kSwitches + 1);
      for (double& l : levels) l = 2.0 * next() - 1.0;
      std::sort(times.begin(), times.end());
      d.breaks = {0.0};
      d.piece_levels = {levels[0]};
      for (int j = 0; j < kSwitches; ++j)
        if (times[j] > d.breaks.back()) {  // equal times merge: ascending strictly
          d.breaks.push_back(times[j]);
          d.piece_levels.push_back(levels[j + 1]);
        }
      break;
    }
  }
  return c;
}

std::optional<std::string> outside_theorem(const CampaignSpec& spec, const Guarantee& g,
                                           const Case& c, double rho, double horizon) {
  const auto& p = spec.plant;
  const int n = g.n;
  for (int i = 0; i < n; ++i)
    if (!(c.theta_star(i) >= p.theta_lo(i) && c.theta_star(i) <= p.theta_hi(i)))
      return "theta_star outside its box (A2)";
  if (!(std::abs(c.Q_star) <= p.Q_M)) return "|Q*| above Q_M (A3)";
  if (is_one_dimensional(spec.guarantee.theorem)) {
    const double h = std::abs(c.H(0, 0));
    if (!(h >= p.h_m && h <= p.h_M)) return "|h| outside [h_m, h_M]";
    if ((c.H(0, 0) < 0) != (p.extremum == Extremum::Maximum)) return "h of the wrong sign";
  } else {
    const Eigen::MatrixXd dH = c.H - p.H_bar;
    if (!((dH - dH.transpose()).cwiseAbs().maxCoeff() <= 0.0)) return "Delta H not symmetric";
    const Eigen::VectorXd ev = symmetric_eigenvalues(dH);
    if (!(ev.cwiseAbs().maxCoeff() <= p.kappa * (1 + 1e-12) + 1e-15))
      return "||Delta H||_2 above kappa (A4)";
  }
  const Eigen::VectorXd start = (g.U * (c.theta_hat0 - c.theta_star)).cwiseAbs();
  for (int i = 0; i < n; ++i)
    if (!(start(i) <= g.sigma0(i))) return "|vartheta_err(D_M)| above sigma0 (eq65a)";
  // |ΔD| <= ρ: the profile's own bound, and its values on a fine grid.
  DelayProfile profile(c.delay, rho, 1e-3);
  if (!(profile.bound() <= rho * (1 + 1e-12))) return "profile bound above rho";
  for (int k = 0; k <= 20000; ++k) {
    const double t = horizon * k / 20000.0;
    if (!(std::abs(profile(t)) <= rho * (1 + 1e-12))) return "|Delta D(t)| above rho";
  }
  return std::nullopt;
}

}  // namespace esv
