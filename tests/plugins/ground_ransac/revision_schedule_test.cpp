// RevisionSchedule: which keyframe revisions are segmented, the realtime pick, the keyframe frames.
#include "trailscope/ground_ransac/revision_schedule.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace trailscope::ground_ransac {
namespace {

TEST(RevisionSchedule, NewFinalAndEveryNthRevisionAreSegmented) {
  RevisionSchedule s(RevisionScheduleOptions{3});
  EXPECT_TRUE(s.NeedsSegmentation({7, 0, false}));  // new
  s.MarkSegmented({7, 0, false}, 70, 700);
  EXPECT_FALSE(s.NeedsSegmentation({7, 1, false}));
  EXPECT_FALSE(s.NeedsSegmentation({7, 2, false}));
  EXPECT_TRUE(s.NeedsSegmentation({7, 3, false}));  // three revisions since the last
  EXPECT_TRUE(s.NeedsSegmentation({7, 1, true}));   // final, however few revisions
  s.MarkSegmented({7, 3, false}, 70, 700);
  EXPECT_FALSE(s.NeedsSegmentation({7, 5, false}));
  EXPECT_TRUE(s.NeedsSegmentation({7, 6, false}));
  EXPECT_TRUE(s.NeedsSegmentation({8, 4, false}));  // another keyframe is new to the schedule
}

TEST(RevisionSchedule, EveryRevisionIsSegmentedWithOne) {
  RevisionSchedule s(RevisionScheduleOptions{1});
  s.MarkSegmented({2, 0, false}, 20, 200);
  EXPECT_FALSE(s.NeedsSegmentation({2, 0, false}));  // the same revision again
  EXPECT_TRUE(s.NeedsSegmentation({2, 1, false}));
}

TEST(RevisionSchedule, TheRealtimePickIsTheNewestThatNeedsIt) {
  RevisionSchedule s(RevisionScheduleOptions{5});
  s.MarkSegmented({1, 0, false}, 10, 100);
  s.MarkSegmented({3, 0, false}, 30, 300);
  // 1 is due (final), 2 is new, 3 is not due: the newest due is 2.
  const std::vector<KeyframeRevision> queued = {{1, 1, true}, {2, 0, false}, {3, 1, false}};
  ASSERT_TRUE(s.NewestNeedingSegmentation(queued).has_value());
  EXPECT_EQ(*s.NewestNeedingSegmentation(queued), 2);
  EXPECT_FALSE(s.NewestNeedingSegmentation({{3, 2, false}, {1, 4, false}}).has_value());
  EXPECT_FALSE(s.NewestNeedingSegmentation({}).has_value());
}

TEST(RevisionSchedule, KnowsTheFrameOfEachSegmentedKeyframeOnly) {
  RevisionSchedule s(RevisionScheduleOptions{});
  EXPECT_FALSE(s.KeyframeFrame(4).has_value());
  s.MarkSegmented({4, 0, false}, 40, 4000);
  s.MarkSegmented({4, 5, false}, 40, 4000);
  ASSERT_TRUE(s.KeyframeFrame(4).has_value());
  EXPECT_EQ(s.KeyframeFrame(4)->first, 40);
  EXPECT_EQ(s.KeyframeFrame(4)->second, 4000);
  EXPECT_FALSE(s.KeyframeFrame(5).has_value());
}

TEST(RevisionSchedule, FewerThanOneRevisionIsRefused) {
  std::string why;
  EXPECT_FALSE((RevisionScheduleOptions{0}).IsValid(&why));
  EXPECT_NE(why.find("segment_every_revisions must be >= 1"), std::string::npos) << why;
  EXPECT_TRUE((RevisionScheduleOptions{1}).IsValid(nullptr));
  EXPECT_THROW(RevisionSchedule(RevisionScheduleOptions{0}), std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::ground_ransac
