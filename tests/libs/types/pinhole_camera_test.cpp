// The one pinhole camera: its maps invert each other, and IsValid refuses what the cores cannot
// compute with, naming the values (the declared focal range is the camera file's, CameraModel's).
#include "trailscope/types/pinhole_camera.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>

namespace trailscope {
namespace {

PinholeCamera Vga() { return {500, 510, 319.5, 239.5, 640, 480}; }

TEST(PinholeCamera, ProjectInvertsRayAndBearingIsUnit) {
  const PinholeCamera c = Vga();
  const Eigen::Vector3d ray = c.Ray(100.25, 400.5);
  EXPECT_DOUBLE_EQ(ray.z(), 1.0);
  const Eigen::Vector2d uv = c.Project(3.0 * ray);
  EXPECT_NEAR(uv.x(), 100.25, 1e-12);
  EXPECT_NEAR(uv.y(), 400.5, 1e-12);
  EXPECT_NEAR(c.Bearing(100.25, 400.5).norm(), 1.0, 1e-15);
  EXPECT_EQ(c.Project({0, 0, 2}), Eigen::Vector2d(319.5, 239.5));
  const cv::Matx33d K = c.K();
  EXPECT_EQ(K(0, 0), 500);
  EXPECT_EQ(K(1, 1), 510);
  EXPECT_EQ(K(0, 2), 319.5);
  EXPECT_EQ(K(1, 2), 239.5);
  EXPECT_EQ(K(2, 2), 1);
}

TEST(PinholeCamera, IsValidRefusesWithTheValues) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::string why;
  EXPECT_TRUE(Vga().IsValid(&why)) << why;
  EXPECT_FALSE(PinholeCamera().IsValid(&why));  // no default camera
  EXPECT_EQ(why, "fx, fy must be > 0");
  struct Case {
    PinholeCamera camera;
    const char* says;
  };
  // 0.1 and 100 x the larger side (640): 64 to 64000 pixels.
  const Case cases[] = {{{nan, 500, 319.5, 239.5, 640, 480}, "fx, fy must be > 0"},
                        {{500, -1, 319.5, 239.5, 640, 480}, "fx, fy must be > 0"},
                        {{500, 500, 319.5, 239.5, 0, 480}, "width and height must be > 0"},
                        {{63.9, 500, 319.5, 239.5, 640, 480},
                         "fx=63.9 fy=500 outside 64 to 64000 pixels for a 640x480 image"},
                        {{500, 64000.5, 319.5, 239.5, 640, 480},
                         "fx=500 fy=64000.5 outside 64 to 64000 pixels for a 640x480 image"},
                        {{inf, 500, 319.5, 239.5, 640, 480},
                         "fx=inf fy=500 outside 64 to 64000 pixels for a 640x480 image"},
                        {{500, 500, nan, 239.5, 640, 480}, "cx, cy must be finite"},
                        {{500, 500, 319.5, -inf, 640, 480}, "cx, cy must be finite"}};
  for (const Case& c : cases) {
    why.clear();
    EXPECT_FALSE(c.camera.IsValid(&why)) << c.says;
    EXPECT_EQ(why, c.says);
    EXPECT_FALSE(c.camera.IsValid(nullptr));
  }
}

TEST(PinholeCamera, FocalLengthsAtTheDeclaredBoundsAreValid) {
  for (double per_side : {PinholeCamera::kMinFocalPerSide, PinholeCamera::kMaxFocalPerSide}) {
    PinholeCamera c = Vga();
    c.fx = c.fy = per_side * 640;
    std::string why;
    EXPECT_TRUE(c.IsValid(&why)) << per_side << ": " << why;
  }
}

}  // namespace
}  // namespace trailscope
