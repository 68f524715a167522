#include "trailscope/ground_ransac/ground_segmenter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/core/utility.hpp>
#include <random>

#include "synthetic_scene.h"
#include "trailscope/ground_ransac/keyframe_cloud.h"

namespace trailscope::ground_ransac {
namespace {

using testing::Scene;

constexpr double kDeg = M_PI / 180.0;

PinholeCamera Camera320() { return PinholeCamera{250.0, 250.0, 159.5, 119.5, 320, 240}; }

// Dense exact keyframe of `scene` from `T`, back-projected, with Gaussian depth noise of
// σ = noise·depth along each viewing ray (as a depth map's error is).
std::vector<Eigen::Vector3f> SceneCloud(const Scene& scene, const Similarity3& T, double noise,
                                        uint32_t seed = 3) {
  const auto rendered = testing::RenderKeyframe(scene, T, Camera320(), {});
  auto pts = BackProjectKeyframe(rendered.view, BackProjectionOptions{});
  std::mt19937 rng(seed);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  for (auto& p : pts) p *= 1.0f + static_cast<float>(noise) * gauss(rng);
  return pts;
}

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) / kDeg;
}

SegmentationResult Segment(const std::vector<Eigen::Vector3f>& pts, const SegmenterOptions& o = {},
                           DepthDensity density = DepthDensity::kDense, uint64_t seed = 7) {
  std::mt19937_64 rng(seed);
  return GroundSegmenter(o).Segment(pts, density, &rng);
}

TEST(GroundSegmenterTest, EmptyCloudIsTooFewPoints) {
  const SegmentationResult r = Segment({});
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.status, GroundStatus::kTooFewPoints);
  EXPECT_NE(r.reason.find("too few points"), std::string::npos) << r.reason;
}

TEST(GroundSegmenterTest, NaNsAndInfsAreIgnored) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<Eigen::Vector3f> bad(1000, Eigen::Vector3f(nan, 0.f, 1.f));
  for (int i = 0; i < 500; ++i) bad.emplace_back(0.f, inf, 2.f);
  SegmentationResult r = Segment(bad);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.status, GroundStatus::kTooFewPoints);
  EXPECT_EQ(r.finite_points, 0);

  // Mixed into a good cloud they change nothing.
  const Similarity3 T = testing::CameraPose({0, 0, 1.5}, 0.1, 0.0);
  std::vector<Eigen::Vector3f> good = SceneCloud(testing::ForestScene(), T, 0.0);
  const SegmentationResult clean = Segment(good);
  good.insert(good.begin() + 100, bad.begin(), bad.end());
  r = Segment(good);
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.finite_points, clean.finite_points);
  EXPECT_NEAR(r.plane.d, clean.plane.d, 1e-9);
  EXPECT_EQ(r.obstacle_points_count, clean.obstacle_points_count);
}

TEST(GroundSegmenterTest, CollinearPointsAreDegenerate) {
  std::vector<Eigen::Vector3f> line;
  for (int i = 0; i < 5000; ++i) line.emplace_back(0.001f * i, 1.0f, 2.0f + 0.002f * i);
  const SegmentationResult r = Segment(line);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.status, GroundStatus::kDegenerateCloud);
  EXPECT_NE(r.reason.find("collinear"), std::string::npos) << r.reason;
}

TEST(GroundSegmenterTest, OnlyAWallHasNoGround) {
  // A vertical wall 5 m ahead filling the view, noisy.
  std::mt19937 rng(5);
  std::normal_distribution<float> g(0.0f, 0.005f);
  std::vector<Eigen::Vector3f> wall;
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 150; ++j)
      wall.emplace_back(-4.0f + 0.04f * i, -3.0f + 0.04f * j, 5.0f + g(rng));
  SegmentationResult r = Segment(wall);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.status, GroundStatus::kNoGroundCandidates) << r.reason;
  // Sparse path (no normals): the axis-constrained plane model refuses the wall.
  r = Segment(wall, {}, DepthDensity::kSparse);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.status, GroundStatus::kNoPlane) << r.reason;
}

