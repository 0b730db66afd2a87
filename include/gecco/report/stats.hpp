#pragma once
// The statistics behind the tables and the regression gate, written out so every number in a report
// can be checked by hand (see tests/report/test_stats.cpp for worked examples).
#include <cstdint>
#include <vector>

namespace gecco::report {

struct Interval {
  double lo = 0.0;
  double hi = 0.0;
};

/// z for a two-sided 95 % interval: the 0.975 quantile of the standard normal.
inline constexpr double kZ95 = 1.959963984540054;

/// Wilson score interval of a binomial proportion with k successes in n trials:
///   centre = (k + z^2/2) / (n + z^2),  half = z / (n + z^2) * sqrt(k (n - k) / n + z^2 / 4).
/// Unlike the normal (Wald) interval it stays inside [0, 1] and is not degenerate at 0 % or 100 %.
/// n = 0 gives [0, 1].
Interval wilsonInterval(std::int64_t k, std::int64_t n, double z = kZ95);

/// Arithmetic mean; NaN for no values.
double mean(const std::vector<double>& v);
/// Standard deviation with `ddof` delta degrees of freedom: sqrt(sum (x - mean)^2 / (n - ddof)).
/// The reports use ddof = 1 (the sample standard deviation over the seeds). NaN when n <= ddof.
double stddev(const std::vector<double>& v, int ddof = 1);

/// P(X <= k) for X ~ Binomial(n, 1/2), summed in log space (exact to double rounding for any n).
double binomialHalfCdf(std::int64_t k, std::int64_t n);
/// Exact McNemar test: b and c are the discordant pair counts (b: only the first succeeded, c: only
/// the second). Under H0 the b + c discordant pairs split Binomial(b + c, 1/2); the two-sided p is
/// min(1, 2 P(X <= min(b, c))). No discordant pairs gives p = 1.
double mcnemarExactP(std::int64_t b, std::int64_t c);
/// Two-sided two-proportion z test with the pooled variance (for unpaired samples):
///   z = (p1 - p2) / sqrt(p (1 - p) (1/n1 + 1/n2)),  p = (k1 + k2) / (n1 + n2),  p-value = erfc(|z|/sqrt 2).
/// p = 1 when the pooled rate is 0 or 1 (the samples cannot differ) or a sample is empty.
double twoProportionP(std::int64_t k1, std::int64_t n1, std::int64_t k2, std::int64_t n2);

}  // namespace gecco::report
