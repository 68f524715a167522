// ground_ransac's plain-cloud entry point on real clouds (shared/data/pcl_clouds, skipped when
// absent): ISPRS airborne terrain with ground labels, and mOSD Kinect table-top scenes with
// table/object labels. Prints the precision/recall numbers it asserts on.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <unordered_set>

#include "shared_data.h"
#include "trailscope/ground_ransac/ground_ransac.h"

namespace trailscope::ground_ransac {
namespace {

struct PrecisionRecall {
  int64_t tp = 0, fp = 0, fn = 0;
  double precision() const { return tp + fp > 0 ? static_cast<double>(tp) / (tp + fp) : 0.0; }
  double recall() const { return tp + fn > 0 ? static_cast<double>(tp) / (tp + fn) : 0.0; }
  void Add(bool predicted, bool truth) {
    tp += predicted && truth;
    fp += predicted && !truth;
    fn += !predicted && truth;
  }
};

uint64_t Key(const pcl::PointXYZ& p) {
  uint32_t b[3];
  std::memcpy(&b[0], &p.x, 4);
  std::memcpy(&b[1], &p.y, 4);
  std::memcpy(&b[2], &p.z, 4);
  return (static_cast<uint64_t>(b[0]) * 0x9E3779B97F4A7C15ull) ^
         (static_cast<uint64_t>(b[1]) << 21) ^
         (static_cast<uint64_t>(b[2]) * 0xC2B2AE3D27D4EB4Full);
}

// ISPRS filter-test reference samples: sampXX-utm.pcd (all returns) and sampXX-utm-ground.pcd (its
// ground subset). Aerial, z up, UTM coordinates: the plain-cloud entry point with up = +z, absolute
// units (metres), and no "camera above the plane" requirement. One plane per sample is a coarse
// terrain model (the samples are up to ~300 m wide and hilly), so a point is called ground when it
// is not an obstacle: height <= γ + υ above the fitted plane.
TEST(RealCloudsTest, IsprsTerrainGroundPrecisionRecall) {
  TRAILSCOPE_REQUIRE_SHARED_DATA("pcl_clouds/terrain");
  const auto dir = trailscope::testing::shared_data("pcl_clouds/terrain");
  GroundRansacOptions o;
  o.segmenter.units = DistanceUnits::kAbsolute;
  o.segmenter.up_axis = Eigen::Vector3d(0, 0, 1);
  o.segmenter.require_camera_above_plane = false;
  // Airborne LiDAR spacing is ~1–1.5 m: metre-scale leaf and normal radii, a RANSAC band of 1 m,
  // and obstacles (buildings, vegetation) more than 2 m above the band.
  o.segmenter.voxel_leaf = 1.0;
  o.segmenter.don_small_radius = 3.0;
  o.segmenter.don_large_radius = 9.0;
  o.segmenter.distance_threshold = 1.0;
  o.segmenter.obstacle_margin = 2.0;
  PrecisionRecall total;
  int samples = 0, valid = 0;
  for (const char* name :
       {"samp11", "samp12", "samp21", "samp22", "samp23", "samp24", "samp31", "samp41", "samp42",
        "samp51", "samp52", "samp53", "samp54", "samp61", "samp71"}) {
    pcl::PointCloud<pcl::PointXYZ> all, ground_only;
    if (pcl::io::loadPCDFile((dir / (std::string(name) + "-utm.pcd")).string(), all) != 0 ||
        pcl::io::loadPCDFile((dir / (std::string(name) + "-utm-ground.pcd")).string(),
                             ground_only) != 0)
      continue;
    ++samples;
    std::unordered_set<uint64_t> ground_keys;
    for (const auto& p : ground_only) ground_keys.insert(Key(p));
    // UTM values (~5e5, 5.4e6) lose everything in float maths: subtract the first point, in double.
    const double ox = all[0].x, oy = all[0].y, oz = all[0].z;
    std::vector<Eigen::Vector3f> pts;
    pts.reserve(all.size());
    for (const auto& p : all)
      pts.emplace_back(static_cast<float>(p.x - ox), static_cast<float>(p.y - oy),
                       static_cast<float>(p.z - oz));
    GroundRansac ground(o, 5);
    const GroundResult r = ground.ProcessCloud(pts, DepthDensity::kDense);
    PrecisionRecall pr;
    if (r.valid) {
      ++valid;
      for (size_t i = 0; i < pts.size(); ++i) {
        const PointLabel l = ClassifyPoint(r.plane, r.segmentation.mean_inlier_distance,
                                           r.segmentation.obstacle_threshold, pts[i]);
        const bool truth = ground_keys.count(Key(all[i])) > 0;
        pr.Add(l != PointLabel::kObstacle, truth);
        total.Add(l != PointLabel::kObstacle, truth);
      }
    }
    std::printf(
        "[ isprs %s ] %6zu pts, %5.1f%% ground: %s; ground precision %.3f recall %.3f "
        "(%.0f ms cpu: sor %.0f, normals %.0f, ransac %.0f)\n",
        name, all.size(), 100.0 * ground_only.size() / all.size(), r.reason.c_str(), pr.precision(),
        pr.recall(), r.timings.total_ms, r.timings.segmentation.outliers_ms,
        r.timings.segmentation.normals_ms, r.timings.segmentation.plane_ms);
  }
  if (samples == 0) GTEST_SKIP() << "no ISPRS sample could be read";
  std::printf("[ isprs all ] %d/%d valid, ground precision %.3f recall %.3f\n", valid, samples,
              total.precision(), total.recall());
  EXPECT_GE(valid, samples - 2);
  EXPECT_GT(total.precision(), 0.75);
  EXPECT_GT(total.recall(), 0.75);
}

// mOSD: organised Kinect clouds (camera frame) of objects on a table, label 1–9 table, >= 20
// objects. The Kinect looks down at the table by ~35–45°, so mount_pitch_deg = 40 (the option for
// cameras mounted looking down); relative units with the paper's defaults otherwise.
TEST(RealCloudsTest, MosdTableTopPlaneAndObjects) {
  TRAILSCOPE_REQUIRE_SHARED_DATA("pcl_clouds/mosd_test");
  const auto dir = trailscope::testing::shared_data("pcl_clouds/mosd_test");
  GroundRansacOptions o;
  o.segmenter.mount_pitch_deg = 40.0;
  PrecisionRecall objects_total, table_total;
  int scenes = 0, found = 0;
  for (int id = 0; id <= 60; id += 5) {
    pcl::PointCloud<pcl::PointXYZRGBL> cloud;
    if (pcl::io::loadPCDFile((dir / ("test" + std::to_string(id) + ".pcd")).string(), cloud) != 0)
      continue;
    ++scenes;
    std::vector<Eigen::Vector3f> pts;
    std::vector<uint32_t> labels;
    for (const auto& p : cloud)
      if (std::isfinite(p.z) && p.label != 0) {
        pts.push_back(p.getVector3fMap());
        labels.push_back(p.label);
      }
    // Ground truth table plane: least squares over the table-labelled points.
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    int n_table = 0;
    for (size_t i = 0; i < pts.size(); ++i)
      if (labels[i] < 20) {
        mean += pts[i].cast<double>();
        ++n_table;
      }
    mean /= n_table;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (size_t i = 0; i < pts.size(); ++i)
      if (labels[i] < 20) {
        const Eigen::Vector3d q = pts[i].cast<double>() - mean;
        cov += q * q.transpose();
      }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
    Eigen::Vector3d n_true = solver.eigenvectors().col(0);
    if (n_true.y() > 0) n_true = -n_true;

    GroundRansac ground(o, 5);
    const GroundResult r = ground.ProcessCloud(pts, DepthDensity::kDense);
    PrecisionRecall objects, table;
    double angle_deg = -1.0;
    if (r.valid) {
      angle_deg = std::acos(std::min(1.0, std::abs(r.plane.n.dot(n_true)))) * 180.0 / M_PI;
      if (angle_deg < 3.0) ++found;
      for (size_t i = 0; i < pts.size(); ++i) {
        const PointLabel l = ClassifyPoint(r.plane, r.segmentation.mean_inlier_distance,
                                           r.segmentation.obstacle_threshold, pts[i]);
        objects.Add(l == PointLabel::kObstacle, labels[i] >= 20);
        objects_total.Add(l == PointLabel::kObstacle, labels[i] >= 20);
        table.Add(l != PointLabel::kObstacle, labels[i] < 20);
        table_total.Add(l != PointLabel::kObstacle, labels[i] < 20);
      }
    }
    std::printf(
        "[ mosd test%-2d ] %s; table angle err %.2f deg, obstacle threshold %.3f m; "
        "objects P %.3f R %.3f; table P %.3f R %.3f (%.0f ms cpu)\n",
        id, r.reason.c_str(), angle_deg, r.segmentation.obstacle_threshold, objects.precision(),
        objects.recall(), table.precision(), table.recall(), r.timings.total_ms);
  }
  if (scenes == 0) GTEST_SKIP() << "no mOSD cloud could be read";
  std::printf("[ mosd all ] table found in %d/%d; objects P %.3f R %.3f; table P %.3f R %.3f\n",
              found, scenes, objects_total.precision(), objects_total.recall(),
              table_total.precision(), table_total.recall());
  EXPECT_GE(found, scenes - 1);
  EXPECT_GT(objects_total.precision(), 0.9);
  EXPECT_GT(table_total.recall(), 0.95);
}

}  // namespace
}  // namespace trailscope::ground_ransac
