#include "trailscope/records/time_text.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>

namespace trailscope::records {
namespace {

TEST(TimeTextTest, FormatsFixedPointSecondsWithNineDecimals) {
  EXPECT_EQ(FormatSeconds(0), "0.000000000");
  EXPECT_EQ(FormatSeconds(33333333), "0.033333333");
  EXPECT_EQ(FormatSeconds(1305031229528748000LL), "1305031229.528748000");
  EXPECT_EQ(FormatSeconds(1403715274312143104LL), "1403715274.312143104");
  EXPECT_EQ(FormatSeconds(-1500000000LL), "-1.500000000");
  EXPECT_EQ(FormatSeconds(-1), "-0.000000001");
  EXPECT_EQ(FormatSeconds(std::numeric_limits<int64_t>::max()), "9223372036.854775807");
  EXPECT_EQ(FormatSeconds(std::numeric_limits<int64_t>::min()), "-9223372036.854775808");
}

TEST(TimeTextTest, ParsesDecimalDigitsExactly) {
  int64_t t = 0;
  ASSERT_TRUE(ParseSeconds("1403715274.312143104", &t));
  EXPECT_EQ(t, 1403715274312143104LL);
  ASSERT_TRUE(ParseSeconds("1305031229.528748", &t));
  EXPECT_EQ(t, 1305031229528748000LL);
  ASSERT_TRUE(ParseSeconds("+2", &t));
  EXPECT_EQ(t, 2000000000LL);
  ASSERT_TRUE(ParseSeconds("2.", &t));
  EXPECT_EQ(t, 2000000000LL);
  ASSERT_TRUE(ParseSeconds(".25", &t));
  EXPECT_EQ(t, 250000000LL);
  ASSERT_TRUE(ParseSeconds("-0.000000001", &t));
  EXPECT_EQ(t, -1);
  ASSERT_TRUE(ParseSeconds("0.0000000015", &t));  // the tenth decimal rounds
  EXPECT_EQ(t, 2);
  ASSERT_TRUE(ParseSeconds("0.0000000014999", &t));
  EXPECT_EQ(t, 1);
  ASSERT_TRUE(ParseSeconds("9223372036.854775807", &t));
  EXPECT_EQ(t, std::numeric_limits<int64_t>::max());
  ASSERT_TRUE(ParseSeconds("1.30503123e+09", &t));  // old files: read through a double
  EXPECT_EQ(t, 1305031230000000000LL);
}

TEST(TimeTextTest, RefusesWhatIsNotOneTime) {
  int64_t t = 7;
  for (const char* bad : {"", ".", "-", "+", "1.2.3", " 1", "1 ", "1,5", "0x10", "nan", "inf",
                          "9223372036.854775808", "99999999999", "1e300", "1e", "--1"})
    EXPECT_FALSE(ParseSeconds(bad, &t)) << bad;
  EXPECT_EQ(t, 7);
}

TEST(TimeTextTest, EveryNanosecondRoundTrips) {
  for (int64_t base : {int64_t{0}, int64_t{1305031229528748000LL}, int64_t{-5000000000LL}})
    for (int64_t d = 0; d < 2000; d += 7) {
      int64_t back = 0;
      ASSERT_TRUE(ParseSeconds(FormatSeconds(base + d), &back));
      ASSERT_EQ(back, base + d);
    }
}

}  // namespace
}  // namespace trailscope::records
