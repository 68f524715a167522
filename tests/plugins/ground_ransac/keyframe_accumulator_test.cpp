#include "trailscope/ground_ransac/keyframe_accumulator.h"

#include <gtest/gtest.h>

#include "synthetic_scene.h"

namespace trailscope::ground_ransac {
namespace {

// One point per keyframe, at camera (0, 0, id) so each keyframe is recognisable in the union.
std::vector<Eigen::Vector3f> Marker(float value, int count = 1) {
  return std::vector<Eigen::Vector3f>(count, Eigen::Vector3f(0.0f, 0.0f, value));
}

TEST(KeyframeAccumulatorTest, NewRevisionReplacesOldOne) {
  KeyframeAccumulator acc(AccumulatorOptions{});
  EXPECT_EQ(acc.Insert(1, 0, Similarity3{}, Marker(1.0f, 3)), InsertOutcome::kAdded);
  EXPECT_EQ(acc.Insert(2, 0, Similarity3{}, Marker(2.0f, 2)), InsertOutcome::kAdded);
  EXPECT_EQ(acc.Insert(1, 1, Similarity3{}, Marker(10.0f, 5)), InsertOutcome::kReplaced);
  EXPECT_EQ(acc.Insert(1, 0, Similarity3{}, Marker(99.0f)), InsertOutcome::kIgnoredOlderRevision);
  std::vector<int64_t> ids;
  const auto cloud = acc.UnionInCamera(Similarity3{}, &ids);
  EXPECT_EQ(ids, (std::vector<int64_t>{1, 2}));
  ASSERT_EQ(cloud.size(), 7u);  // 5 of revision 1 of keyframe 1 + 2 of keyframe 2, none of rev 0
  for (int i = 0; i < 5; ++i) EXPECT_EQ(cloud[i].z(), 10.0f);
  EXPECT_EQ(acc.Find(1)->revision, 1);
}

TEST(KeyframeAccumulatorTest, RingBufferEvictsOldestAndUnionUsesNewestN) {
  AccumulatorOptions o;
  o.keyframes_in_union = 10;
  o.ring_capacity = 15;
  KeyframeAccumulator acc(o);
  for (int id = 0; id < 20; ++id) acc.Insert(id, 0, Similarity3{}, Marker(static_cast<float>(id)));
  ASSERT_EQ(acc.entries().size(), 15u);
  EXPECT_EQ(acc.entries().front().id, 5);
  EXPECT_EQ(acc.Find(4), nullptr);
  std::vector<int64_t> ids;
  const auto cloud = acc.UnionInCamera(Similarity3{}, &ids);
  ASSERT_EQ(ids.size(), 10u);
  EXPECT_EQ(ids.front(), 10);
  EXPECT_EQ(ids.back(), 19);
  EXPECT_EQ(cloud.front().z(), 10.0f);
  // A revision of a keyframe still in the ring (but outside the union) is kept; one already
  // evicted is ignored.
  EXPECT_EQ(acc.Insert(6, 3, Similarity3{}, Marker(60.0f)), InsertOutcome::kReplaced);
  EXPECT_EQ(acc.Insert(2, 1, Similarity3{}, Marker(20.0f)), InsertOutcome::kIgnoredEvicted);
  // Out-of-order arrival of an id inside the window is placed by id.
  KeyframeAccumulator acc2(o);
  acc2.Insert(5, 0, Similarity3{}, Marker(5));
  acc2.Insert(3, 0, Similarity3{}, Marker(3));
  EXPECT_EQ(acc2.entries().front().id, 3);
}

TEST(KeyframeAccumulatorTest, UnionIsMovedIntoTheCurrentCamera) {
  KeyframeAccumulator acc(AccumulatorOptions{});
  // A world point seen from two keyframes with different poses and map scales.
  const Eigen::Vector3d world(1.0, 12.0, 0.5);
  const Similarity3 T1 = testing::CameraPose({0, 0, 1.5}, 0.1, 0.0, 0.0, 1.0);
  const Similarity3 T2 = testing::CameraPose({0.2, 2.0, 1.4}, 0.2, -0.1, 0.1, 2.0);
  acc.Insert(1, 0, T1, {(T1.Inverse() * world).cast<float>()});
  acc.Insert(2, 0, T2, {(T2.Inverse() * world).cast<float>()});
  const auto cloud = acc.UnionInCamera(T2);
  ASSERT_EQ(cloud.size(), 2u);
  const Eigen::Vector3d expected = T2.Inverse() * world;
  EXPECT_NEAR((cloud[0].cast<double>() - expected).norm(), 0.0, 1e-5);
  EXPECT_NEAR((cloud[1].cast<double>() - expected).norm(), 0.0, 1e-5);
}

TEST(KeyframeAccumulatorTest, InvalidOptions) {
  AccumulatorOptions o;
  o.ring_capacity = 5;  // < keyframes_in_union
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_THROW(KeyframeAccumulator{o}, std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::ground_ransac
