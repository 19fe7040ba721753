#include "bounds/assumptions.h"

#include <fmt/core.h>
#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "core/input_error.h"

namespace esv {

namespace {

std::string join(const Eigen::VectorXd& v) {
  std::vector<double> x(v.data(), v.data() + v.size());
  return fmt::format("[{}]", fmt::join(x, ", "));
}

[[noreturn]] void fail(const CampaignSpec& spec, const std::string& key, const std::string& why) {
  throw InputError(spec.source_file, key, why);
}

void require_size(const CampaignSpec& spec, const std::string& key, Eigen::Index size, int n) {
  if (size != n) fail(spec, key, fmt::format("has {} entries, expected n = {}", size, n));
}

}  // namespace

std::optional<std::vector<int>> commensurable_multipliers(const Eigen::VectorXd& nominal_delay,
                                                          double tol, int max_multiplier) {
  const Eigen::Index n = nominal_delay.size();
  for (int m1 = 1; m1 <= max_multiplier; ++m1) {
    std::vector<int> m(n);
    bool ok = true;
    for (Eigen::Index i = 0; i < n && ok; ++i) {
      const double mi = m1 * nominal_delay(i) / nominal_delay(0);  // eq61a: m_i D̄_1 = m_1 D̄_i
      const double r = std::round(mi);
      ok = r >= 1.0 && r <= max_multiplier && std::abs(mi - r) <= tol * mi;
      if (ok) m[i] = static_cast<int>(r);
    }
    if (ok) return m;  // the first m_1 that works gives the smallest m (all m_i scale with m_1)
  }
  return std::nullopt;
}

double epsilon_from_q(const Eigen::VectorXd& nominal_delay, const std::vector<int>& m, int q) {
  return nominal_delay(0) / (static_cast<double>(q) * m[0]);  // eq34 / eq85
}

std::optional<long long> admissible_q(const Eigen::VectorXd& nominal_delay,
                                      const std::vector<int>& m, double epsilon, double tol) {
  if (!(epsilon > 0.0)) return std::nullopt;
  const double q = nominal_delay(0) / (m[0] * epsilon);
  const double r = std::round(q);
  if (r < 1.0 || std::abs(q - r) > tol * q) return std::nullopt;
  return static_cast<long long>(r);
}

std::optional<double> largest_admissible_epsilon(const Eigen::VectorXd& nominal_delay,
                                                 const std::vector<int>& m, double eps) {
  if (!(eps > 0.0)) return std::nullopt;
  const double q = std::ceil(nominal_delay(0) / (m[0] * eps) * (1.0 - 1e-15));
  return nominal_delay(0) / (std::max(1.0, q) * m[0]);
}

CheckedInputs check_assumptions(const CampaignSpec& spec, FormulaVariant variant) {
  const PlantBounds& p = spec.plant;
  const AlgorithmSpec& alg = spec.algorithm;
  const GuaranteeSpec& gs = spec.guarantee;
  const Theorem th = gs.theorem;
  const int n = static_cast<int>(alg.gains.size());
  if (n < 1) fail(spec, "algorithm.gains", "must have at least one entry");
  require_size(spec, "algorithm.amplitudes", alg.amplitudes.size(), n);
  require_size(spec, "guarantee.sigma0", gs.sigma0.size(), n);
  require_size(spec, "guarantee.sigma", gs.sigma.size(), n);
  const bool sampled = is_sampled(th);

  // Which dither each result is about (Sections 3 and 4).
  if (sampled && alg.dither != Dither::Square)
    fail(spec, "algorithm.dither",
         fmt::format("{} is about the square dither (eq93)", to_string(th)));
  if (!sampled && alg.dither != Dither::Sine)
    fail(spec, "algorithm.dither",
         fmt::format("{} is about the sine dither (eq55)", to_string(th)));
  if (is_one_dimensional(th) && n != 1)
    fail(spec, "algorithm.gains", fmt::format("{} is for a 1-D map; n = {}", to_string(th), n));

  for (int i = 0; i < n; ++i)
    if (!(alg.amplitudes(i) != 0.0))
      fail(spec, "algorithm.amplitudes", fmt::format("a_{} must be non-zero (eq55, eq93)", i + 1));
  for (int i = 0; i < n; ++i) {
    if (!(gs.sigma0(i) > 0.0))
      fail(spec, "guarantee.sigma0",
           fmt::format("sigma0_{} = {} must be > 0", i + 1, gs.sigma0(i)));
    if (!(gs.sigma(i) > gs.sigma0(i)))
      fail(spec, "guarantee.sigma",
           fmt::format("sigma_{} = {} must exceed sigma0_{} = {}", i + 1, gs.sigma(i), i + 1,
                       gs.sigma0(i)));
  }
  if (!(p.Q_M >= 0.0)) fail(spec, "plant.Q_M", "must be >= 0 (A3)");
  if (!(p.mu >= 0.0)) fail(spec, "plant.mu", "must be >= 0 (eq21a)");
  if (!(gs.beta > 0.0)) fail(spec, "guarantee.beta", "must be > 0 (Remark 3)");
  if (!(gs.gamma > 0.0)) fail(spec, "guarantee.gamma", "must be > 0 (Remark 3)");
  if (!(gs.commensurability_tol > 0.0 && gs.commensurability_tol < 0.1))
    fail(spec, "guarantee.commensurability_tol", "must be in (0, 0.1)");
  if (gs.max_multiplier < 1) fail(spec, "guarantee.max_multiplier", "must be >= 1");

  // Delays: D > 0, D_i^in > 0 (Section 3); D_i > 0 and no output delay (Section 4).
  require_size(spec, "plant.input_delays", p.input_delays.size(), n);
  for (int i = 0; i < n; ++i)
    if (!(p.input_delays(i) > 0.0))
      fail(spec, "plant.input_delays",
           fmt::format("delay {} = {} must be > 0", i + 1, p.input_delays(i)));
  if (sampled) {
    if (p.output_delay != 0.0)
      fail(spec, "plant.output_delay",
           "the sampled-data results assume no output delay (Section 4)");
    if (p.mu != 0.0)
      fail(spec, "plant.mu", "the sampled-data results have constant delays (rho = 0): set mu = 0");
  } else if (!(p.output_delay > 0.0)) {
    fail(spec, "plant.output_delay", "D must be > 0 (eq1)");
  }

  CheckedInputs out;
  FormulaInputs& f = out.formula;
  f.theorem = th;
  f.variant = variant;
  f.n = n;
  f.k = alg.gains;
  f.a = alg.amplitudes;
  f.Q_M = p.Q_M;
  f.mu = p.mu;
  f.nominal_delay =
      sampled ? p.input_delays : (p.input_delays.array() + p.output_delay).matrix();  // eq40a

  if (is_one_dimensional(th)) {
    if (!(p.h_m > 0.0)) fail(spec, "plant.h_m", "must be > 0 (eq75)");
    if (!(p.h_M >= p.h_m))
      fail(spec, "plant.h_M", fmt::format("must be >= h_m = {} (eq75)", p.h_m));
    const double sign = p.extremum == Extremum::Minimum ? 1.0 : -1.0;
    if (!(alg.gains(0) * sign < 0.0))
      fail(spec, "algorithm.gains",
           fmt::format("k = {} must have the sign that makes k h < 0 ({})", alg.gains(0),
                       p.extremum == Extremum::Minimum ? "minimum: k < 0" : "maximum: k > 0"));
    f.h_m = p.h_m;
    f.h_M = p.h_M;
    f.h_abs = Eigen::VectorXd::Constant(1, 0.5 * (p.h_m + p.h_M));
    out.diag.U = Eigen::MatrixXd::Identity(1, 1);
    out.diag.h_bar = Eigen::VectorXd::Constant(1, sign * 0.5 * (p.h_m + p.h_M));
    out.diag.coordinate = {0};
    out.diag.rule = "one-dimensional: U = 1";
    out.multipliers = {1};
    out.needs_admissible_epsilon = false;
    out.epsilon_rule = th == Theorem::Corollary2
                           ? "any epsilon > 0 (phase-shifted dither, Corollary 2)"
                           : "any epsilon > 0 (eq83b, Corollary 3)";
    return out;
  }

  // Theorems 1, 2: A4 and the gains.
  if (p.H_bar.rows() != n || p.H_bar.cols() != n)
    fail(spec, "plant.H_bar", fmt::format("must be {} x {}", n, n));
  try {
    out.diag = plant_diagonalisation(p);
  } catch (const std::invalid_argument& e) {
    fail(spec, p.U ? "plant.U" : "plant.H_bar", e.what());
  }
  // A diagonal H̄ reads as channel i = θ_i; an explicit U or order that pairs otherwise is
  // allowed, but the per-channel vectors then do not follow θ's coordinates.
  if (!out.diag.identity_pairing() && is_diagonal(p.H_bar)) {
    std::string pairs;
    for (int i = 0; i < n; ++i)
      if (out.diag.coordinate[i] != i)
        pairs += fmt::format("{}channel {} <-> theta_{}", pairs.empty() ? "" : ", ", i + 1,
                             out.diag.coordinate[i] + 1);
    out.pairing_warning = fmt::format(
        "H_bar is diagonal but {} pairs {}: gains, amplitudes, input_delays, sigma0 and sigma are "
        "per channel, not per theta coordinate",
        p.U ? "plant.U" : fmt::format("plant.channel_order = {}", to_string(p.channel_order)),
        pairs);
  }
  const Eigen::VectorXd& hb = out.diag.h_bar;
  const bool pos = (hb.array() > 0.0).all(), neg = (hb.array() < 0.0).all();
  if (!pos && !neg)
    fail(spec, "plant.H_bar", fmt::format("must be definite (A4); eigenvalues {}", join(hb)));
  for (int i = 0; i < n; ++i)
    if (!(alg.gains(i) * hb(i) < 0.0))
      fail(spec, "algorithm.gains",
           fmt::format("k_{} h_bar_{} = {} * {} must be < 0 (K diag(h_bar) Hurwitz, eq23a)", i + 1,
                       i + 1, alg.gains(i), hb(i)));
  if (!(p.kappa >= 0.0)) fail(spec, "plant.kappa", "must be >= 0 (A4)");
  const double min_h = hb.cwiseAbs().minCoeff();
  if (p.kappa >= min_h)
    out.warnings.push_back(fmt::format(
        "kappa = {} >= min |h_bar_i| = {:.6g}: H_bar + Delta H may be indefinite (A4 needs H "
        "definite)",
        p.kappa, min_h));
  f.h_abs = hb.cwiseAbs();
  f.kappa = p.kappa;

  // A1: commensurable nominal delays.
  const auto m =
      commensurable_multipliers(f.nominal_delay, gs.commensurability_tol, gs.max_multiplier);
  if (!m)
    fail(spec, "plant.input_delays",
         fmt::format("nominal delays {} are not commensurable (A1) within relative tolerance {} "
                     "and multipliers up to {}",
                     join(f.nominal_delay), gs.commensurability_tol, gs.max_multiplier));
  out.multipliers = *m;
  const bool equal_delays = (f.nominal_delay.array() == f.nominal_delay(0)).all();
  if (th == Theorem::Theorem2 && equal_delays) {
    out.needs_admissible_epsilon = false;
    out.epsilon_rule = "any epsilon > 0 (single input delay, remark after Theorem 2)";
  } else {
    out.needs_admissible_epsilon = true;
    out.epsilon_rule = fmt::format("epsilon = {} / (q * {}), q in N ({})", f.nominal_delay(0),
                                   (*m)[0], th == Theorem::Theorem1 ? "A5, eq34" : "eq85");
  }
  return out;
}

}  // namespace esv