// PCL's parallel/perpendicular plane models are named confusingly; pin what the segmenter relies
// on: SACMODEL_NORMAL_PARALLEL_PLANE with the up axis and ε = 30° accepts a ground tilted 20° from
// the camera's up and rejects one tilted 45°. The normal-direction candidate test is opened to 90°
// so only the PCL model decides.
TEST(GroundSegmenterTest, PinPclNormalParallelPlaneSemantics) {
  Scene flat;  // ground only
  flat.max_range = 30.0;
  SegmenterOptions o;
  o.max_normal_angle_deg = 90.0;
  o.max_plane_tilt_deg = 90.0;
  for (DepthDensity density : {DepthDensity::kDense, DepthDensity::kSparse}) {
    const auto tilted20 = SceneCloud(flat, testing::CameraPose({0, 0, 1.5}, 20 * kDeg, 0.0), 0.001);
    const SegmentationResult r20 = Segment(tilted20, o, density);
    ASSERT_TRUE(r20.valid) << ToString(density) << ": " << r20.reason;
    EXPECT_NEAR(AngleDeg(r20.plane.n, {0, -1, 0}), 20.0, 0.5);

    const auto tilted45 = SceneCloud(flat, testing::CameraPose({0, 0, 1.5}, 45 * kDeg, 0.0), 0.001);
    const SegmentationResult r45 = Segment(tilted45, o, density);
    EXPECT_FALSE(r45.valid) << ToString(density) << ": found a 45 deg plane";
    EXPECT_EQ(r45.status, GroundStatus::kNoPlane) << r45.reason;

    // The same 45° ground is found once the mount pitch says the camera looks down 45°.
    SegmenterOptions mounted = o;
    mounted.mount_pitch_deg = 45.0;
    const SegmentationResult rm = Segment(tilted45, mounted, density);
    ASSERT_TRUE(rm.valid) << rm.reason;
    EXPECT_NEAR(AngleDeg(rm.plane.n, CameraUpDirection(45.0)), 0.0, 0.5);
  }
}

TEST(GroundSegmenterTest, PlaneTooSteepAndCameraBelowPlane) {
  Scene flat;
  flat.max_range = 30.0;
  SegmenterOptions o;
  o.max_plane_tilt_deg = 10.0;  // the 20° ground passes RANSAC's ε = 30° but not this limit
  const auto tilted20 = SceneCloud(flat, testing::CameraPose({0, 0, 1.5}, 20 * kDeg, 0.0), 0.001);
  SegmentationResult r = Segment(tilted20, o);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.status, GroundStatus::kPlaneTooSteep) << r.reason;
  EXPECT_NE(r.reason.find("plane too steep"), std::string::npos);

  // A horizontal plane 1.5 above the camera (a ceiling): up-facing fit, but d < 0.
  std::vector<Eigen::Vector3f> ceiling;
  for (int i = 0; i < 150; ++i)
    for (int j = 0; j < 150; ++j) ceiling.emplace_back(-3.0f + 0.04f * i, -1.5f, 1.0f + 0.06f * j);
  r = Segment(ceiling);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.status, GroundStatus::kCameraBelowPlane) << r.reason;
  SegmenterOptions anywhere;
  anywhere.require_camera_above_plane = false;
  r = Segment(ceiling, anywhere);
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_NEAR(r.plane.d, -1.5, 1e-3);
}

struct SceneCase {
  double pitch_deg, roll_deg, height, noise;
};

