// ground_ransac at the edges of its declared ranges (issue 18 item 6): cameras at and beyond the
// declared focal bounds, 16x16 keyframes, constant and empty inverse depth, inverse depths at the
// ends of float's range, clouds far from the origin. Each call ends in a clean result (a valid
// plane with a finite unit normal and masks of the camera's size, or invalid with a reason) or a
// clean std::invalid_argument naming the values.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "synthetic_scene.h"
#include "trailscope/ground_ransac/ground_ransac.h"

namespace trailscope::ground_ransac {
namespace {

constexpr double kDeg = M_PI / 180.0;

Similarity3 Pose(double y) { return testing::CameraPose({0.1 * y, y, 1.5}, 10 * kDeg, 2 * kDeg); }

PinholeCamera Camera(int w, int h, double f) {
  return PinholeCamera{f, f, (w - 1) * 0.5, (h - 1) * 0.5, w, h};
}

void ExpectClean(const GroundResult& r, const PinholeCamera& cam, const std::string& what) {
  if (!r.valid) {
    EXPECT_FALSE(r.reason.empty()) << what;
    return;
  }
  EXPECT_TRUE(r.plane.n.allFinite() && std::isfinite(r.plane.d)) << what;
  EXPECT_NEAR(r.plane.n.norm(), 1.0, 1e-6) << what;
  EXPECT_TRUE(std::isfinite(r.attitude.pitch_rad) && std::isfinite(r.attitude.roll_rad)) << what;
  if (!r.mask.binary.empty()) {
    EXPECT_EQ(r.mask.binary.cols, cam.width) << what;
    EXPECT_EQ(r.mask.binary.rows, cam.height) << what;
    EXPECT_EQ(cv::countNonZero(r.mask.depth != r.mask.depth), 0) << what << ": NaN in the mask";
  }
}

// Four keyframes of the forest scene seen through `cam`, then one frame re-projected.
void RunFlight(const PinholeCamera& cam, const std::string& what) {
  const testing::Scene scene = testing::ForestScene();
  GroundRansac g(GroundRansacOptions(), 5);
  testing::RenderOptions ro;
  for (int k = 0; k < 4; ++k) {
    const auto kf = testing::RenderKeyframe(scene, Pose(0.5 * k), cam, ro, k);
    ExpectClean(g.ProcessKeyframe(kf.view), cam, what + " keyframe " + std::to_string(k));
  }
  const FrameMaskResult f = g.ReprojectForFrame(Pose(1.7), cam);
  if (f.valid) {
    EXPECT_TRUE(f.plane.n.allFinite()) << what;
    EXPECT_EQ(f.mask.binary.cols, cam.width) << what;
  }
}

TEST(GroundRansacEdges, CamerasOutsideTheDeclaredRangeAreRefusedWithTheirValues) {
  const testing::Scene scene = testing::ForestScene();
  const auto kf =
      testing::RenderKeyframe(scene, Pose(0), Camera(64, 48, 50), testing::RenderOptions());
  const double inf = std::numeric_limits<double>::infinity(),
               nan = std::numeric_limits<double>::quiet_NaN();
  // 0.1 and 100 x the larger side (64): 6.4 to 6400 pixels.
  const std::pair<double, const char*> cases[] = {
      {1e200, "fx=1e+200"}, {1e-300, "fx=1e-300"}, {6.3, "fx=6.3"},
      {6401, "fx=6401"},    {inf, "fx=inf"},       {nan, "fx, fy must be > 0"}};
  for (const auto& [f, says] : cases) {
    KeyframeView v = kf.view;
    v.camera.fx = v.camera.fy = f;
    GroundRansac g(GroundRansacOptions(), 5);
    try {
      g.ProcessKeyframe(v);
      ADD_FAILURE() << "f=" << f << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
    EXPECT_THROW(g.ReprojectForFrame(Pose(0), v.camera), std::invalid_argument) << f;
  }
}

TEST(GroundRansacEdges, FocalLengthsAtTheDeclaredBoundsRunClean) {
  for (double per_side : {PinholeCamera::kMinFocalPerSide, PinholeCamera::kMaxFocalPerSide})
    RunFlight(Camera(64, 48, per_side * 64), "f=" + std::to_string(per_side * 64));
}

TEST(GroundRansacEdges, SixteenBySixteenKeyframesRunClean) {
  RunFlight(Camera(16, 16, 12.5), "16x16");
  RunFlight(Camera(16, 16, 1.6), "16x16 f=1.6");
}

TEST(GroundRansacEdges, ConstantEmptyAndExtremeInverseDepthsGiveACleanResult) {
  const PinholeCamera cam = Camera(64, 48, 50);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  struct Case {
    const char* name;
    float value;      // every pixel
    float every_3rd;  // every third pixel instead (NaN: as the rest)
  };
  const Case cases[] = {
      {"constant 1", 1.f, nan},
      {"all NaN", nan, nan},
      {"all 0", 0.f, nan},
      {"all inf", std::numeric_limits<float>::infinity(), nan},
      {"constant 1e-30", 1e-30f, nan},
      {"constant 1e30", 1e30f, nan},
      {"float max", std::numeric_limits<float>::max(), nan},
      {"denormal", std::numeric_limits<float>::denorm_min(), nan},
      {"1 with 1e-30", 1.f, 1e-30f},
      {"1 with 1e30", 1.f, 1e30f},
  };
  for (const Case& c : cases)
    for (DepthDensity density :
         {DepthDensity::kDense, DepthDensity::kSemiDense, DepthDensity::kSparse}) {
      KeyframeView v;
      v.density = density;
      v.camera = cam;
      v.T_world_cam = Pose(0);
      v.inverse_depth = cv::Mat(cam.height, cam.width, CV_32F, cv::Scalar(c.value));
      if (!std::isnan(c.every_3rd))
        for (int i = 0; i < static_cast<int>(v.inverse_depth.total()); i += 3)
          v.inverse_depth.at<float>(i / cam.width, i % cam.width) = c.every_3rd;
      GroundRansac g(GroundRansacOptions(), 5);
      const std::string what = std::string(c.name) + " " + ToString(density);
      ExpectClean(g.ProcessKeyframe(v), cam, what);
      v.variance = cv::Mat(cam.height, cam.width, CV_32F, cv::Scalar(1e30f));
      v.revision = 1;
      ExpectClean(g.ProcessKeyframe(v), cam, what + " variance 1e30");
      g.ReprojectForFrame(Pose(0.3), cam);
    }
}

TEST(GroundRansacEdges, CloudsFarFromTheOriginOrOnOnePointGiveACleanResult) {
  const PinholeCamera cam = Camera(64, 48, 50);
  std::vector<Eigen::Vector3f> ground;
  for (int i = 0; i < 400; ++i)
    ground.emplace_back(0.05f * (i % 20) - 0.5f, 1.5f, 2.f + 0.05f * (i / 20));
  struct Case {
    const char* name;
    Eigen::Vector3f offset;
    float scale;
  };
  const Case cases[] = {{"offset 1e30", Eigen::Vector3f::Constant(1e30f), 1.f},
                        {"scale 1e30", Eigen::Vector3f::Zero(), 1e30f},
                        {"scale 1e-30", Eigen::Vector3f::Zero(), 1e-30f},
                        {"one point", Eigen::Vector3f::Zero(), 0.f}};
  for (const Case& c : cases) {
    std::vector<Eigen::Vector3f> pts;
    for (const auto& p : ground) pts.push_back(c.scale * p + c.offset);
    GroundRansac g(GroundRansacOptions(), 5);
    for (DepthDensity density : {DepthDensity::kDense, DepthDensity::kSparse}) try {
        ExpectClean(g.ProcessCloud(pts, density, cam), cam, c.name);
      } catch (const std::invalid_argument& e) {
        // A clean refusal must say what is wrong with the cloud.
        EXPECT_NE(std::string(e.what()).find("cloud"), std::string::npos)
            << c.name << ": " << e.what();
      }
  }
}

}  // namespace
}  // namespace trailscope::ground_ransac
