#include "trailscope/eval/pose_association.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace trailscope::eval {
namespace {

records::Trajectory AtTimes(const std::vector<double>& times) {
  records::Trajectory t;
  for (double time : times) {
    records::StampedPose p;
    p.t_ns = std::llround(time * 1e9);
    t.push_back(p);
  }
  return t;
}

TEST(PoseAssociationTest, PairsWithinTheMaximumDifference) {
  const records::Trajectory est = AtTimes({0.0, 0.1, 0.2, 0.3});
  const records::Trajectory gt = AtTimes({0.005, 0.098, 0.15, 0.31, 0.5});
  const auto pairs = AssociateByTimestamp(est, gt, 0.02);
  ASSERT_EQ(pairs.size(), 3u);  // 0.2 has no partner within 20 ms
  EXPECT_EQ(pairs[0].estimate, 0u);
  EXPECT_EQ(pairs[0].ground_truth, 0u);
  EXPECT_NEAR(pairs[0].dt, -0.005, 1e-12);
  EXPECT_EQ(pairs[1].ground_truth, 1u);
  EXPECT_EQ(pairs[2].estimate, 3u);
  EXPECT_EQ(pairs[2].ground_truth, 3u);
  EXPECT_TRUE(AssociateByTimestamp(est, gt, 0.001).empty());
}

TEST(PoseAssociationTest, EachPoseIsUsedOnceClosestFirst) {
  const records::Trajectory est = AtTimes({0.0, 0.01});
  const records::Trajectory gt = AtTimes({0.004});
  const auto pairs = AssociateByTimestamp(est, gt, 0.02);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].estimate, 0u);  // |dt| 0.004 beats 0.006
}

TEST(PoseAssociationTest, UnsortedInputGivesTimeOrderedPairs) {
  const records::Trajectory est = AtTimes({0.2, 0.0, 0.1});
  const records::Trajectory gt = AtTimes({0.1, 0.2, 0.0});
  const auto pairs = AssociateByTimestamp(est, gt, 0.001);
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0].estimate, 1u);
  EXPECT_EQ(pairs[0].ground_truth, 2u);
  EXPECT_EQ(pairs[2].estimate, 0u);
  EXPECT_EQ(pairs[2].ground_truth, 1u);
  EXPECT_THROW(AssociateByTimestamp(est, gt, -1), std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::eval
