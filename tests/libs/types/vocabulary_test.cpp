// The vocabulary's names are the run files' words (frames.jsonl, keyframes.jsonl) and PointLabel's
// numbers are the plugin ABI's: both are fixed here.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "trailscope/types/depth_density.h"
#include "trailscope/types/point_label.h"
#include "trailscope/types/tracking_state.h"
#include "trailscope/types/validation_status.h"

namespace trailscope {
namespace {

TEST(TrackingState, NamesRoundTripAndOthersAreRejected) {
  EXPECT_STREQ(ToString(TrackingState::kOk), "ok");
  EXPECT_STREQ(ToString(TrackingState::kLost), "lost");
  EXPECT_STREQ(ToString(TrackingState::kInitializing), "initializing");
  for (auto s : {TrackingState::kOk, TrackingState::kLost, TrackingState::kInitializing})
    EXPECT_EQ(ParseTrackingState(ToString(s)), s);
  EXPECT_FALSE(ParseTrackingState("OK").has_value());
  EXPECT_FALSE(ParseTrackingState("").has_value());
}

TEST(DepthDensity, NamesRoundTripAndOthersAreRejected) {
  EXPECT_STREQ(ToString(DepthDensity::kDense), "dense");
  EXPECT_STREQ(ToString(DepthDensity::kSemiDense), "semi_dense");
  EXPECT_STREQ(ToString(DepthDensity::kSparse), "sparse");
  for (auto d : {DepthDensity::kDense, DepthDensity::kSemiDense, DepthDensity::kSparse})
    EXPECT_EQ(ParseDepthDensity(ToString(d)), d);
  EXPECT_FALSE(ParseDepthDensity("semi-dense").has_value());
}

TEST(ValidationStatus, NamesRoundTripAndOthersAreRejected) {
  EXPECT_STREQ(ToString(ValidationStatus::kOk), "ok");
  EXPECT_STREQ(ToString(ValidationStatus::kCompromised), "compromised");
  EXPECT_STREQ(ToString(ValidationStatus::kNo3d), "no_3d");
  for (auto s : {ValidationStatus::kOk, ValidationStatus::kCompromised, ValidationStatus::kNo3d})
    EXPECT_EQ(ParseValidationStatus(ToString(s)), s);
  EXPECT_FALSE(ParseValidationStatus("no3d").has_value());
}

TEST(PointLabel, NumbersAreTheAbisAndEachHasAName) {
  EXPECT_EQ(static_cast<uint8_t>(PointLabel::kUnlabelled), 0);
  EXPECT_EQ(static_cast<uint8_t>(PointLabel::kGround), 1);
  EXPECT_EQ(static_cast<uint8_t>(PointLabel::kObstacle), 2);
  EXPECT_EQ(static_cast<uint8_t>(PointLabel::kFiltered), 3);
  EXPECT_EQ(sizeof(PointLabel), 1u);
  EXPECT_STREQ(ToString(PointLabel::kUnlabelled), "unlabelled");
  EXPECT_STREQ(ToString(PointLabel::kGround), "ground");
  EXPECT_STREQ(ToString(PointLabel::kObstacle), "obstacle");
  EXPECT_STREQ(ToString(PointLabel::kFiltered), "filtered");
}

}  // namespace
}  // namespace trailscope
