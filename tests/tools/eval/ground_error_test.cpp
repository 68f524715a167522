#include "trailscope/eval/ground_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace trailscope::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The up normal of a camera pitched nose-down by β, then rolled by ρ (conventions.md signs).
Eigen::Vector3d Normal(double pitch, double roll) {
  return Eigen::Vector3d(std::sin(roll) * std::cos(pitch), -std::cos(roll) * std::cos(pitch),
                         -std::sin(pitch));
}

TEST(GroundErrorTest, PitchAndRollFollowConventions) {
  EXPECT_NEAR(PitchFromNormal(Eigen::Vector3d(0, -1, 0)), 0.0, 1e-15);
  EXPECT_NEAR(RollFromNormal(Eigen::Vector3d(0, -1, 0)), 0.0, 1e-15);
  // Nose down: the up direction tilts towards −z (backwards in the camera frame).
  EXPECT_NEAR(PitchFromNormal(Eigen::Vector3d(0, -std::cos(0.2), -std::sin(0.2))), 0.2, 1e-12);
  EXPECT_NEAR(RollFromNormal(Eigen::Vector3d(std::sin(0.3), -std::cos(0.3), 0)), 0.3, 1e-12);
  EXPECT_NEAR(PitchFromNormal(Normal(0.15, -0.25)), 0.15, 1e-12);
  EXPECT_NEAR(RollFromNormal(Normal(0.15, -0.25)), -0.25, 1e-12);
  EXPECT_NEAR(PitchFromNormal(Eigen::Vector3d(0, -2, 0)), 0.0, 1e-15);  // not unit: normalised
  EXPECT_THROW(PitchFromNormal(Eigen::Vector3d::Zero()), std::invalid_argument);
}

TEST(GroundErrorTest, Errors) {
  const GroundError e = CompareGroundPlanes(Normal(0.10, 0.0), Normal(0.05, 0.0));
  EXPECT_NEAR(e.normal_angle_rad, 0.05, 1e-12);
  EXPECT_NEAR(e.pitch_error_rad, 0.05, 1e-12);
  EXPECT_NEAR(e.roll_error_rad, 0.0, 1e-12);
  const GroundError r = CompareGroundPlanes(Normal(0.0, -0.1), Normal(0.0, 0.2));
  EXPECT_NEAR(r.roll_error_rad, -0.3, 1e-12);
  EXPECT_NEAR(r.abs_roll_error_rad, 0.3, 1e-12);
  EXPECT_NEAR(r.normal_angle_rad, 0.3, 1e-12);
  EXPECT_NEAR(CompareGroundPlanes(Normal(0, 0), Normal(0, 0)).normal_angle_rad, 0.0, 1e-15);
}

TEST(GroundErrorTest, RollWrapsAndDownNormalIsNotFlipped) {
  const GroundError w = CompareGroundPlanes(Normal(0, 3.1), Normal(0, -3.1));
  EXPECT_NEAR(w.roll_error_rad, 6.2 - 2 * kPi, 1e-12);
  const GroundError down = CompareGroundPlanes(Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, -1, 0));
  EXPECT_NEAR(down.normal_angle_rad, kPi, 1e-12);
}

}  // namespace
}  // namespace trailscope::eval
