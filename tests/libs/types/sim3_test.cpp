// The one Sim(3): the packets', the cores' and eval's pose type.
#include "trailscope/types/sim3.h"

#include <gtest/gtest.h>

namespace trailscope {
namespace {

Sim3 Example() {
  return Sim3(Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized())),
              Eigen::Vector3d(0.3, -1.2, 2.0), 1.7);
}

TEST(Sim3, PointsMapAsTheMatrixDoesAndTheInverseUndoes) {
  const Sim3 T = Example();
  const Eigen::Vector3d x(0.4, 0.9, -2.5);
  const Eigen::Vector3d y = T * x;
  EXPECT_TRUE(y.isApprox((T.matrix() * x.homogeneous()).head<3>(), 1e-12));
  EXPECT_TRUE(y.isApprox(T.s * (T.rotation() * x) + T.t, 1e-12));
  EXPECT_TRUE((T.inverse() * y).isApprox(x, 1e-12));
  const Sim3 I = T * T.inverse();
  EXPECT_NEAR(I.s, 1.0, 1e-12);
  EXPECT_LT(I.t.norm(), 1e-12);
  EXPECT_NEAR(std::abs(I.q.w()), 1.0, 1e-12);
}

TEST(Sim3, CompositionAppliesRightThenLeft) {
  const Sim3 a = Example();
  const Sim3 b(Eigen::Quaterniond(Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitY())),
               Eigen::Vector3d(1, 2, 3), 0.5);
  const Eigen::Vector3d x(-1, 0.25, 4);
  EXPECT_TRUE(((a * b) * x).isApprox(a * (b * x), 1e-12));
  EXPECT_NEAR((a * b).s, 1.7 * 0.5, 1e-15);
}

TEST(Sim3, TheConstructorNormalisesTheRotationAndDefaultIsIdentity) {
  const Sim3 T(Eigen::Quaterniond(2, 0, 0, 0), Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(T.q.norm(), 1.0);
  EXPECT_EQ(T.s, 1.0);
  const Sim3 identity;
  EXPECT_EQ(identity.matrix(), Eigen::Matrix4d::Identity());
}

}  // namespace
}  // namespace trailscope
