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

// ---------------------------------------------------------------------------------------------
// What the gate can detect (its power). The gate flags a cell when, on its n paired trials with
// b lost and c gained, (b - c) / n > tolerance and mcnemarExactP(b, c) < alpha (compare.hpp).

/// The fewest lost trials, none gained, for which McNemar's p < alpha: the smallest b with
/// 2 * 0.5^b < alpha (6 at alpha = 0.05: 2/64 = 0.031, while 5 lost give 2/32 = 0.0625).
std::int64_t mcnemarMinLost(double alpha);

/// The smallest drop (a fraction: lost / n) the gate could flag in a cell of n paired trials whose
/// reference passed k_ref of them: the best case, every change a loss, L = max(mcnemarMinLost,
/// floor(tolerance n) + 1) lost. NaN when no drop is detectable (L > k_ref: too few reference
/// successes to lose, e.g. a cell at 0 %).
double minDetectableDrop(std::int64_t n, std::int64_t k_ref, double alpha, double tolerance);

/// The largest min(b, c) for which McNemar's p < alpha on m discordant pairs, -1 if none.
std::int64_t mcnemarCritical(std::int64_t m, double alpha);

/// Exact power of the gate on n paired trials when each trial independently is lost with
/// probability p_lost, gained with p_gained (p_lost + p_gained <= 1; the true drop is p_lost -
/// p_gained): the sum over every outcome (b, c) of its trinomial probability where the gate flags.
double gatePower(std::int64_t n, double p_lost, double p_gained, double alpha, double tolerance);

/// The smallest n in [1, n_max] with gatePower(n, ...) >= power, 0 if none. (Exact tests' power is
/// not monotone in n; this is the first n that reaches it.)
std::int64_t trialsForPower(double p_lost, double p_gained, double alpha, double tolerance, double power,
                            std::int64_t n_max = 5000);

}  // namespace gecco::report