TEST(GroundSegmenterTest, SyntheticSceneGroundAndObstacles) {
  const Scene scene = testing::ForestScene();
  for (const SceneCase& c : {SceneCase{0, 0, 1.5, 0.0}, SceneCase{8, -4, 1.2, 0.002},
                             SceneCase{15, 6, 2.0, 0.004}, SceneCase{-5, 3, 1.0, 0.003}}) {
    SCOPED_TRACE(::testing::Message() << "pitch " << c.pitch_deg << " roll " << c.roll_deg
                                      << " height " << c.height << " noise " << c.noise);
    const Similarity3 T =
        testing::CameraPose({0.3, 0.0, c.height}, c.pitch_deg * kDeg, c.roll_deg * kDeg, 0.05);
    const auto pts = SceneCloud(scene, T, c.noise);
    const SegmentationResult r = Segment(pts);
    ASSERT_TRUE(r.valid) << r.reason;
    const GroundPlane truth = testing::TrueGroundInCamera(T);
    EXPECT_LT(AngleDeg(r.plane.n, truth.n), 0.5);
    EXPECT_NEAR(r.plane.d, c.height, 0.02 * c.height);
    const CameraAttitude a = AttitudeFromPlane(r.plane, Camera320());
    EXPECT_NEAR(a.pitch_rad, c.pitch_deg * kDeg, 0.5 * kDeg);
    EXPECT_NEAR(a.roll_rad, c.roll_deg * kDeg, 0.5 * kDeg);
    // Obstacle labels against ray-cast ground truth (the object each point's viewing ray hits).
    int predicted = 0, true_pos = 0, tall = 0, tall_found = 0;
    for (const LabelledPoint& lp : r.labelled) {
      if (lp.label == PointLabel::kFiltered) continue;
      const Eigen::Vector3d p = lp.position.cast<double>();
      const testing::Hit hit = scene.Cast(T.translation, T.rotation * (p / p.z()));
      const bool obstacle = lp.label == PointLabel::kObstacle;
      predicted += obstacle;
      true_pos += obstacle && hit.object >= 1;
      if (hit.object >= 1 && hit.height > 2.0 * r.obstacle_threshold) {
        ++tall;
        tall_found += obstacle;
      }
    }
    ASSERT_GT(predicted, 100);
    ASSERT_GT(tall, 100);
    const double precision = static_cast<double>(true_pos) / predicted;
    const double recall = static_cast<double>(tall_found) / tall;
    EXPECT_GT(precision, 0.97);
    EXPECT_GT(recall, 0.95);
    std::printf(
        "[ scene ] pitch %5.1f roll %5.1f h %.1f noise %.3f: normal err %.3f deg, d err "
        "%.4f, obstacle precision %.3f recall %.3f (%d pts)\n",
        c.pitch_deg, c.roll_deg, c.height, c.noise, AngleDeg(r.plane.n, truth.n),
        r.plane.d - c.height, precision, recall, r.after_outliers);
  }
}

TEST(GroundSegmenterTest, RelativeUnitsAreScaleInvariant) {
  const Similarity3 T = testing::CameraPose({0, 0, 1.5}, 0.1, 0.03);
  const auto pts = SceneCloud(testing::ForestScene(), T, 0.002);
  const SegmentationResult base = Segment(pts);
  ASSERT_TRUE(base.valid) << base.reason;
  for (float k : {0.013f, 7.3f, 250.0f}) {
    std::vector<Eigen::Vector3f> scaled(pts);
    for (auto& p : scaled) p *= k;
    const SegmentationResult r = Segment(scaled);
    ASSERT_TRUE(r.valid) << r.reason;
    EXPECT_LT(AngleDeg(r.plane.n, base.plane.n), 0.01);
    EXPECT_NEAR(r.plane.d / k, base.plane.d, 1e-4 * base.plane.d);
    EXPECT_NEAR(r.obstacle_points_count, base.obstacle_points_count,
                0.005 * base.obstacle_points_count + 2);
    EXPECT_NEAR(r.after_voxel, base.after_voxel, 0.005 * base.after_voxel + 2);
  }
}

