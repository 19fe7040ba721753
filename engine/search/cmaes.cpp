#include "search/cmaes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "core/symmetric_eigen.h"
#include "sample/rng.h"

namespace esv {

namespace {
// Stream of the optimiser's normals (sample/rng.h: a new quantity gets a new id).
constexpr std::uint32_t kCmaesStream = 0x434d4145u;  // "CMAE"
}  // namespace

double reflect_unit(double x) {
  if (!std::isfinite(x)) return 0.5;
  double r = std::fmod(std::abs(x), 2.0);  // |x| mod 2 in [0, 2)
  return r <= 1.0 ? r : 2.0 - r;
}

Cmaes::Cmaes(Eigen::VectorXd m0, double sigma0, std::uint64_t seed, int lambda)
    : d_(static_cast<int>(m0.size())),
      m_(std::move(m0)),
      sigma_(sigma0),
      seed_(seed),
      best_f_(std::numeric_limits<double>::infinity()) {
  if (d_ < 1) throw std::invalid_argument("Cmaes: dimension must be >= 1");
  if (!(sigma0 > 0)) throw std::invalid_argument("Cmaes: sigma0 must be > 0");
  const double d = d_;
  lambda_ = lambda > 0 ? lambda : 4 + static_cast<int>(std::floor(3.0 * std::log(d)));
  lambda_ = std::max(lambda_, 2);
  mu_ = lambda_ / 2;
  weights_.resize(mu_);
  for (int i = 0; i < mu_; ++i) weights_(i) = std::log((lambda_ + 1.0) / 2.0) - std::log(i + 1.0);
  weights_ /= weights_.sum();
  mueff_ = 1.0 / weights_.squaredNorm();
  cc_ = (4.0 + mueff_ / d) / (d + 4.0 + 2.0 * mueff_ / d);
  cs_ = (mueff_ + 2.0) / (d + mueff_ + 5.0);
  c1_ = 2.0 / ((d + 1.3) * (d + 1.3) + mueff_);
  cmu_ =
      std::min(1.0 - c1_, 2.0 * (mueff_ - 2.0 + 1.0 / mueff_) / ((d + 2.0) * (d + 2.0) + mueff_));
  damps_ = 1.0 + 2.0 * std::max(0.0, std::sqrt((mueff_ - 1.0) / (d + 1.0)) - 1.0) + cs_;
  chi_n_ = std::sqrt(d) * (1.0 - 1.0 / (4.0 * d) + 1.0 / (21.0 * d * d));
  pc_ = ps_ = Eigen::VectorXd::Zero(d_);
  C_ = B_ = Eigen::MatrixXd::Identity(d_, d_);
  D_ = Eigen::VectorXd::Ones(d_);
  for (int i = 0; i < d_; ++i) m_(i) = reflect_unit(m_(i));
  best_x_ = m_;
}

const std::vector<Eigen::VectorXd>& Cmaes::ask() {
  x_.assign(lambda_, Eigen::VectorXd(d_));
  for (int k = 0; k < lambda_; ++k) {
    // Normals of point k of this generation: a pure function of (seed, generation, k).
    const CounterRng rng(seed_, generation_, kCmaesStream + 0u);
    Eigen::VectorXd z(d_);
    for (int i = 0; i < d_; ++i)
      z(i) = rng.normal(static_cast<std::uint64_t>(k) * static_cast<std::uint64_t>(d_ + 1) +
                        static_cast<std::uint64_t>(i));
    Eigen::VectorXd x = m_ + sigma_ * (B_ * D_.cwiseProduct(z));
    for (int i = 0; i < d_; ++i) x(i) = reflect_unit(x(i));
    x_[static_cast<std::size_t>(k)] = x;
  }
  asked_ = true;
  return x_;
}

void Cmaes::tell(const std::vector<double>& values) {
  if (!asked_ || static_cast<int>(values.size()) != lambda_)
    throw std::logic_error("Cmaes::tell: values of no asked generation");
  asked_ = false;
  std::vector<double> f(values);
  for (double& v : f)
    if (std::isnan(v)) v = std::numeric_limits<double>::infinity();
  std::vector<int> order(lambda_);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return f[a] < f[b]; });
  if (f[order[0]] < best_f_) {
    best_f_ = f[order[0]];
    best_x_ = x_[static_cast<std::size_t>(order[0])];
  }
  const Eigen::VectorXd old = m_;
  m_.setZero();
  for (int i = 0; i < mu_; ++i) m_ += weights_(i) * x_[static_cast<std::size_t>(order[i])];
  const Eigen::VectorXd y = (m_ - old) / sigma_;
  // C^(-1/2) y = B D^-1 B^T y.
  const Eigen::VectorXd cy = B_ * (B_.transpose() * y).cwiseQuotient(D_);
  ps_ = (1.0 - cs_) * ps_ + std::sqrt(cs_ * (2.0 - cs_) * mueff_) * cy;
  const double gen = static_cast<double>(generation_ + 1);
  const bool hsig = ps_.norm() / std::sqrt(1.0 - std::pow(1.0 - cs_, 2.0 * gen)) / chi_n_ <
                    1.4 + 2.0 / (d_ + 1.0);
  pc_ = (1.0 - cc_) * pc_ + (hsig ? std::sqrt(cc_ * (2.0 - cc_) * mueff_) : 0.0) * y;
  Eigen::MatrixXd rank_mu = Eigen::MatrixXd::Zero(d_, d_);
  for (int i = 0; i < mu_; ++i) {
    const Eigen::VectorXd yi = (x_[static_cast<std::size_t>(order[i])] - old) / sigma_;
    rank_mu += weights_(i) * yi * yi.transpose();
  }
  C_ = (1.0 - c1_ - cmu_) * C_ +
       c1_ * (pc_ * pc_.transpose() + (hsig ? 0.0 : cc_ * (2.0 - cc_)) * C_) + cmu_ * rank_mu;
  sigma_ *= std::exp((cs_ / damps_) * (ps_.norm() / chi_n_ - 1.0));
  sigma_ = std::min(sigma_, 1.0);  // the box is 1 wide: a larger step only mirrors
  ++generation_;
  // Eigendecomposition every few generations (the tutorial's lazy update).
  if (generation_ - eigen_generation_ > lambda_ / (c1_ + cmu_) / d_ / 10.0) decompose();
  const bool flat = f[order[0]] == f[order[lambda_ - 1]];
  stalled_ = sigma_ * D_.maxCoeff() < 1e-10 || flat || !(D_.maxCoeff() < 1e7 * D_.minCoeff());
}

void Cmaes::decompose() {
  eigen_generation_ = generation_;
  C_ = 0.5 * (C_ + C_.transpose());
  const SymmetricEigen es = symmetric_eigen(C_);
  B_ = es.vectors;
  D_ = es.values.cwiseMax(1e-300).cwiseSqrt();
}

}  // namespace esv
