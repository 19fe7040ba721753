#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "sample/stats.h"

using namespace esv;

namespace {
// P(X <= k) for X ~ Binomial(n, p), summed directly in logs: an independent check of the
// Clopper–Pearson bound (at the bound, this probability equals 1 - confidence).
double binomial_cdf(std::int64_t k, std::int64_t n, double p) {
  double s = 0;
  for (std::int64_t j = 0; j <= k; ++j)
    s += std::exp(std::lgamma(n + 1.0) - std::lgamma(j + 1.0) - std::lgamma(n - j + 1.0) +
                  j * std::log(p) + (n - j) * std::log1p(-p));
  return s;
}
}  // namespace

TEST_CASE("incomplete beta matches scipy.special.betainc", "[mc][stats]") {
  // Reference values: scipy 1.10 betainc(a, b, x).
  CHECK(regularized_incomplete_beta(0.5, 0.5, 0.3) == Approx(0.3690101195655454).epsilon(1e-13));
  CHECK(regularized_incomplete_beta(2, 3, 0.4) == Approx(0.5248).epsilon(1e-13));
  CHECK(regularized_incomplete_beta(10, 20, 0.5) == Approx(0.9692858271300793).epsilon(1e-13));
  CHECK(regularized_incomplete_beta(1000, 2000, 0.33) ==
        Approx(0.35063267613295773).epsilon(1e-10));
  CHECK(regularized_incomplete_beta(1e-3, 1, 0.5) == Approx(0.9993070929904525).epsilon(1e-13));
  CHECK(regularized_incomplete_beta(2, 3, 0.0) == 0.0);
  CHECK(regularized_incomplete_beta(2, 3, 1.0) == 1.0);
  CHECK_THROWS_AS(regularized_incomplete_beta(0, 3, 0.5), std::invalid_argument);
  CHECK_THROWS_AS(regularized_incomplete_beta(1, 3, 1.5), std::invalid_argument);
}

TEST_CASE("Clopper-Pearson upper bound: scipy values, 3/N rule, binomial identity", "[mc][stats]") {
  // scipy.stats.beta.ppf(0.95, k+1, n-k)
  CHECK(clopper_pearson_upper(0, 10) == Approx(0.2588655508930522).epsilon(1e-12));
  CHECK(clopper_pearson_upper(0, 1000) == Approx(0.0029912495450952954).epsilon(1e-12));
  CHECK(clopper_pearson_upper(1, 10) == Approx(0.39416330243650466).epsilon(1e-12));
  CHECK(clopper_pearson_upper(5, 20) == Approx(0.4555824040017489).epsilon(1e-12));
  CHECK(clopper_pearson_upper(3, 100000) == Approx(7.753472238564708e-05).epsilon(1e-10));
  CHECK(clopper_pearson_upper(50, 100) == Approx(0.5863782853690883).epsilon(1e-12));
  CHECK(clopper_pearson_upper(99, 100) == Approx(0.9994871985837377).epsilon(1e-12));
  CHECK(clopper_pearson_upper(100, 100) == 1.0);
  CHECK(clopper_pearson_upper(0, 0) == 1.0);
  // Zero of N: ≈ 3/N (rule of three).
  CHECK(clopper_pearson_upper(0, 100000) * 100000 == Approx(2.9957).epsilon(1e-4));
  for (auto [k, n] : {std::pair{2, 50}, {7, 300}, {0, 40}, {30, 31}}) {
    const double u = clopper_pearson_upper(k, n);
    CHECK(binomial_cdf(k, n, u) == Approx(0.05).epsilon(1e-9));
    CHECK(u > double(k) / n);
  }
  CHECK_THROWS_AS(clopper_pearson_upper(5, 3), std::invalid_argument);
  CHECK_THROWS_AS(clopper_pearson_upper(1, 3, 1.0), std::invalid_argument);
}

TEST_CASE("quantile: type 7 interpolation and edge cases", "[mc][stats]") {
  const std::vector<double> v{3, 1, 2, 10};  // numpy.quantile -> 1, 1.75, 2.5, 7.9, 10
  CHECK(quantile(v, 0.0) == 1.0);
  CHECK(quantile(v, 0.25) == Approx(1.75));
  CHECK(quantile(v, 0.5) == Approx(2.5));
  CHECK(quantile(v, 0.9) == Approx(7.9));
  CHECK(quantile(v, 1.0) == 10.0);
  CHECK(std::isnan(quantile({}, 0.5)));
  CHECK(quantile({4.0}, 0.3) == 4.0);
}

TEST_CASE("bootstrap CI: covers the quantile, reproducible, order independent", "[mc][stats]") {
  std::vector<double> v(400);
  for (int i = 0; i < 400; ++i) v[i] = std::pow((i * 7919 % 400) / 400.0, 2);  // order scrambled
  const std::vector<double> ps{0.05, 0.5, 0.95};
  const auto a = bootstrap_quantile_cis(v, ps, 500, 0.95, 9);
  std::vector<double> reversed(v.rbegin(), v.rend());
  const auto b = bootstrap_quantile_cis(reversed, ps, 500, 0.95, 9);
  for (std::size_t q = 0; q < ps.size(); ++q) {
    CHECK(a[q].lo == b[q].lo);  // bitwise: same sorted data, same draws
    CHECK(a[q].hi == b[q].hi);
    const double point = quantile(v, ps[q]);
    CHECK(a[q].lo <= point);
    CHECK(a[q].hi >= point);
    CHECK(a[q].hi > a[q].lo);
  }
  // The median of U² is 0.25; its CI with n = 400 has half-width ≈ 2·sd ≈ 0.05.
  CHECK(a[1].hi - a[1].lo < 0.15);
  const auto c = bootstrap_quantile_cis(v, ps, 500, 0.95, 10);
  CHECK((c[1].lo != a[1].lo || c[1].hi != a[1].hi));  // another seed resamples differently
  const auto e = bootstrap_quantile_cis({}, ps, 10, 0.95, 1);
  CHECK(std::isnan(e[0].lo));
  const auto one = bootstrap_quantile_cis({2.5}, ps, 10, 0.95, 1);
  CHECK(one[2].lo == 2.5);
  CHECK(one[2].hi == 2.5);
  CHECK_THROWS_AS(bootstrap_quantile_cis(v, ps, 0, 0.95, 1), std::invalid_argument);
}

TEST_CASE("decay-rate fit recovers an exponential, skips zeros, edge cases", "[mc][stats]") {
  std::vector<double> t, v;
  for (int i = 0; i < 50; ++i) {
    t.push_back(10.0 + 20.0 * i);
    v.push_back(0.4 * std::exp(-0.006 * t.back()));
  }
  CHECK(fit_decay_rate(t, v) == Approx(0.006).epsilon(1e-10));
  v[3] = 0.0;  // a log of zero must be skipped, not poison the fit
  v[4] = std::numeric_limits<double>::quiet_NaN();
  CHECK(fit_decay_rate(t, v) == Approx(0.006).epsilon(1e-10));
  std::vector<double> grow{1, 2, 4};
  std::vector<double> tg{0, std::log(2.0), 2 * std::log(2.0)};
  CHECK(fit_decay_rate(tg, grow) == Approx(-1.0));
  CHECK(std::isnan(fit_decay_rate(std::vector<double>{1.0}, std::vector<double>{1.0})));
  CHECK(std::isnan(fit_decay_rate(std::vector<double>{1.0, 1.0}, std::vector<double>{1.0, 0.5})));
  CHECK_THROWS_AS(fit_decay_rate(std::vector<double>{1.0}, std::vector<double>{}),
                  std::invalid_argument);
}