TEST(GroundSegmenterTest, AbsoluteUnitsEqualRelativeUnitsTimesMedianDepth) {
  const Similarity3 T = testing::CameraPose({0, 0, 1.5}, 0.05, 0.0);
  const auto pts = SceneCloud(testing::ForestScene(), T, 0.002);
  const SegmentationResult rel = Segment(pts);
  ASSERT_TRUE(rel.valid) << rel.reason;
  SegmenterOptions o;
  o.units = DistanceUnits::kAbsolute;
  const double u = rel.unit;
  o.voxel_leaf *= u;
  o.don_small_radius *= u;
  o.don_large_radius *= u;
  o.obstacle_margin *= u;
  o.local_ground.cell *= u;
  o.local_ground.max_offset *= u;
  // PCL's normal-plane distance is w·θ + (1 − w)·d, mixing radians with cloud units. Relative
  // units compare w·θ + (1 − w)·d/u with t; the same test in absolute units needs
  // w' = w·u / (w·u + 1 − w) and t' = t·u·(1 − w')/(1 − w).
  const double w = o.normal_distance_weight;
  o.normal_distance_weight = w * u / (w * u + (1.0 - w));
  o.distance_threshold *= u * (1.0 - o.normal_distance_weight) / (1.0 - w);
  const SegmentationResult ab = Segment(pts, o);
  ASSERT_TRUE(ab.valid) << ab.reason;
  EXPECT_EQ(ab.unit, 1.0);
  EXPECT_LT(AngleDeg(ab.plane.n, rel.plane.n), 0.05);
  EXPECT_NEAR(ab.plane.d, rel.plane.d, 2e-3 * rel.plane.d);
  EXPECT_NEAR(ab.obstacle_points_count, rel.obstacle_points_count,
              0.02 * rel.obstacle_points_count + 2);
}

TEST(GroundSegmenterTest, SameSeedSameResultDifferentSeedStillFindsGround) {
  const auto pts =
      SceneCloud(testing::ForestScene(), testing::CameraPose({0, 0, 1.5}, 0.1, 0), 0.003);
  const SegmentationResult a = Segment(pts, {}, DepthDensity::kDense, 11);
  const SegmentationResult b = Segment(pts, {}, DepthDensity::kDense, 11);
  const SegmentationResult c = Segment(pts, {}, DepthDensity::kDense, 12);
  ASSERT_TRUE(a.valid && b.valid && c.valid);
  EXPECT_EQ(a.plane.n, b.plane.n);
  EXPECT_EQ(a.plane.d, b.plane.d);
  EXPECT_EQ(a.obstacle_points_count, b.obstacle_points_count);
  EXPECT_LT(AngleDeg(a.plane.n, c.plane.n), 0.5);
}

// --threads: the normals stage runs its points in parallel; every count gives the same result.
TEST(GroundSegmenterTest, OneAndTwoLibraryThreadsGiveTheSameResult) {
  const auto pts =
      SceneCloud(testing::ForestScene(), testing::CameraPose({0, 0, 1.5}, 0.1, 0), 0.003);
  const int before = cv::getNumThreads();
  cv::setNumThreads(1);
  const SegmentationResult a = Segment(pts, {}, DepthDensity::kDense, 11);
  cv::setNumThreads(2);
  const SegmentationResult b = Segment(pts, {}, DepthDensity::kDense, 11);
  cv::setNumThreads(before);
  ASSERT_TRUE(a.valid && b.valid) << a.reason << " / " << b.reason;
  EXPECT_EQ(a.ground_candidates, b.ground_candidates);
  EXPECT_EQ(a.plane.n, b.plane.n);
  EXPECT_EQ(a.plane.d, b.plane.d);
  ASSERT_EQ(a.labelled.size(), b.labelled.size());
  for (size_t i = 0; i < a.labelled.size(); ++i) {
    EXPECT_EQ(a.labelled[i].label, b.labelled[i].label) << i;
    EXPECT_EQ(a.labelled[i].position, b.labelled[i].position) << i;
  }
}

