// Statistics against published and hand-computed values.
#include <gtest/gtest.h>

#include <cmath>

#include "gecco/report/stats.hpp"

using namespace gecco::report;

TEST(Wilson, MatchesNewcombe1998TableI) {
  // Newcombe, "Two-sided confidence intervals for the single proportion", Stat. Med. 17 (1998),
  // Table I, method 3 (Wilson score without continuity correction), to 4 decimals.
  struct Case { int k, n; double lo, hi; };
  for (const Case& c : {Case{81, 263, 0.2553, 0.3662}, Case{15, 148, 0.0624, 0.1605}, Case{0, 20, 0.0, 0.1611},
                        Case{1, 29, 0.0061, 0.1718}}) {
    const Interval w = wilsonInterval(c.k, c.n);
    EXPECT_NEAR(w.lo, c.lo, 5e-5) << c.k << "/" << c.n;
    EXPECT_NEAR(w.hi, c.hi, 5e-5) << c.k << "/" << c.n;
  }
}

TEST(Wilson, HandComputedEightOfTen) {
  // z^2 = 3.841459; centre = (8 + 1.920729) / 13.841459 = 0.716740;
  // half = 1.959964 / 13.841459 * sqrt(1.6 + 0.960365) = 0.226578.
  const Interval w = wilsonInterval(8, 10);
  EXPECT_NEAR(w.lo, 0.490162, 1e-6);
  EXPECT_NEAR(w.hi, 0.943318, 1e-6);
}

TEST(Wilson, StaysInsideTheUnitIntervalAtTheEnds) {
  EXPECT_EQ(wilsonInterval(0, 10).lo, 0.0);
  EXPECT_NEAR(wilsonInterval(0, 10).hi, 0.277533, 1e-6);
  EXPECT_EQ(wilsonInterval(10, 10).hi, 1.0);
  EXPECT_NEAR(wilsonInterval(10, 10).lo, 1.0 - 0.277533, 1e-6);  // symmetric to 0/10
  EXPECT_EQ(wilsonInterval(0, 0).lo, 0.0);
  EXPECT_EQ(wilsonInterval(0, 0).hi, 1.0);
}

TEST(MeanStd, SampleStandardDeviationUsesNMinusOne) {
  // {0.8, 0.7, 0.9}: mean 0.8, squared deviations 0, 0.01, 0.01 -> /2 -> sqrt(0.01) = 0.1.
  EXPECT_NEAR(mean({0.8, 0.7, 0.9}), 0.8, 1e-15);
  EXPECT_NEAR(stddev({0.8, 0.7, 0.9}), 0.1, 1e-15);
  // Population (ddof 0) for contrast: sqrt(0.02 / 3).
  EXPECT_NEAR(stddev({0.8, 0.7, 0.9}, 0), std::sqrt(0.02 / 3.0), 1e-15);
  EXPECT_TRUE(std::isnan(stddev({0.5})));
  EXPECT_TRUE(std::isnan(mean({})));
}

TEST(McNemar, ExactPForSmallTablesByHand) {
  // b + c = 6: P(X <= 1) = (C(6,0) + C(6,1)) / 64 = 7/64, two-sided 14/64.
  EXPECT_NEAR(mcnemarExactP(1, 5), 14.0 / 64.0, 1e-14);
  EXPECT_NEAR(mcnemarExactP(5, 1), 14.0 / 64.0, 1e-14);
  // All 6 discordant one way: 2 / 64.
  EXPECT_NEAR(mcnemarExactP(0, 6), 2.0 / 64.0, 1e-14);
  // 0 vs 10: 2 / 1024.
  EXPECT_NEAR(mcnemarExactP(10, 0), 2.0 / 1024.0, 1e-15);
  // b = 2, c = 3: P(X <= 2) = (1 + 5 + 10) / 32 = 1/2, two-sided 1.
  EXPECT_EQ(mcnemarExactP(2, 3), 1.0);
  EXPECT_EQ(mcnemarExactP(0, 0), 1.0);
  // b = 1, c = 9: P(X <= 1) = 11 / 1024, two-sided 22 / 1024.
  EXPECT_NEAR(mcnemarExactP(1, 9), 22.0 / 1024.0, 1e-15);
}

TEST(Binomial, LargeNCdfIsExactBySymmetry) {
  // For n = 1000, P(X <= 499) = P(X >= 501), so cdf(499) + cdf(500) = 1, and
  // cdf(500) - cdf(499) = C(1000, 500) / 2^1000 = 0.0252250181783608 (exact integer arithmetic).
  const double a = binomialHalfCdf(499, 1000), b = binomialHalfCdf(500, 1000);
  EXPECT_NEAR(a + b, 1.0, 1e-12);
  EXPECT_NEAR(b - a, 0.0252250181783608, 1e-12);
  EXPECT_EQ(binomialHalfCdf(-1, 10), 0.0);
  EXPECT_EQ(binomialHalfCdf(10, 10), 1.0);
}

