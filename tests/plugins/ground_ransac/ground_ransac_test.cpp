#include "trailscope/ground_ransac/ground_ransac.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "synthetic_scene.h"

namespace trailscope::ground_ransac {
namespace {

using testing::Scene;
constexpr double kDeg = M_PI / 180.0;

// Pose of the camera flying along +y at `y`, height 1.5, pitched 10° down, slight roll and yaw.
Similarity3 FlightPose(double y, double scale = 1.0) {
  return testing::CameraPose({0.2 * std::sin(y), y, 1.5}, 10 * kDeg, 2 * kDeg, 0.03 * y, scale);
}

// The ground-truth 80x60 obstacle mask of a camera: pixels whose ray first hits an object above
// `min_height` (world units), reduced like the estimator's mask (any obstacle pixel in a cell).
cv::Mat AnalyticDetectorMask(const Scene& scene, const Similarity3& T, const PinholeCamera& cam,
                             double min_height) {
  cv::Mat full = cv::Mat::zeros(cam.height, cam.width, CV_32F);
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const testing::Hit hit = scene.Cast(T.translation, T.rotation * cam.Ray(u, v));
      if (hit.object >= 1 && hit.t <= scene.max_range && hit.height > min_height)
        full.at<float>(v, u) = 1.0f;
    }
  cv::Mat small;
  cv::resize(full, small, cv::Size(80, 60), 0, 0, cv::INTER_AREA);
  cv::Mat out = small > 1e-5;
  return out / 255;
}

double IoU(const cv::Mat& a, const cv::Mat& b) {
  const int inter = cv::countNonZero(a & b), uni = cv::countNonZero(a | b);
  return uni > 0 ? static_cast<double>(inter) / uni : 1.0;
}

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) / kDeg;
}

struct FlightCase {
  const char* name;
  testing::RenderOptions render;
  double scale;
  double max_normal_err_deg, min_iou, min_iou_between;
};

class GroundRansacFlightTest : public ::testing::TestWithParam<FlightCase> {};

// Four keyframes 0.5 apart; the last one's estimate is compared with ground truth, then an
// in-between frame is re-projected.
TEST_P(GroundRansacFlightTest, PlaneAttitudeAndMasksMatchGroundTruth) {
  const FlightCase& c = GetParam();
  const Scene scene = testing::ForestScene();
  // 320x240 keeps the suite fast; the detector mask is 80x60 either way (4x4 pixel cells).
  const PinholeCamera cam{250.0, 250.0, 159.5, 119.5, 320, 240};
  GroundRansac ground(GroundRansacOptions{}, 42);
  GroundResult r;
  Similarity3 T_last;
  for (int k = 0; k < 4; ++k) {
    testing::RenderOptions ro = c.render;
    ro.seed = 100 + k;
    T_last = FlightPose(0.5 * k, c.scale);
    r = ground.ProcessKeyframe(testing::RenderKeyframe(scene, T_last, cam, ro, k).view);
    ASSERT_TRUE(r.valid) << "keyframe " << k << ": " << r.reason;
    EXPECT_EQ(r.keyframes_used.size(), static_cast<size_t>(k + 1));
  }
  // Plane in the last keyframe's camera, in keyframe units (world / scale).
  const GroundPlane truth = testing::TrueGroundInCamera(FlightPose(0.5 * 3));
  const double normal_err = AngleDeg(r.plane.n, truth.n);
  EXPECT_LT(normal_err, c.max_normal_err_deg);
  EXPECT_NEAR(r.plane.d * c.scale, truth.d, 0.03 * truth.d);
  EXPECT_NEAR(r.attitude.pitch_rad, 10 * kDeg, c.max_normal_err_deg * kDeg);
  EXPECT_NEAR(r.attitude.roll_rad, 2 * kDeg, c.max_normal_err_deg * kDeg);
  const double true_horizon = cam.cy - cam.fy * std::tan(10 * kDeg) / std::cos(2 * kDeg);
  ASSERT_TRUE(r.attitude.horizon_row.has_value());
  // A normal error of e radians moves the horizon by about fy·e/cos²β pixels.
  EXPECT_NEAR(*r.attitude.horizon_row, true_horizon, cam.fy * c.max_normal_err_deg * kDeg * 1.1);

  // Keyframe mask against the analytic projection of the obstacles above the threshold.
  ASSERT_EQ(r.mask.detector.size(), cv::Size(80, 60));
  const cv::Mat truth_mask = AnalyticDetectorMask(scene, FlightPose(0.5 * 3), cam,
                                                  r.segmentation.obstacle_threshold * c.scale);
  const double iou = IoU(r.mask.detector, truth_mask);
  EXPECT_GT(iou, c.min_iou);

  // In-between frame: 0.25 further along the flight, re-projected with its tracked pose.
  const Similarity3 T_frame = FlightPose(0.5 * 3 + 0.25, c.scale);
  const FrameMaskResult f = ground.ReprojectForFrame(T_frame, cam);
  ASSERT_TRUE(f.valid) << f.reason;
  EXPECT_EQ(f.source_keyframe_id, 3);
  const double iou_between =
      IoU(f.mask.detector, AnalyticDetectorMask(scene, FlightPose(0.5 * 3 + 0.25), cam,
                                                r.segmentation.obstacle_threshold * c.scale));
  EXPECT_GT(iou_between, c.min_iou_between);
  // The re-projection equals a direct projection of the keyframe's obstacle points.
  std::vector<Eigen::Vector3f> direct;
  const Similarity3 T_frame_kf = T_frame.Inverse() * T_last;
  for (const auto& p : r.segmentation.obstacle_points)
    direct.push_back((T_frame_kf * p.cast<double>()).cast<float>());
  const ObstacleMask expected = RenderObstacleMask(
      direct, r.segmentation.effective_leaf * T_frame_kf.scale, cam, GroundRansacOptions{}.mask);
  // (Equal up to float rounding: the core goes through world coordinates stored as float, so a
  // point exactly on a pixel border may round the other way.)
  EXPECT_LE(cv::countNonZero(expected.binary != f.mask.binary),
            1e-3 * cv::countNonZero(expected.binary) + 1);
  EXPECT_GT(IoU(expected.detector, f.mask.detector), 0.98);
  // The plane carried to the frame matches the frame's true ground.
  EXPECT_LT(AngleDeg(f.plane.n, testing::TrueGroundInCamera(FlightPose(1.75)).n),
            c.max_normal_err_deg);

  std::printf(
      "[ flight %-22s] %s normal err %.3f deg, d err %+.4f, pitch err %+.3f deg, roll err "
      "%+.3f deg, horizon err %+.2f px, IoU kf %.3f, IoU between %.3f, %d pts -> %d, "
      "total %.1f ms, reproject %.2f ms\n",
      c.name, r.reason.c_str(), normal_err, r.plane.d * c.scale - truth.d,
      (r.attitude.pitch_rad - 10 * kDeg) / kDeg, (r.attitude.roll_rad - 2 * kDeg) / kDeg,
      *r.attitude.horizon_row - true_horizon, iou, iou_between, r.accumulated_points,
      r.segmentation.after_outliers, r.timings.total_ms, f.ms);
}

