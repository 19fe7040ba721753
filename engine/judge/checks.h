// Per-case checks as simulation observers (docs/theory.md §7). Each is called once per
// step with (t, θ̂, θ̃ = θ̂ - θ*, ϑ̃ = U θ̃, y), arrays of length n fixed at construction, and only
// reads them. They are roles, not base classes (odeint's Observer): any callable with this
// signature works, and observe_all() fans one call out to several.
//
//   EnvelopeCheck  worst |ϑ̃_i(t)| / B_i(t) from t_start (= D_M) on, for the theorem's three-window
//                  envelope B_i(t) (eq65a, eq81 and the Theorem 2 forms), and the θ-coordinate box
//                  of part (ii): |θ̃_i(t)| / Σ_j |b_ji| B_j(t); the smallest absolute margin
//                  B_i(t) - |ϑ̃_i(t)| (what the numerical audit is compared with).
//   TailMax        max |ϑ̃_i| over [T_i, T_end] (Remark 2), and max |θ̃_i| over [max T_i, T_end].
//   DecayFit       window maxima of |ϑ̃_i| (a running envelope over the dither's oscillation), then
//                  an exponential rate fitted over the transient.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace esv {

// What EnvelopeCheck found; plain data so that judging a case needs no template.
struct EnvelopeRecord {
  double worst_ratio = 0.0;  // max over t >= t_start and i of |ϑ̃_i| / B_i(t)
  int worst_coordinate = -1;
  double worst_time = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> worst_ratio_by_coordinate, worst_time_by_coordinate;
  double worst_theta_ratio = 0.0;  // max of |θ̃_i| / Σ_j |b_ji| B_j(t)
  double worst_theta_time = std::numeric_limits<double>::quiet_NaN();
  double min_margin = std::numeric_limits<double>::infinity();  // min B_i(t) - |ϑ̃_i(t)|
  bool saw_nonfinite = false;  // a NaN/inf error or bound: counted as a violation
  std::int64_t samples = 0;
};

namespace detail {
inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline double bound_ratio(double value, double bound) {
  const double a = std::abs(value);
  if (std::isinf(bound) && bound > 0) return 0.0;
  if (!(bound > 0)) return a == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  return a / bound;
}
}  // namespace detail

// Envelope: callable double(int i, double t) returning B_i(t) in ϑ-coordinates (unscaled); U the
// diagonalisation of H̄ (rows b_i·). bound_scale multiplies every bound (checks.bound_scale).
// floor (optional, length n): a lower bound of B_i(t) over t >= t_start (e.g. the ultimate part
// e^(δ_i D_iM) W_i/δ_i + g_i of the third window, if the first two windows lie above it). With it,
// a step whose |ϑ̃_i| and |θ̃_i| are so small that neither the worst ratio nor the smallest margin
// could change is recorded without evaluating the envelope: the record is bitwise the same as
// without the floor, and most steps of a long tail cost a few comparisons instead of n exp().
// With floor_window (and Envelope::lower_bound) the floor is taken per window of that length,
// so that the same holds while B_i is still far above its limit (the transient).
template <class Envelope>
class EnvelopeCheck {
 public:
  // floor_window > 0 (seconds), with an Envelope that has lower_bound(i, a, b) (a lower bound
  // of B_i over [a, b]): the floor of each window [t_start + m w, t_start + (m + 1) w] is the
  // larger of that bound and the constant floor, so that the floor test also holds during the
  // transient, where B_i is far above its floor (advance_floor).
  EnvelopeCheck(int n, Envelope envelope, Eigen::MatrixXd U, double t_start,
                double bound_scale = 1.0, std::vector<double> floor = {}, double floor_window = 0)
      : n_(n),
        envelope_(std::move(envelope)),
        absU_(U.cwiseAbs()),
        t_start_(t_start),
        scale_(bound_scale),
        bound_(n),
        floor_(std::move(floor)) {
    rec_.worst_ratio_by_coordinate.assign(n, 0.0);
    rec_.worst_time_by_coordinate.assign(n, std::numeric_limits<double>::quiet_NaN());
    if (!floor_.empty()) {
      if (static_cast<int>(floor_.size()) != n) floor_.clear();  // unusable: check every step
      for (double& f : floor_) f *= scale_;
      base_floor_ = floor_;
      set_theta_floor();
      if constexpr (requires(const Envelope& e) { e.lower_bound(0, 0.0, 0.0); })
        if (!floor_.empty() && floor_window > 0 && std::isfinite(floor_window)) {
          floor_window_ = floor_window;
          floor_until_ = t_start_;  // the first step takes its window's floor
        }
    }
  }