// The grid neighbour search is an exact acceleration of PCL's kd-tree path: same outlier decisions,
// same ground candidates, same plane and labels (up to float summation order).
TEST(GroundSegmenterTest, GridNeighbourSearchEqualsPclKdTree) {
  for (double noise : {0.0, 0.01}) {
    const auto pts =
        SceneCloud(testing::ForestScene(), testing::CameraPose({0, 0, 1.5}, 0.12, 0.02), noise);
    SegmenterOptions kd;
    kd.neighbour_search = NeighbourSearch::kKdTree;
    const SegmentationResult a = Segment(pts, kd);
    const SegmentationResult b = Segment(pts);  // default: grid
    ASSERT_TRUE(a.valid && b.valid) << a.reason << " / " << b.reason;
    EXPECT_EQ(a.after_voxel, b.after_voxel);
    EXPECT_NEAR(a.after_outliers, b.after_outliers, 2);
    EXPECT_NEAR(a.ground_candidates, b.ground_candidates, 0.002 * a.ground_candidates + 2);
    EXPECT_LT(AngleDeg(a.plane.n, b.plane.n), 0.01);
    EXPECT_NEAR(a.plane.d, b.plane.d, 1e-4 * a.plane.d);
    EXPECT_NEAR(a.obstacle_points_count, b.obstacle_points_count,
                0.002 * a.obstacle_points_count + 2);
  }
}

// Stricter, on the cloud the speed benchmark segments (10 accumulated semi-dense keyframes along
// a flight): the grid's answers are PCL's, so every point gets the same label and RANSAC the
// same inliers.
TEST(GroundSegmenterTest, GridGivesTheKdTreeLabelsOnAnAccumulatedCloud) {
  const Scene scene = testing::ForestScene();
  std::vector<Eigen::Vector3f> cloud;
  const Similarity3 current =
      testing::CameraPose({0.2 * std::sin(3.6), 3.6, 1.5}, 10 * kDeg, 2 * kDeg, 0.03 * 3.6);
  for (int k = 0; k < 10; ++k) {
    const double y = 0.4 * k;
    const Similarity3 T =
        testing::CameraPose({0.2 * std::sin(y), y, 1.5}, 10 * kDeg, 2 * kDeg, 0.03 * y);
    testing::RenderOptions ro;
    ro.density = DepthDensity::kSemiDense;
    ro.coverage = 0.25;
    ro.relative_noise = 0.003;
    ro.seed = 1 + k;
    const auto rendered = testing::RenderKeyframe(scene, T, Camera320(), ro, k);
    const Similarity3 rel = current.Inverse() * T;
    for (const Eigen::Vector3f& p : BackProjectKeyframe(rendered.view, BackProjectionOptions{}))
      cloud.push_back(
          (rel.scale * rel.rotation * p.cast<double>() + rel.translation).cast<float>());
  }
  SegmenterOptions kd;
  kd.neighbour_search = NeighbourSearch::kKdTree;
  const SegmentationResult a = Segment(cloud, kd, DepthDensity::kSemiDense);
  const SegmentationResult b = Segment(cloud, {}, DepthDensity::kSemiDense);
  ASSERT_TRUE(a.valid && b.valid) << a.reason << " / " << b.reason;
  ASSERT_EQ(a.labelled.size(), b.labelled.size());
  int different = 0;
  for (size_t i = 0; i < a.labelled.size(); ++i) {
    EXPECT_EQ(a.labelled[i].position, b.labelled[i].position);
    different += a.labelled[i].label != b.labelled[i].label;
  }
  EXPECT_EQ(different, 0) << "of " << a.labelled.size();
  EXPECT_EQ(a.after_outliers, b.after_outliers);
  EXPECT_EQ(a.ground_candidates, b.ground_candidates);
  EXPECT_EQ(a.ransac_inliers, b.ransac_inliers);
  EXPECT_EQ(a.obstacle_points_count, b.obstacle_points_count);
  EXPECT_LT(AngleDeg(a.plane.n, b.plane.n), 1e-6);
  std::printf(
      "[ grid=kd ] %zu points, %d after outliers, %d candidates, %d inliers, %d obstacles\n",
      cloud.size(), b.after_outliers, b.ground_candidates, b.ransac_inliers,
      b.obstacle_points_count);
}