testing::RenderOptions Render(DepthDensity density, double noise, double coverage = 0.25) {
  testing::RenderOptions ro;
  ro.density = density;
  ro.relative_noise = noise;
  ro.coverage = coverage;
  return ro;
}

INSTANTIATE_TEST_SUITE_P(
    Degradations, GroundRansacFlightTest,
    ::testing::Values(
        FlightCase{"exact_dense", Render(DepthDensity::kDense, 0.0), 1.0, 0.5, 0.7, 0.6},
        FlightCase{"exact_dense_scale_0.3", Render(DepthDensity::kDense, 0.0), 0.3, 0.5, 0.7, 0.6},
        FlightCase{"noisy_dense_1pct", Render(DepthDensity::kDense, 0.01), 1.0, 1.0, 0.6, 0.5},
        // Keyframe IoU above the local ground 0.57, above the plane 0.67: a semi-dense map holds
        // more points on the boxes than on the ground around them, so where the boxes meet the
        // ground their lowest points lift the local reference (by at most max_offset).
        FlightCase{"semi_dense_25pct", Render(DepthDensity::kSemiDense, 0.003), 1.0, 1.0, 0.55,
                   0.5},
        FlightCase{"sparse_3pct", Render(DepthDensity::kSparse, 0.003, 0.03), 1.0, 1.5, 0.4, 0.35}),
    [](const ::testing::TestParamInfo<FlightCase>& info) {
      std::string n = info.param.name;
      for (char& ch : n)
        if (ch == '.') ch = '_';
      return n;
    });