  void operator()(double t, const double* /*theta_hat*/, const double* theta_err,
                  const double* vartheta_err, double /*y*/) {
    if (t < t_start_) return;
    ++rec_.samples;
    if (floor_.empty()) return update(t, theta_err, vartheta_err);
    if (t >= floor_until_) advance_floor(t);
    if (cannot_change(theta_err, vartheta_err)) return;
    update(t, theta_err, vartheta_err);
  }

  // The floors of the window holding t (t >= t_start, t >= floor_until()): each B_i is at least
  // max(constant floor, scale lower_bound(i, a, b)) there, so the floor test stays exact. Once
  // every window bound is within 1e-6 of the constant floor, the constant floor stays
  // (floor_until() = +inf). The window is a function of t alone, whatever the calls before.
  void advance_floor(double t) {
    if constexpr (requires(const Envelope& e) { e.lower_bound(0, 0.0, 0.0); }) {
      if (!(t >= floor_until_) || !std::isfinite(t)) return;
      double m = std::floor((t - t_start_) / floor_window_);
      const auto edge = [&](double k) { return t_start_ + k * floor_window_; };
      while (m > 0 && edge(m) > t) --m;  // rounding: t in [edge(m), edge(m + 1))
      while (edge(m + 1) <= t) ++m;
      const double a = edge(m), b = edge(m + 1);
      bool settled = true;
      for (int i = 0; i < n_; ++i) {
        const double bound = scale_ * envelope_.lower_bound(i, a, b);
        const double base = base_floor_[static_cast<std::size_t>(i)];
        floor_[static_cast<std::size_t>(i)] = bound > base ? bound : base;
        if (!(bound <= base * (1 + 1e-6))) settled = false;
      }
      if (settled) floor_ = base_floor_;
      set_theta_floor();
      floor_until_ = settled ? std::numeric_limits<double>::infinity() : b;
    } else {
      (void)t;
    }
  }
  // The time from which advance_floor() must be called before the floor test (+inf: never).
  double floor_until() const { return floor_until_; }

  // The exact path of one step at t >= t_start (envelope evaluated, record updated), without the
  // sample count or the floor test: for a caller that did both itself, lane-wide
  // (judge/batched_case_checks.h), and adds its count with add_samples().
  void update(double t, const double* theta_err, const double* vartheta_err) {
    for (int i = 0; i < n_; ++i) {
      const double b = scale_ * envelope_(i, t);
      bound_[i] = b;
      const double e = vartheta_err[i];
      if (!std::isfinite(e) || std::isnan(b)) {
        rec_.saw_nonfinite = true;
        record(i, t, std::numeric_limits<double>::infinity());
        rec_.min_margin = -std::numeric_limits<double>::infinity();
        continue;
      }
      record(i, t, detail::bound_ratio(e, b));
      const double margin = b - std::abs(e);
      if (margin < rec_.min_margin) rec_.min_margin = margin;
    }
    // Part (ii): |θ̃_i| <= Σ_j |b_ji| B_j(t).
    for (int i = 0; i < n_; ++i) {
      double b = 0.0;
      for (int j = 0; j < n_; ++j) b += absU_(j, i) * bound_[j];
      const double r = std::isfinite(theta_err[i]) ? detail::bound_ratio(theta_err[i], b)
                                                   : std::numeric_limits<double>::infinity();
      if (r > rec_.worst_theta_ratio || std::isnan(r)) {
        rec_.worst_theta_ratio = r;
        rec_.worst_theta_time = t;
      }
    }
  }

