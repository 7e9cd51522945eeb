#include "retractbench/reports/bootstrap.h"

#include <gtest/gtest.h>

#include <cmath>

#include "retractbench/common/error.h"

namespace rb {
namespace {

TEST(Bootstrap, ConstantDataGiveAPointInterval) {
  const Interval ci = BootstrapMean({{0.4, 0.4, 0.4}, {0.4, 0.4}}, {});
  EXPECT_DOUBLE_EQ(ci.estimate, 0.4);
  EXPECT_DOUBLE_EQ(ci.low, 0.4);
  EXPECT_DOUBLE_EQ(ci.high, 0.4);
}

TEST(Bootstrap, EstimateIsTheMeanOfAllValues) {
  EXPECT_DOUBLE_EQ(BootstrapMean({{0, 1}, {1, 1, 1, 0}}, {}).estimate, 4.0 / 6.0);
}

// One group of 100 Bernoulli(0.5) values: the interval must match the normal approximation
// 0.5 +- 1.96 * sqrt(0.25 / 100) = [0.402, 0.598] to within the bootstrap's granularity.
TEST(Bootstrap, MatchesTheNormalApproximationOnKnownData) {
  std::vector<double> v;
  for (int i = 0; i < 100; ++i) v.push_back(i % 2);
  const Interval ci = BootstrapMean({v}, {});
  EXPECT_NEAR(ci.estimate, 0.5, 1e-12);
  EXPECT_NEAR(ci.low, 0.402, 0.015);
  EXPECT_NEAR(ci.high, 0.598, 0.015);
  EXPECT_LT(ci.low, ci.estimate);
  EXPECT_GT(ci.high, ci.estimate);
}

// Between-seed variation widens the interval: seeds at 0.2 and 0.8 with no spread inside.
TEST(Bootstrap, ResamplesSeedsAsWellAsStarts) {
  const std::vector<double> lo(49, 0.2), hi(49, 0.8);
  const Interval ci = BootstrapMean({lo, hi, lo, hi}, {});
  EXPECT_DOUBLE_EQ(ci.estimate, 0.5);
  // 4 seeds from {0.2, 0.8}: the resampled mean is 0.2 + 0.15 k, k ~ Binomial(4, 0.5);
  // P(k = 0) = 1/16 > 2.5 %, so the 95 % interval is [0.2, 0.8].
  EXPECT_NEAR(ci.low, 0.2, 1e-12);
  EXPECT_NEAR(ci.high, 0.8, 1e-12);
}

TEST(Bootstrap, IsDeterministicAndDependsOnTheSeed) {
  const std::vector<std::vector<double>> data = {{0.1, 0.5, 0.9, 0.3}, {0.7, 0.2}, {0.0, 1.0, 0.6}};
  const Interval a = BootstrapMean(data, {}), b = BootstrapMean(data, {});
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  BootstrapOptions other;
  other.seed = 7;
  const Interval c = BootstrapMean(data, other);
  EXPECT_TRUE(c.low != a.low || c.high != a.high);
}

TEST(Bootstrap, RefusesEmptyInput) {
  EXPECT_THROW(BootstrapMean({}, {}), Error);
  EXPECT_THROW(BootstrapMean({{1.0}, {}}, {}), Error);
  BootstrapOptions bad;
  bad.confidence = 1.5;
  EXPECT_THROW(BootstrapMean({{1.0}}, bad), Error);
}

TEST(Bootstrap, DifferenceOfTwoMeans) {
  BootstrapOptions o;
  o.resamples = 4000;
  // Constant samples: the difference is exact.
  const Interval exact = BootstrapDifference({{0.8, 0.8}, {0.8, 0.8}}, {{0.2, 0.2, 0.2}}, o);
  EXPECT_NEAR(exact.estimate, 0.6, 1e-12);
  EXPECT_NEAR(exact.low, 0.6, 1e-12);
  EXPECT_NEAR(exact.high, 0.6, 1e-12);
  // A sample against itself: estimate 0, an interval around it from resampling the two apart.
  const std::vector<std::vector<double>> a = {{0, 1, 1, 0}, {1, 1, 1, 0}, {0, 0, 0, 1}};
  const Interval same = BootstrapDifference(a, a, o);
  EXPECT_DOUBLE_EQ(same.estimate, 0);
  EXPECT_LT(same.low, -0.1);
  EXPECT_GT(same.high, 0.1);
  // Wider than either mean's own interval, as a difference of two independent means is.
  const Interval one = BootstrapMean(a, o);
  EXPECT_GT(same.high - same.low, one.high - one.low);
  // Deterministic, and the order of the arguments flips the sign.
  const Interval again = BootstrapDifference(a, a, o);
  EXPECT_EQ(same.low, again.low);
  const Interval ab = BootstrapDifference(a, {{0.5}}, o), ba = BootstrapDifference({{0.5}}, a, o);
  EXPECT_NEAR(ab.estimate, -ba.estimate, 1e-12);
  EXPECT_THROW(BootstrapDifference(a, {}, o), Error);
  EXPECT_THROW(BootstrapDifference({{}}, a, o), Error);
}

}  // namespace
}  // namespace rb
