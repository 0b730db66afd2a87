#include "gecco/report/stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

}  // namespace gecco::report
