#include "gecco/report/stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>

namespace gecco::report {

Interval wilsonInterval(std::int64_t k, std::int64_t n, double z) {
  if (n <= 0) return {0.0, 1.0};
  const double nn = double(n), kk = double(k), z2 = z * z;
  const double centre = (kk + z2 / 2.0) / (nn + z2);
  const double half = z / (nn + z2) * std::sqrt(kk * (nn - kk) / nn + z2 / 4.0);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0.0;
  for (double x : v) s += x;
  return s / double(v.size());
}

double stddev(const std::vector<double>& v, int ddof) {
  if (static_cast<long>(v.size()) <= ddof) return std::numeric_limits<double>::quiet_NaN();
  const double m = mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / double(static_cast<long>(v.size()) - ddof));
}

double binomialHalfCdf(std::int64_t k, std::int64_t n) {
  if (k < 0) return 0.0;
  if (k >= n) return 1.0;
  if (n <= 62) {
    // Exact in integers (the sum is below 2^62), one rounding at the end: small tables give the
    // textbook fractions exactly.
    std::uint64_t c = 1, sum = 0;
    for (std::int64_t i = 0; i <= k; ++i) {
      sum += c;
      c = c * std::uint64_t(n - i) / std::uint64_t(i + 1);
    }
    return std::ldexp(double(sum), -int(n));
  }
  // log C(n, i) - n log 2, summed with the largest term factored out to avoid underflow.
  std::vector<double> logs;
  logs.reserve(std::size_t(k) + 1);
  const double lgn = std::lgamma(double(n) + 1.0), ln2 = std::log(2.0);
  for (std::int64_t i = 0; i <= k; ++i)
    logs.push_back(lgn - std::lgamma(double(i) + 1.0) - std::lgamma(double(n - i) + 1.0) - double(n) * ln2);
  const double top = *std::max_element(logs.begin(), logs.end());
  double s = 0.0;
  for (double l : logs) s += std::exp(l - top);
  return std::min(1.0, std::exp(top) * s);
}

double mcnemarExactP(std::int64_t b, std::int64_t c) {
  const std::int64_t n = b + c;
  if (n == 0) return 1.0;
  return std::min(1.0, 2.0 * binomialHalfCdf(std::min(b, c), n));
}

double twoProportionP(std::int64_t k1, std::int64_t n1, std::int64_t k2, std::int64_t n2) {
  if (n1 <= 0 || n2 <= 0) return 1.0;
  const double p1 = double(k1) / double(n1), p2 = double(k2) / double(n2);
  const double p = double(k1 + k2) / double(n1 + n2);
  const double var = p * (1.0 - p) * (1.0 / double(n1) + 1.0 / double(n2));
  if (var <= 0.0) return 1.0;
  const double z = (p1 - p2) / std::sqrt(var);
  return std::erfc(std::fabs(z) / std::sqrt(2.0));
}

std::int64_t mcnemarMinLost(double alpha) {
  std::int64_t b = 1;
  while (mcnemarExactP(b, 0) >= alpha) ++b;
  return b;
}

double minDetectableDrop(std::int64_t n, std::int64_t k_ref, double alpha, double tolerance) {
  if (n <= 0) return std::numeric_limits<double>::quiet_NaN();
  // The drop must exceed the tolerance: the compare's epsilon keeps "exactly the tolerance" out.
  std::int64_t lost = std::max<std::int64_t>(mcnemarMinLost(alpha), 1);
  while (double(lost) / double(n) <= tolerance + 1e-12) ++lost;
  if (lost > k_ref) return std::numeric_limits<double>::quiet_NaN();
  return double(lost) / double(n);
}

std::int64_t mcnemarCritical(std::int64_t m, double alpha) {
  // p grows with min(b, c): the critical value is the last k whose p is still below alpha.
  std::int64_t lo = -1, hi = m / 2;  // lo passes (or is -1), hi + 1 fails
  if (mcnemarExactP(hi, m - hi) < alpha) return hi;
  while (hi - lo > 1) {
    const std::int64_t mid = (lo + hi) / 2;
    if (mcnemarExactP(mid, m - mid) < alpha) lo = mid;
    else hi = mid;
  }
  return lo;
}

namespace {

// log of the Binomial(n, q) probability of k, with q in (0, 1).
double logBinomPmf(std::int64_t n, std::int64_t k, double lq, double l1q) {
  return std::lgamma(double(n) + 1.0) - std::lgamma(double(k) + 1.0) - std::lgamma(double(n - k) + 1.0) +
         double(k) * lq + double(n - k) * l1q;
}

// mcnemarCritical for m = 0, 1, ... at one alpha, kept: a power scan asks for the same m again and again.
std::int64_t criticalCached(std::int64_t m, double alpha) {
  static std::mutex mutex;
  static std::map<double, std::vector<std::int64_t>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& v = cache[alpha];
  while (static_cast<std::int64_t>(v.size()) <= m) v.push_back(mcnemarCritical(static_cast<std::int64_t>(v.size()), alpha));
  return v[static_cast<std::size_t>(m)];
}

// P(Binomial(m, r) >= k).
double binomTail(std::int64_t m, std::int64_t k, double r) {
  if (k <= 0) return 1.0;
  if (k > m) return 0.0;
  if (r >= 1.0) return 1.0;
  if (r <= 0.0) return 0.0;
  const double lr = std::log(r), l1r = std::log1p(-r);
  double s = 0.0;
  for (std::int64_t i = k; i <= m; ++i) s += std::exp(logBinomPmf(m, i, lr, l1r));
  return std::min(1.0, s);
}

}  // namespace

double gatePower(std::int64_t n, double p_lost, double p_gained, double alpha, double tolerance) {
  if (n <= 0 || !(p_lost >= 0.0) || !(p_gained >= 0.0) || p_lost + p_gained > 1.0 + 1e-12) return 0.0;
  const double q = std::min(1.0, p_lost + p_gained);  // a trial is discordant
  if (q <= 0.0) return 0.0;
  const double r = p_lost / q;                        // a discordant trial is a loss
  const double lq = std::log(q), l1q = q < 1.0 ? std::log1p(-q) : 0.0;
  double power = 0.0;
  for (std::int64_t m = 1; m <= n; ++m) {
    // Flagged: b - c > tolerance n (b > (m + tolerance n) / 2) and min(b, c) = c <= critical(m).
    const std::int64_t crit = criticalCached(m, alpha);
    if (crit < 0) continue;
    std::int64_t b_min = m - crit;
    const double need = (double(m) + tolerance * double(n)) / 2.0 + 1e-12 * double(n);
    b_min = std::max<std::int64_t>(b_min, static_cast<std::int64_t>(std::floor(need)) + 1);
    if (b_min > m) continue;
    const double pm = q >= 1.0 ? (m == n ? 1.0 : 0.0) : std::exp(logBinomPmf(n, m, lq, l1q));
    if (pm == 0.0) continue;
    power += pm * binomTail(m, b_min, r);
  }
  return std::min(1.0, power);
}

std::int64_t trialsForPower(double p_lost, double p_gained, double alpha, double tolerance, double power,
                            std::int64_t n_max) {
  for (std::int64_t n = 1; n <= n_max; ++n)
    if (gatePower(n, p_lost, p_gained, alpha, tolerance) >= power) return n;
  return 0;
}

}  // namespace gecco::report
