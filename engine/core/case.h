// Case: one fully specified closed loop to simulate: the true plant drawn inside the assumed
// bounds (or the campaign's nominal one), its ΔD(t) profile and initial estimate.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>

#include "core/campaign_spec.h"

namespace esv {

struct Case {
  std::int64_t id = -1;          // index in the campaign; -1 = nominal case
  Eigen::VectorXd theta_star;    // true θ*
  double Q_star = 0.0;           // true Q*
  Eigen::MatrixXd H;             // true H = H̄ + ΔH (1-D: [[h]])
  Eigen::VectorXd theta_hat0;    // θ̂(s) for s <= D_M
  DelayProfileSpec delay;        // ΔD(t); amplitude is a fraction of ρ = μ ε
  std::string tag;               // e.g. "corner", "extreme-kappa", "random"
};

}  // namespace esv
