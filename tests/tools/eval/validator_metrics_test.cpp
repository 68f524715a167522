#include "trailscope/eval/validator_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace trailscope::eval {
namespace {

TEST(ValidatorMetricsTest, PrecisionAndRecallOfCompromised) {
  // (compromised, wrong): one true positive, one false alarm, two missed wrong frames.
  const ValidatorScores s =
      ScoreValidator({{true, true}, {true, false}, {false, true}, {false, true}, {false, false}});
  EXPECT_EQ(s.frames, 5);
  EXPECT_EQ(s.compromised, 2);
  EXPECT_EQ(s.wrong, 3);
  EXPECT_EQ(s.compromised_and_wrong, 1);
  EXPECT_DOUBLE_EQ(s.precision, 0.5);
  EXPECT_DOUBLE_EQ(s.recall, 1.0 / 3.0);
  const ValidatorScores none = ScoreValidator({{false, false}});
  EXPECT_TRUE(std::isnan(none.precision));
  EXPECT_TRUE(std::isnan(none.recall));
}

TEST(ValidatorMetricsTest, WrongMeansNotAHitAndNegativesAreSkipped) {
  TrailFrameScore hit, miss, negative;
  hit.hit = true;
  negative.negative = true;
  const auto frames = ValidatorFramesFromScores({hit, miss, negative}, {true, true, true});
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_FALSE(frames[0].wrong);
  EXPECT_TRUE(frames[1].wrong);
  const ValidatorScores s = ScoreValidator(frames);
  EXPECT_DOUBLE_EQ(s.precision, 0.5);
  EXPECT_DOUBLE_EQ(s.recall, 1.0);
  EXPECT_THROW(ValidatorFramesFromScores({hit}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::eval
