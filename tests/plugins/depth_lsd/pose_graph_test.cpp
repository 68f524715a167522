#include "trailscope/depth_lsd/pose_graph.h"

#include <gtest/gtest.h>

namespace trailscope::depth_lsd {
namespace {

TEST(PoseGraphTest, ConsistentEdgesPullAPerturbedVertexBack) {
  GraphOptions o;
  PoseGraph g(o);
  // Truth: a chain of similarities.
  std::vector<Sim3> truth;
  Vec7 step;
  step << 0.3, 0.0, 0.5, 0.02, 0.1, 0.0, 0.05;
  truth.push_back(Sim3());
  for (int i = 1; i < 5; ++i) truth.push_back(truth.back() * Sim3::Exp(step));
  for (int i = 0; i < 5; ++i) {
    Sim3 init = truth[i];
    if (i == 2)
      init = Sim3::Exp((Vec7() << 0.2, -0.1, 0.1, 0.05, -0.05, 0.02, 0.1).finished()) * init;
    g.AddVertex(i, init, i == 0);
  }
  for (int i = 0; i < 5; ++i)
    for (int j = i + 1; j < std::min(5, i + 3); ++j) g.AddEdge(i, j, truth[i].Inverse() * truth[j]);
  const PoseGraphSummary s = g.Optimize();
  ASSERT_TRUE(s.ran) << s.reason;
  EXPECT_LT(s.final_cost, 1e-10);
  for (int i = 0; i < 5; ++i) {
    EXPECT_LT((g.Pose(i).Matrix() - truth[i].Matrix()).norm(), 1e-4) << i;
  }
}

TEST(PoseGraphTest, FixedVerticesDoNotMove) {
  GraphOptions o;
  PoseGraph g(o);
  g.AddVertex(0, Sim3(), true);
  const Sim3 off = Sim3::Exp((Vec7() << 1, 0, 0, 0, 0, 0, 0.3).finished());
  g.AddVertex(1, off, true);
  g.AddEdge(0, 1, Sim3());
  const PoseGraphSummary s = g.Optimize();
  EXPECT_FALSE(s.ran);
  EXPECT_LT((g.Pose(1).Matrix() - off.Matrix()).norm(), 1e-12);
}

}  // namespace
}  // namespace trailscope::depth_lsd
