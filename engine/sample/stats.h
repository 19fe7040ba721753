// Statistics of a campaign: small free functions, edge cases spelled out.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace esv {

// Regularised incomplete beta I_x(a, b), a, b > 0, x in [0, 1] (Lentz continued fraction,
// with the symmetry I_x(a,b) = 1 - I_{1-x}(b,a) where it converges faster). Throws
// std::invalid_argument outside that domain.
double regularized_incomplete_beta(double a, double b, double x);

// p-quantile of Beta(a, b): the x with I_x(a, b) = p, by bisection to the last bit (I_x is
// monotone, so bisection cannot fail to converge). p = 0 -> 0, p = 1 -> 1.
double beta_quantile(double a, double b, double p);

// One-sided upper confidence bound (Clopper–Pearson) on a proportion with k successes in n
// trials: the p with P(X <= k | n, p) = 1 - confidence, i.e. the confidence-quantile of
// Beta(k+1, n-k). k = n -> 1. n = 0 -> 1 (no information). k = 0 -> 1 - (1-c)^(1/n) ≈ 3/n at 95%.
double clopper_pearson_upper(std::int64_t k, std::int64_t n, double confidence = 0.95);

// Sample quantile, linear interpolation between order statistics (Hyndman–Fan type 7, numpy's
// default). NaN for an empty sample. p is clamped to [0, 1]; NaN values must not be passed.
double quantile(std::vector<double> values, double p);
double quantile_sorted(std::span<const double> sorted, double p);

struct Interval {
  double lo, hi;
};

// Percentile-bootstrap confidence intervals of the p-quantiles of `values`, one per p. The
// resampling draws come from the counter RNG (seed, replicate, Stream::Bootstrap + stream_offset),
// and the values are sorted first, so the result does not depend on their order. Empty sample:
// NaN intervals; replicates < 1 -> std::invalid_argument.
std::vector<Interval> bootstrap_quantile_cis(std::vector<double> values, std::span<const double> ps,
                                             int replicates, double confidence, std::uint64_t seed,
                                             std::uint32_t stream_offset = 0);

// Exponential decay rate λ of v(t) ≈ c e^(-λ t): minus the least-squares slope of ln v against
// t. Points with v <= 0 or non-finite are skipped. NaN with fewer than 2 usable points or no
// spread in t. A growing signal gives a negative rate.
double fit_decay_rate(std::span<const double> t, std::span<const double> v);

}  // namespace esv
