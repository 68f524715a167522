#include "trailscope/depth_lsd/lie.h"

#include <gtest/gtest.h>

#include <random>
#include <unsupported/Eigen/MatrixFunctions>

namespace trailscope::depth_lsd {
namespace {

Eigen::Matrix4d Sim3Generator(const Vec7& xi) {
  Eigen::Matrix4d G = Eigen::Matrix4d::Zero();
  G.topLeftCorner<3, 3>() = Hat(xi.segment<3>(3)) + xi(6) * Mat3::Identity();
  G.topRightCorner<3, 1>() = xi.head<3>();
  return G;
}

TEST(LieTest, So3ExpLogRoundTrip) {
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 100; ++i) {
    Vec3 w(n(rng), n(rng), n(rng));
    w *= (i % 3 == 0 ? 1e-8 : 2.5) / w.norm() * (0.1 + 0.9 * (i % 7) / 7.0);
    EXPECT_LT((So3Log(So3Exp(w)) - w).norm(), 1e-9) << w.transpose();
  }
}

TEST(LieTest, SE3ExpMatchesMatrixExponentialAndLogInverts) {
  std::mt19937 rng(2);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 50; ++i) {
    Vec6 xi;
    for (int k = 0; k < 6; ++k) xi(k) = n(rng);
    if (xi.tail<3>().norm() > 2.5) xi.tail<3>() *= 2.5 / xi.tail<3>().norm();  // log ∈ [0, π)
    if (i % 5 == 0) xi.tail<3>() *= 1e-9;  // tiny rotation branch
    Vec7 xs;
    xs << xi, 0.0;
    const Eigen::Matrix4d expected = Sim3Generator(xs).exp();
    EXPECT_LT((SE3::Exp(xi).Matrix() - expected).norm(), 1e-9);
    EXPECT_LT((SE3::Exp(xi).Log() - xi).norm(), 1e-8);
  }
}

TEST(LieTest, Sim3ExpMatchesMatrixExponentialAndLogInverts) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 60; ++i) {
    Vec7 xi;
    for (int k = 0; k < 7; ++k) xi(k) = n(rng);
    xi(6) *= 0.5;
    if (xi.segment<3>(3).norm() > 2.5)
      xi.segment<3>(3) *= 2.5 / xi.segment<3>(3).norm();  // log ∈ [0, π)
    if (i % 4 == 1) xi(6) = 1e-9;                         // tiny scale branch
    if (i % 4 == 2) xi.segment<3>(3) *= 1e-9;             // tiny rotation branch
    if (i % 4 == 3) xi(6) = 1e-9, xi.segment<3>(3) *= 1e-9;
    const Eigen::Matrix4d expected = Sim3Generator(xi).exp();
    const Sim3 S = Sim3::Exp(xi);
    EXPECT_LT((S.Matrix() - expected).norm(), 1e-8) << "i=" << i;
    EXPECT_LT((S.Log() - xi).norm(), 1e-7) << "i=" << i;
  }
}

TEST(LieTest, CompositionAndInverse) {
  Vec7 a, b;
  a << 0.1, -0.2, 0.3, 0.05, 0.4, -0.1, 0.2;
  b << -0.5, 0.1, 0.2, -0.3, 0.1, 0.2, -0.4;
  const Sim3 A = Sim3::Exp(a), B = Sim3::Exp(b);
  EXPECT_LT(((A * B).Matrix() - A.Matrix() * B.Matrix()).norm(), 1e-12);
  EXPECT_LT(((A * A.Inverse()).Matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-12);
  const Vec3 p(1, 2, 3);
  EXPECT_LT(((A * B) * p - A * (B * p)).norm(), 1e-12);
}

TEST(LieTest, PointJacobiansMatchNumericDerivatives) {
  const Vec3 p(0.3, -1.2, 2.5);
  const double h = 1e-6;
  Eigen::Matrix<double, 3, 6> Jn6;
  Eigen::Matrix<double, 3, 7> Jn7;
  for (int k = 0; k < 7; ++k) {
    Vec7 d = Vec7::Zero();
    d(k) = h;
    Jn7.col(k) = (Sim3::Exp(d) * p - Sim3::Exp(-d) * p) / (2 * h);
    if (k < 6) {
      Vec6 e = Vec6::Zero();
      e(k) = h;
      Jn6.col(k) = (SE3::Exp(e) * p - SE3::Exp(-e) * p) / (2 * h);
    }
  }
  EXPECT_LT((PointJacobianSE3(p) - Jn6).norm(), 1e-7);
  EXPECT_LT((PointJacobianSim3(p) - Jn7).norm(), 1e-7);
}

}  // namespace
}  // namespace trailscope::depth_lsd
