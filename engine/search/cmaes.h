// CMA-ES (Hansen's (μ/μ_w, λ) covariance matrix adaptation evolution strategy, "The CMA
// Evolution Strategy: A Tutorial", 2016, default parameters) on the unit box [0, 1]^d, written
// once for the worst-case search (docs/falsify.md) and tested on functions with known optima.
//
// Why this and not NLopt's CRS2/ISRES/ESCH: those call the objective one point at a time from
// inside the library, so the simulations could not run in parallel batches; CMA-ES asks for a
// whole generation (λ points) at once, which the falsify driver evaluates on every thread, and
// it is the falsification community's standard (Breach). Its random numbers come from the
// counter RNG (sample/rng.h) keyed by (seed, generation, index), so a run is bitwise the same for
// any thread count: the optimiser itself is sequential, only the evaluations are parallel.
//
// Box: a candidate is mirrored into [0, 1] (x -> reflect) before evaluation, and the mirrored
// point is the one the update uses, so every point ever evaluated lies in the box.
// Minimises; ask() / tell() as in the pycma interface.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

namespace esv {

class Cmaes {
 public:
  // d >= 1 coordinates, start mean m0 (in the box), initial step sigma0 (box units), lambda <= 0:
  // the default 4 + floor(3 ln d).
  Cmaes(Eigen::VectorXd m0, double sigma0, std::uint64_t seed, int lambda = 0);

  // The next generation's λ points, each in [0, 1]^d.
  const std::vector<Eigen::VectorXd>& ask();
  // Their values (same order as ask() gave them; NaN counts as +inf).
  void tell(const std::vector<double>& values);

  int lambda() const { return lambda_; }
  int dimension() const { return d_; }
  double sigma() const { return sigma_; }
  std::int64_t generation() const { return generation_; }
  // True when the search has stalled: step below 1e-10 or the values of the last generation all
  // equal (flat), or the covariance lost its conditioning.
  bool stalled() const { return stalled_; }
  const Eigen::VectorXd& best_point() const { return best_x_; }
  double best_value() const { return best_f_; }
  const Eigen::VectorXd& mean() const { return m_; }

 private:
  void decompose();
  int d_, lambda_, mu_;
  Eigen::VectorXd weights_;
  double mueff_, cc_, cs_, c1_, cmu_, damps_, chi_n_;
  Eigen::VectorXd m_, pc_, ps_;
  Eigen::MatrixXd C_, B_;
  Eigen::VectorXd D_;
  double sigma_;
  std::uint64_t seed_;
  std::int64_t generation_ = 0, eigen_generation_ = 0;
  std::vector<Eigen::VectorXd> x_;
  bool asked_ = false, stalled_ = false;
  Eigen::VectorXd best_x_;
  double best_f_;
};

// Mirror x into [0, 1] (period-2 reflection: ... 1.2 -> 0.8, -0.3 -> 0.3 ...).
double reflect_unit(double x);

}  // namespace esv