TEST(TwoProportion, PooledZTestByHand) {
  // 50/100 vs 30/100: p = 0.4, se = sqrt(0.24 * 0.02) = 0.0692820, z = 2.886751,
  // two-sided p = erfc(z / sqrt 2) = 0.0038924.
  EXPECT_NEAR(twoProportionP(50, 100, 30, 100), 0.0038924171, 1e-9);
  EXPECT_EQ(twoProportionP(0, 10, 0, 20), 1.0);
  EXPECT_EQ(twoProportionP(10, 10, 20, 20), 1.0);
  EXPECT_EQ(twoProportionP(3, 0, 1, 2), 1.0);
  EXPECT_NEAR(twoProportionP(30, 100, 30, 100), 1.0, 1e-15);
}

// ---------------------------------------------------------------------------------------------
// The gate's power. Reference values: hand counts (2 * 0.5^b) and Python's math.comb sums, a brute
// force over every (lost, gained) outcome of the trinomial with the McNemar p summed in integers
// (not this code's critical-value recursion).

TEST(GatePower, FewestLostTrialsForSignificance) {
  EXPECT_EQ(mcnemarMinLost(0.05), 6);  // 2/64 = 0.031 < 0.05, while 5 lost give 2/32 = 0.0625
  EXPECT_EQ(mcnemarMinLost(0.01), 8);  // 2/256 = 0.0078; 7 lost give 2/128 = 0.0156
  EXPECT_EQ(mcnemarMinLost(0.10), 5);  // 2/32 = 0.0625; 4 lost give 0.125
}

TEST(GatePower, McNemarCriticalValuesByHand) {
  EXPECT_EQ(mcnemarCritical(5, 0.05), -1);  // even 5-0 gives p = 0.0625
  EXPECT_EQ(mcnemarCritical(6, 0.05), 0);
  // m = 20: 2 P(X <= 5) = 2 * 21700 / 2^20 = 0.0414, 2 P(X <= 6) = 2 * 60460 / 2^20 = 0.115.
  EXPECT_EQ(mcnemarCritical(20, 0.05), 5);
}

TEST(GatePower, SmallestDetectableDropPerCell) {
  EXPECT_DOUBLE_EQ(minDetectableDrop(24, 24, 0.05, 0.05), 6.0 / 24.0);    // the smoke cell: 25 pp
  EXPECT_DOUBLE_EQ(minDetectableDrop(500, 500, 0.05, 0.05), 26.0 / 500.0);  // the tolerance binds: > 25 lost
  EXPECT_DOUBLE_EQ(minDetectableDrop(24, 6, 0.05, 0.05), 0.25);
  EXPECT_TRUE(std::isnan(minDetectableDrop(24, 5, 0.05, 0.05)));  // 5 reference successes cannot lose 6
  EXPECT_TRUE(std::isnan(minDetectableDrop(24, 0, 0.05, 0.05)));  // a cell at 0 % cannot drop
}

TEST(GatePower, OneWayDropIsABinomialTail) {
  // n = 24, every change a loss with p = 0.25: flagged iff lost >= 6, P = 1 - P(Bin(24, 0.25) <= 5).
  EXPECT_NEAR(gatePower(24, 0.25, 0.0, 0.05, 0.05), 0.5778447981760486, 1e-12);
}

TEST(GatePower, TwoWayChangesMatchABruteForceSum) {
  EXPECT_NEAR(gatePower(30, 0.30, 0.05, 0.05, 0.05), 0.5699226047901473, 1e-12);
  EXPECT_NEAR(gatePower(40, 0.20, 0.05, 0.05, 0.0), 0.363696770148643, 1e-12);
  EXPECT_NEAR(gatePower(113, 0.12, 0.02, 0.05, 0.0), 0.7991505986012599, 1e-12);
  EXPECT_NEAR(gatePower(114, 0.12, 0.02, 0.05, 0.0), 0.8035668737098571, 1e-12);
}

TEST(GatePower, TrialsPerCellForFiveAndTenPointDrops) {
  // One-way (the reference passes, the candidate loses a share): the Python scan of the binomial
  // tail gives 157 and 78 trials for 80 % power at alpha 0.05, tolerance 0.
  EXPECT_EQ(trialsForPower(0.05, 0.0, 0.05, 0.0, 0.8), 157);
  EXPECT_EQ(trialsForPower(0.10, 0.0, 0.05, 0.0, 0.8), 78);
  EXPECT_EQ(trialsForPower(0.10, 0.0, 0.05, 0.05, 0.8), 78);
  // With 2 % of trials gained too, the brute force above: 113 falls short, 114 reaches 0.8.
  EXPECT_EQ(trialsForPower(0.12, 0.02, 0.05, 0.0, 0.8), 114);
  // A true drop equal to the tolerance is flagged only when the observed drop overshoots it: at
  // most about half the time, whatever n.
  EXPECT_EQ(trialsForPower(0.05, 0.0, 0.05, 0.05, 0.8, 2000), 0);
}