  const EnvelopeRecord& record() const { return rec_; }
  void add_samples(std::int64_t count) { rec_.samples += count; }
  double t_start() const { return t_start_; }
  // The scaled floor of B_i and of the θ box (empty: no floor, every step takes update()): the
  // current window's (advance_floor).
  const std::vector<double>& floor() const { return floor_; }
  const std::vector<double>& theta_floor() const { return theta_floor_; }

 private:
  // |e|/B <= |e|/floor <= worst and B - |e| >= floor - |e| >= min margin: nothing to update.
  bool cannot_change(const double* theta_err, const double* vartheta_err) const {
    for (int i = 0; i < n_; ++i) {
      const double a = std::abs(vartheta_err[i]);
      if (!(a <= rec_.worst_ratio_by_coordinate[i] * floor_[i]) ||
          !(floor_[i] - a >= rec_.min_margin) ||
          !(std::abs(theta_err[i]) <= rec_.worst_theta_ratio * theta_floor_[i]))
        return false;
    }
    return true;
  }
  void record(int i, double t, double r) {
    if (r > rec_.worst_ratio_by_coordinate[i]) {
      rec_.worst_ratio_by_coordinate[i] = r;
      rec_.worst_time_by_coordinate[i] = t;
    }
    if (r > rec_.worst_ratio || rec_.worst_coordinate < 0) {
      rec_.worst_ratio = r;
      rec_.worst_coordinate = i;
      rec_.worst_time = t;
    }
  }
  void set_theta_floor() {
    theta_floor_.assign(static_cast<std::size_t>(n_), 0.0);
    for (int i = 0; i < static_cast<int>(floor_.size()); ++i)
      for (int j = 0; j < n_; ++j)
        theta_floor_[static_cast<std::size_t>(i)] +=
            absU_(j, i) * floor_[static_cast<std::size_t>(j)];
  }
  int n_;
  Envelope envelope_;
  Eigen::MatrixXd absU_;
  double t_start_, scale_;
  std::vector<double> bound_, floor_, theta_floor_, base_floor_;
  double floor_window_ = 0;
  double floor_until_ = std::numeric_limits<double>::infinity();
  EnvelopeRecord rec_;
};

// Max |ϑ̃_i| over t >= T_i (per coordinate) and max |θ̃_i| over t >= max_i T_i.
class TailMax {
  static constexpr double kInf = detail::kInf;

 public:
  explicit TailMax(std::vector<double> tail_start)
      : start_(std::move(tail_start)),
        theta_start_(start_.empty() ? 0.0 : *std::max_element(start_.begin(), start_.end())),
        max_(start_.size(), 0.0),
        theta_max_(start_.size(), 0.0),
        samples_(start_.size(), 0) {}

  void operator()(double t, const double* /*theta_hat*/, const double* theta_err,
                  const double* vartheta_err, double /*y*/) {
    for (std::size_t i = 0; i < start_.size(); ++i) {
      if (t < start_[i]) continue;
      ++samples_[i];
      const double a = std::abs(vartheta_err[i]);
      if (a > max_[i] || std::isnan(a)) max_[i] = std::isnan(a) ? kInf : a;
    }
    if (t >= theta_start_)
      for (std::size_t i = 0; i < start_.size(); ++i) {
        const double a = std::abs(theta_err[i]);
        if (a > theta_max_[i] || std::isnan(a)) theta_max_[i] = std::isnan(a) ? kInf : a;
      }
  }

