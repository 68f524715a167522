#include "trailscope/records/number_format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace trailscope::records {
namespace {

TEST(NumberFormatTest, ShortestRoundTrips) {
  EXPECT_EQ(FormatShortest(0.1), "0.1");
  EXPECT_EQ(FormatShortest(-2.5), "-2.5");
  EXPECT_EQ(FormatShortest(1e-300), "1e-300");
  EXPECT_EQ(FormatShortest(-0.0), "0");
  EXPECT_EQ(FormatShortest(1305031453.359684), "1305031453.359684");
  EXPECT_EQ(FormatShortest(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(FormatShortest(-std::numeric_limits<double>::infinity()), "-inf");
  for (double v : {1.0 / 3.0, 6.02214076e23, -1.7976931348623157e308, 4.9e-324}) {
    double back = 0;
    ASSERT_TRUE(ParseDouble(FormatShortest(v), &back));
    EXPECT_EQ(back, v);
  }
}

TEST(NumberFormatTest, FixedDecimals) {
  EXPECT_EQ(FormatFixed(3.14159, 2), "3.14");
  EXPECT_EQ(FormatFixed(2.5, 0), "2");  // round half to even, as printf
  EXPECT_EQ(FormatFixed(-0.001, 2), "0.00");
  EXPECT_EQ(FormatFixed(-0.0, 0), "0");
  EXPECT_EQ(FormatFixed(-1.25, 1), "-1.2");
  EXPECT_EQ(FormatFixed(1e20, 1), "100000000000000000000.0");
  EXPECT_THROW(FormatFixed(1.0, 18), std::invalid_argument);
}

TEST(NumberFormatTest, ParseIsStrict) {
  double v = 0;
  EXPECT_TRUE(ParseDouble("1e5", &v));
  EXPECT_EQ(v, 1e5);
  EXPECT_TRUE(ParseDouble("+0.5", &v));
  EXPECT_EQ(v, 0.5);
  EXPECT_TRUE(ParseDouble("-1.5E-3", &v));
  EXPECT_EQ(v, -1.5e-3);
  for (const char* bad : {"", " 1", "1 ", "1.0x", "0x10", "abc", "1,5", "--1"}) {
    EXPECT_FALSE(ParseDouble(bad, &v)) << bad;
  }
}

}  // namespace
}  // namespace trailscope::records
