#include "trailscope/eval/tracking_loss.h"

#include <gtest/gtest.h>

namespace trailscope::eval {
namespace {

constexpr auto kOk = TrackingState::kOk;
constexpr auto kLost = TrackingState::kLost;
constexpr auto kInit = TrackingState::kInitializing;

TEST(TrackingLossTest, CountsRunsOfLostFrames) {
  const TrackingLossSummary s = CountTrackingLoss({kInit, kOk, kOk, kLost, kLost, kOk, kLost});
  EXPECT_EQ(s.frames, 7);
  EXPECT_EQ(s.loss_events, 2);
  EXPECT_EQ(s.lost_frames, 3);
  EXPECT_EQ(s.ok_frames, 3);
  EXPECT_EQ(s.initializing_frames, 1);
  EXPECT_EQ(s.longest_loss_frames, 2);
}

TEST(TrackingLossTest, NullStatesDoNotSplitARun) {
  const TrackingLossSummary s =
      CountTrackingLoss({kLost, std::nullopt, kLost, kInit, kLost, std::nullopt});
  EXPECT_EQ(s.loss_events, 2);  // a sequence that starts lost counts
  EXPECT_EQ(s.lost_frames, 3);
  EXPECT_EQ(s.unknown_frames, 2);
  EXPECT_EQ(s.longest_loss_frames, 2);
  EXPECT_EQ(CountTrackingLoss({}).loss_events, 0);
}

TEST(TrackingLossTest, ParsesConventionNames) {
  EXPECT_EQ(ParseTrackingState("ok"), kOk);
  EXPECT_EQ(ParseTrackingState("lost"), kLost);
  EXPECT_EQ(ParseTrackingState("initializing"), kInit);
  EXPECT_FALSE(ParseTrackingState("OK").has_value());
  EXPECT_STREQ(ToString(kInit), "initializing");
}

}  // namespace
}  // namespace trailscope::eval
