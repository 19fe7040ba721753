#include "sample/stats.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "sample/rng.h"

namespace esv {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Continued fraction of I_x(a, b) (modified Lentz), valid for x < (a+1)/(a+b+2).
double beta_continued_fraction(double a, double b, double x) {
  constexpr double tiny = 1e-300, eps = 1e-16;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    d = 1.0 + aa * d;
    if (std::abs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < eps) return h;
  }
  return h;  // not reached for the parameters a campaign produces (a, b <= 1e9)
}

}  // namespace

double regularized_incomplete_beta(double a, double b, double x) {
  if (!(a > 0) || !(b > 0) || !(x >= 0 && x <= 1))
    throw std::invalid_argument("regularized_incomplete_beta: need a, b > 0 and x in [0, 1]");
  if (x == 0) return 0.0;
  if (x == 1) return 1.0;
  // ln of x^a (1-x)^b / B(a, b)
  const double log_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  if (x < (a + 1.0) / (a + b + 2.0))
    return std::exp(log_front) * beta_continued_fraction(a, b, x) / a;
  return 1.0 - std::exp(log_front) * beta_continued_fraction(b, a, 1.0 - x) / b;
}

double beta_quantile(double a, double b, double p) {
  if (!(a > 0) || !(b > 0) || !(p >= 0 && p <= 1))
    throw std::invalid_argument("beta_quantile: need a, b > 0 and p in [0, 1]");
  if (p == 0) return 0.0;
  if (p == 1) return 1.0;
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 2000; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;  // adjacent doubles: done
    (regularized_incomplete_beta(a, b, mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double clopper_pearson_upper(std::int64_t k, std::int64_t n, double confidence) {
  if (k < 0 || n < 0 || k > n)
    throw std::invalid_argument("clopper_pearson_upper: need 0 <= k <= n");
  if (!(confidence > 0 && confidence < 1))
    throw std::invalid_argument("clopper_pearson_upper: confidence must be in (0, 1)");
  if (n == 0 || k == n) return 1.0;
  if (k == 0) return -std::expm1(std::log1p(-confidence) / static_cast<double>(n));  // exact
  return beta_quantile(static_cast<double>(k + 1), static_cast<double>(n - k), confidence);
}

double quantile_sorted(std::span<const double> s, double p) {
  if (s.empty()) return kNaN;
  p = std::clamp(p, 0.0, 1.0);
  const double h = p * static_cast<double>(s.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(h));
  if (i + 1 >= s.size()) return s.back();
  const double frac = h - static_cast<double>(i);
  return frac == 0.0 ? s[i] : s[i] + frac * (s[i + 1] - s[i]);
}

double quantile(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  return quantile_sorted(values, p);
}

std::vector<Interval> bootstrap_quantile_cis(std::vector<double> values, std::span<const double> ps,
                                             int replicates, double confidence, std::uint64_t seed,
                                             std::uint32_t stream_offset) {
  if (replicates < 1) throw std::invalid_argument("bootstrap_quantile_cis: replicates < 1");
  if (!(confidence > 0 && confidence < 1))
    throw std::invalid_argument("bootstrap_quantile_cis: confidence must be in (0, 1)");
  std::vector<Interval> out(ps.size(), Interval{kNaN, kNaN});
  if (values.empty()) return out;
  std::sort(values.begin(), values.end());
  const std::size_t m = values.size();
  std::vector<std::vector<double>> stat(ps.size(), std::vector<double>(replicates));
  // A resample, sorted: how often each index of the sorted values is drawn, then the values in
  // order that many times each (the sort of the drawn values, in linear time).
  std::vector<double> sample(m);
  std::vector<std::uint32_t> drawn(m);
  for (int r = 0; r < replicates; ++r) {
    const CounterRng rng(seed, r, Stream::Bootstrap, stream_offset);
    std::fill(drawn.begin(), drawn.end(), 0u);
    for (std::size_t j = 0; j < m; j += 4) {
      const auto w = rng.block(j / 4);
      for (std::size_t l = 0; l < 4 && j + l < m; ++l)
        ++drawn[std::min(
            m - 1, static_cast<std::size_t>(to_unit_interval(w[l]) * static_cast<double>(m)))];
    }
    std::size_t at = 0;
    for (std::size_t i = 0; i < m; ++i)
      for (std::uint32_t c = 0; c < drawn[i]; ++c) sample[at++] = values[i];
    for (std::size_t q = 0; q < ps.size(); ++q) stat[q][r] = quantile_sorted(sample, ps[q]);
  }
  const double tail = 0.5 * (1.0 - confidence);
  for (std::size_t q = 0; q < ps.size(); ++q) {
    std::sort(stat[q].begin(), stat[q].end());
    out[q] = {quantile_sorted(stat[q], tail), quantile_sorted(stat[q], 1.0 - tail)};
  }
  return out;
}

double fit_decay_rate(std::span<const double> t, std::span<const double> v) {
  if (t.size() != v.size()) throw std::invalid_argument("fit_decay_rate: size mismatch");
  // Two passes (means first) for accuracy at large t.
  double st = 0, sy = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!(v[i] > 0) || !std::isfinite(v[i]) || !std::isfinite(t[i])) continue;
    st += t[i];
    sy += std::log(v[i]);
    ++count;
  }
  if (count < 2) return kNaN;
  const double mt = st / count, my = sy / count;
  double stt = 0, sty = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!(v[i] > 0) || !std::isfinite(v[i]) || !std::isfinite(t[i])) continue;
    stt += (t[i] - mt) * (t[i] - mt);
    sty += (t[i] - mt) * (std::log(v[i]) - my);
  }
  if (!(stt > 0)) return kNaN;
  return -sty / stt;
}

}  // namespace esv