  // NaN when the tail held no step (T_i beyond the horizon).
  double max(int i) const {
    return samples_[i] ? max_[i] : std::numeric_limits<double>::quiet_NaN();
  }
  double theta_max(int i) const {
    return samples_[i] ? theta_max_[i] : std::numeric_limits<double>::quiet_NaN();
  }
  std::int64_t samples(int i) const { return samples_[i]; }
  int size() const { return static_cast<int>(start_.size()); }
  const std::vector<double>& tail_start() const { return start_; }
  double theta_start() const { return theta_start_; }
  // Replaces the state with what the same steps gave elsewhere (the lane-wide checks).
  void restore(std::vector<double> max, std::vector<double> theta_max,
               std::vector<std::int64_t> samples) {
    max_ = std::move(max);
    theta_max_ = std::move(theta_max);
    samples_ = std::move(samples);
  }

 private:
  std::vector<double> start_;
  double theta_start_;
  std::vector<double> max_, theta_max_;
  std::vector<std::int64_t> samples_;
};

// Window maxima m_k of |ϑ̃_i| on windows [t_start + k w, t_start + (k+1) w). The theorem's shape
// is attraction to a box, m(t) ≈ c e^(-λ t) + L, so rate() takes L = the last complete window's
// maximum (the settled level: dither ripple, ultimate bound) and fits ln(m_k - L) against the
// window midpoints over the transient: from the first window up to (not including) the first
// whose maximum falls below max(floor, plateau_factor · L).
class DecayFit {
 public:
  DecayFit(int n, double t_start, double window);
  void operator()(double t, const double* /*theta_hat*/, const double* /*theta_err*/,
                  const double* vartheta_err, double /*y*/) {
    if (t < t_start_) return;
    const double d = t - t_start_;
    // Window index k = floor(d / w), without the division on most steps: within
    // [first d seen in window k, (k+1) w (1 - 1e-12)) the rounded quotient cannot reach k+1
    // and, being monotone in d, cannot fall below k, so k is the same as the division gives.
    if (!(d >= k_from_ && d < k_until_)) locate(d);
    for (int i = 0; i < n_; ++i) {
      const double a = std::abs(vartheta_err[i]);
      double& m = max_[i][k_];
      if (a > m) m = a;
    }
  }
  // Fitted rate of coordinate i (1/s); NaN with fewer than 2 transient windows.
  double rate(int i, double floor = 0.0, double plateau_factor = 3.0) const;
  const std::vector<double>& window_times() const { return mid_; }
  const std::vector<double>& window_maxima(int i) const { return max_[i]; }
  std::size_t window_maxima_count() const { return max_.size(); }  // n
  double t_start() const { return t_start_; }
  double window() const { return window_; }
  // Whether a step at t >= t_start would fall in the window of the last step seen without
  // locating it anew (false before any step): then current_window() is its window too.
  bool same_window(double t) const {
    const double d = t - t_start_;
    return d >= k_from_ && d < k_until_;
  }
  // Index of the window of the last step seen (0 before any).
  std::size_t current_window() const { return k_; }
  // Replaces the windows with what the same steps gave elsewhere (the lane-wide checks).
  void restore(std::vector<double> window_times, std::vector<std::vector<double>> maxima) {
    mid_ = std::move(window_times);
    max_ = std::move(maxima);
  }

 private:
  void locate(double d);  // k_ = floor(d / window_), opening windows up to it
  int n_;
  double t_start_, window_;
  std::size_t k_ = 0;
  double k_from_ = 1.0, k_until_ = 0.0;  // empty: the first step locates
  std::vector<double> mid_;
  std::vector<std::vector<double>> max_;
};

// One observer that calls each of `observers` in turn (held by reference).
template <class... Observers>
auto observe_all(Observers&... observers) {
  return [&observers...](double t, const double* theta_hat, const double* theta_err,
                         const double* vartheta_err,
                         double y) { (observers(t, theta_hat, theta_err, vartheta_err, y), ...); };
}

}  // namespace esv