// Flat ground that rises into a 0.3 m crest (trailsim's `slope` undulates by 0.25 m over 10 m),
// with a 0.6 m box on the flat part. RANSAC fits the flat part, so measured from the plane the
// crest is "obstacle"; measured from the local ground only the box is.
TEST(GroundSegmenterTest, UndulatingGroundIsNotAnObstacleAboveTheLocalGround) {
  std::vector<Eigen::Vector3f> cloud;
  auto ground_z = [](double x) {
    const double s = x > 5.0 ? std::sin(M_PI * (x - 5.0) / 6.0) : 0.0;
    return 0.3 * s * s;
  };
  for (int i = 0; i < 275; ++i)
    for (int j = 0; j < 100; ++j) {
      const double x = 0.04 * i, y = -2.0 + 0.04 * j;
      cloud.emplace_back(x, y, ground_z(x));
    }
  const size_t ground_count = cloud.size();
  const double box_x = 2.0, box_floor = 0.0;
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 15; ++j) {
      cloud.emplace_back(box_x + 0.04 * i, 0.04 * j, box_floor + 0.6);  // top
      cloud.emplace_back(box_x, 0.04 * j, box_floor + 0.04 * i);        // front face
    }
  SegmenterOptions o;
  o.units = DistanceUnits::kAbsolute;
  o.up_axis = Eigen::Vector3d(0.0, 0.0, 1.0);
  o.require_camera_above_plane = false;
  o.voxel_leaf = 0.03;
  o.distance_threshold = 0.05;
  o.obstacle_margin = 0.15;
  o.local_ground.cell = 0.3;
  o.local_ground.max_offset = 0.4;
  auto obstacle_counts = [&](ObstacleReference reference) {
    o.obstacle_reference = reference;
    const SegmentationResult r = Segment(cloud, o);
    EXPECT_TRUE(r.valid) << r.reason;
    int on_ground = 0, on_box_top = 0, box_top = 0;
    for (const LabelledPoint& p : r.labelled) {
      const bool is_box = p.position.x() >= box_x - 0.01 && p.position.x() <= box_x + 0.6 &&
                          p.position.y() >= -0.01 && p.position.y() <= 0.6 &&
                          p.position.z() > ground_z(p.position.x()) + 0.05;
      const bool is_top = is_box && p.position.z() > box_floor + 0.55;
      box_top += is_top && p.label != PointLabel::kFiltered;
      if (p.label != PointLabel::kObstacle) continue;
      if (!is_box) ++on_ground;
      on_box_top += is_top;
    }
    EXPECT_GT(box_top, 20);
    EXPECT_EQ(on_box_top, box_top);  // both keep the box
    return std::make_pair(on_ground, static_cast<int>(r.labelled.size()));
  };
  const auto [plane_false, n_plane] = obstacle_counts(ObstacleReference::kPlane);
  const auto [local_false, n_local] = obstacle_counts(ObstacleReference::kLocalGround);
  EXPECT_GT(plane_false, n_plane / 10) << "the crests are above the plane's obstacle threshold";
  EXPECT_EQ(local_false, 0);
  EXPECT_GT(ground_count, 0u);
}

TEST(GroundSegmenterTest, OptionsValidation) {
  SegmenterOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error)) << error;
  o.don_large_radius = 0.01;  // below the small radius
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_THROW(GroundSegmenter{o}, std::invalid_argument);
  o = {};
  o.local_ground.quantile = 2.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("local ground quantile"), std::string::npos) << error;
}

}  // namespace
}  // namespace trailscope::ground_ransac
