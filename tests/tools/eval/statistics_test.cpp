#include "trailscope/eval/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace trailscope::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(StatisticsTest, SampleStdUsesBesselCorrection) {
  // Mean 5; squared deviations sum to 32; sample variance 32/7 (population would be 4).
  const MeanStd s = ComputeMeanStd({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_EQ(s.count, 8);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_NEAR(s.std, std::sqrt(32.0 / 7.0), 1e-12);
}

TEST(StatisticsTest, StdUndefinedBelowTwoValuesAndNonFiniteIgnored) {
  const MeanStd one = ComputeMeanStd({3.0, kNaN});
  EXPECT_EQ(one.count, 1);
  EXPECT_DOUBLE_EQ(one.mean, 3.0);
  EXPECT_TRUE(std::isnan(one.std));
  const MeanStd none = ComputeMeanStd({});
  EXPECT_EQ(none.count, 0);
  EXPECT_TRUE(std::isnan(none.mean));
  const MeanStd two = ComputeMeanStd({1.0, std::numeric_limits<double>::infinity(), 3.0});
  EXPECT_EQ(two.count, 2);
  EXPECT_NEAR(two.std, std::sqrt(2.0), 1e-12);
}

TEST(StatisticsTest, LargeOffsetDoesNotLosePrecision) {
  const MeanStd s = ComputeMeanStd({1e9 + 1, 1e9 + 2, 1e9 + 3});
  EXPECT_NEAR(s.std, 1.0, 1e-6);
}

TEST(StatisticsTest, PercentileIsLinearBetweenClosestRanks) {
  const std::vector<double> v = {4, 1, 3, 2};  // sorted 1 2 3 4
  EXPECT_DOUBLE_EQ(Percentile(v, 0), 1.0);
  EXPECT_DOUBLE_EQ(Percentile(v, 100), 4.0);
  EXPECT_DOUBLE_EQ(Median(v), 2.5);             // h = 1.5
  EXPECT_NEAR(P95(v), 3.85, 1e-12);             // h = 2.85
  EXPECT_NEAR(Percentile(v, 25), 1.75, 1e-12);  // h = 0.75
  EXPECT_DOUBLE_EQ(Median({7, 1, 5}), 5.0);
  EXPECT_DOUBLE_EQ(Median({kNaN, 2.0}), 2.0);
  EXPECT_TRUE(std::isnan(Median({})));
  EXPECT_DOUBLE_EQ(P95({42.0}), 42.0);
}

TEST(StatisticsTest, PercentileRejectsOutOfRange) {
  EXPECT_THROW(Percentile({1, 2}, -1), std::invalid_argument);
  EXPECT_THROW(Percentile({1, 2}, 100.5), std::invalid_argument);
  EXPECT_THROW(Percentile({1, 2}, kNaN), std::invalid_argument);
}

TEST(StatisticsTest, RootMeanSquare) {
  EXPECT_NEAR(RootMeanSquare({3, 4}), std::sqrt(12.5), 1e-12);
  EXPECT_TRUE(std::isnan(RootMeanSquare({kNaN})));
}

TEST(StatisticsTest, RatioOrNaN) {
  EXPECT_DOUBLE_EQ(RatioOrNaN(1, 4), 0.25);
  EXPECT_DOUBLE_EQ(RatioOrNaN(0, 4), 0.0);
  EXPECT_TRUE(std::isnan(RatioOrNaN(3, 0)));
}

}  // namespace
}  // namespace trailscope::eval