TEST(GroundRansacTest, RevisionReplacesOldDepthInTheUnion) {
  const Scene scene = testing::ForestScene();
  const PinholeCamera cam{250.0, 250.0, 159.5, 119.5, 320, 240};
  GroundRansac ground(GroundRansacOptions{}, 1);
  auto kf0 = testing::RenderKeyframe(scene, FlightPose(0.0), cam, {}, 0, 0).view;
  // Revision 0 of keyframe 1 is badly wrong (every depth 40% too far); revision 1 is exact.
  auto bad = testing::RenderKeyframe(scene, FlightPose(0.5), cam, {}, 1, 0).view;
  bad.inverse_depth /= 1.4;
  auto good = testing::RenderKeyframe(scene, FlightPose(0.5), cam, {}, 1, 1).view;
  ground.ProcessKeyframe(kf0);
  GroundResult r_bad = ground.ProcessKeyframe(bad);
  GroundResult r = ground.ProcessKeyframe(good);
  EXPECT_EQ(r.insert_outcome, InsertOutcome::kReplaced);
  EXPECT_EQ(r.keyframes_used, (std::vector<int64_t>{0, 1}));
  EXPECT_EQ(r.accumulated_points, r_bad.accumulated_points);  // same pixel count, replaced
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_NEAR(r.plane.d, 1.5, 0.02);
  // An older revision arriving late is ignored.
  r = ground.ProcessKeyframe(bad);
  EXPECT_EQ(r.insert_outcome, InsertOutcome::kIgnoredOlderRevision);
  EXPECT_NEAR(r.plane.d, 1.5, 0.02);
}

TEST(GroundRansacTest, PlainCloudEntryPointAndNoEstimateYet) {
  GroundRansac ground(GroundRansacOptions{}, 3);
  const FrameMaskResult none = ground.ReprojectForFrame(Similarity3{}, testing::Camera640());
  EXPECT_FALSE(none.valid);
  EXPECT_FALSE(none.reason.empty());
  const GroundResult empty = ground.ProcessCloud({}, DepthDensity::kDense);
  EXPECT_FALSE(empty.valid);
  EXPECT_EQ(empty.status, GroundStatus::kTooFewPoints);
  EXPECT_EQ(empty.reason.rfind("too few points", 0), 0u) << empty.reason;

  const auto kf =
      testing::RenderKeyframe(testing::ForestScene(), FlightPose(0), testing::Camera640(), {});
  const auto pts = BackProjectKeyframe(kf.view, BackProjectionOptions{});
  const GroundResult no_cam = ground.ProcessCloud(pts, DepthDensity::kDense);
  ASSERT_TRUE(no_cam.valid) << no_cam.reason;
  EXPECT_TRUE(no_cam.mask.detector.empty());
  EXPECT_FALSE(no_cam.attitude.horizon_row.has_value());
  EXPECT_NEAR(no_cam.attitude.pitch_rad, 10 * kDeg, 0.5 * kDeg);
  const GroundResult with_cam =
      ground.ProcessCloud(pts, DepthDensity::kDense, testing::Camera640());
  ASSERT_TRUE(with_cam.valid);
  EXPECT_EQ(with_cam.mask.detector.size(), cv::Size(80, 60));
  EXPECT_GT(cv::countNonZero(with_cam.mask.detector), 0);
  // ProcessCloud leaves the per-frame state alone.
  EXPECT_FALSE(ground.ReprojectForFrame(Similarity3{}, testing::Camera640()).valid);
}

TEST(GroundRansacTest, SameSeedGivesIdenticalResults) {
  const Scene scene = testing::ForestScene();
  testing::RenderOptions ro;
  ro.density = DepthDensity::kSemiDense;
  ro.relative_noise = 0.005;
  GroundRansac a(GroundRansacOptions{}, 9), b(GroundRansacOptions{}, 9);
  GroundResult ra, rb;
  for (int k = 0; k < 3; ++k) {
    ro.seed = k + 1;
    const auto kf =
        testing::RenderKeyframe(scene, FlightPose(0.5 * k),
                                PinholeCamera{250.0, 250.0, 159.5, 119.5, 320, 240}, ro, k)
            .view;
    ra = a.ProcessKeyframe(kf);
    rb = b.ProcessKeyframe(kf);
  }
  ASSERT_TRUE(ra.valid && rb.valid);
  EXPECT_EQ(ra.plane.n, rb.plane.n);
  EXPECT_EQ(ra.plane.d, rb.plane.d);
  EXPECT_EQ(cv::countNonZero(ra.mask.binary != rb.mask.binary), 0);
  ASSERT_EQ(ra.segmentation.labelled.size(), rb.segmentation.labelled.size());
  for (size_t i = 0; i < ra.segmentation.labelled.size(); ++i)
    ASSERT_EQ(ra.segmentation.labelled[i].label, rb.segmentation.labelled[i].label);
}

TEST(GroundRansacTest, InvalidOptionsAndInputThrow) {
  GroundRansacOptions o;
  o.segmenter.voxel_leaf = -1;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("segmenter"), std::string::npos);
  EXPECT_THROW(GroundRansac(o, 1), std::invalid_argument);
  GroundRansac ground(GroundRansacOptions{}, 1);
  KeyframeView kf;  // empty maps
  EXPECT_THROW(ground.ProcessKeyframe(kf), std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::ground_ransac
