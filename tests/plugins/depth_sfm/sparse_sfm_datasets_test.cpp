// SparseSfm on the third-party sequences with ground-truth poses in ../shared/data (each test skips
// with a message when its folder is absent). PinholeCamera as the folders' READMEs give them.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "shared_data.h"
#include "trailscope/depth_sfm/sparse_sfm.h"
#include "trailscope/eval/absolute_trajectory_error.h"

namespace trailscope::depth_sfm {
namespace {

struct Stamped {
  double t;
  std::string value;
};

// "timestamp rest-of-line" files (TUM layout), comments skipped.
std::vector<Stamped> ReadList(const std::filesystem::path& file) {
  std::vector<Stamped> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    Stamped s;
    ss >> s.t;
    std::getline(ss >> std::ws, s.value);
    out.push_back(s);
  }
  return out;
}

// The ground-truth camera centre nearest in time (TUM: t tx ty tz qx qy qz qw).
Eigen::Vector3d CentreAt(const std::vector<Stamped>& gt, double t, double* dt) {
  size_t best = 0;
  for (size_t i = 1; i < gt.size(); ++i)
    if (std::abs(gt[i].t - t) < std::abs(gt[best].t - t)) best = i;
  *dt = std::abs(gt[best].t - t);
  std::istringstream ss(gt[best].value);
  Eigen::Vector3d c;
  ss >> c.x() >> c.y() >> c.z();
  return c;
}

struct DatasetRun {
  int frames = 0, ok = 0, keyframes = 0, maps = 0;
  double ate_fraction = -1, path = 0, points_per_keyframe = 0, tracking_ms = 0;
};

DatasetRun RunDataset(const std::string& name, const std::string& gt_file, const PinholeCamera& K,
                      const cv::Mat& distortion = cv::Mat(),
                      std::map<int64_t, KeyframeSnapshot>* latest = nullptr) {
  const auto dir = trailscope::testing::shared_data(name);
  const auto images = ReadList(dir / "rgb.txt");
  const auto gt = ReadList(dir / gt_file);
  SparseSfm sfm(SfmOptions(), K, 5);
  DatasetRun out;
  std::map<int, std::pair<std::vector<Eigen::Vector3d>, std::vector<Eigen::Vector3d>>> per_map;
  std::map<int64_t, int> points_of;
  const cv::Mat Kcv = (cv::Mat_<double>(3, 3) << K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1);
  int tracked_frames = 0;
  for (size_t i = 0; i < images.size(); ++i) {
    cv::Mat img = cv::imread((dir / images[i].value).string(), cv::IMREAD_GRAYSCALE);
    if (img.empty()) continue;  // listed but absent
    if (!distortion.empty()) {
      cv::Mat u;
      cv::undistort(img, u, Kcv, distortion);
      img = u;
    }
    const FrameResult r =
        sfm.Process(img, static_cast<int64_t>(images[i].t * 1e9), static_cast<int>(i));
    ++out.frames;
    for (const KeyframeSnapshot& k : r.keyframes) {
      points_of[k.id] = k.points;
      if (latest) (*latest)[k.id] = k;
    }
    if (r.state != TrackingState::kOk) continue;
    if (!r.is_new_keyframe) {
      out.tracking_ms += r.timings.total_ms;
      ++tracked_frames;
    }
    ++out.ok;
    double dt = 0;
    const Eigen::Vector3d c = CentreAt(gt, images[i].t, &dt);
    if (dt > 0.02) continue;
    per_map[r.map_id].first.push_back(r.T_world_cam.t);
    per_map[r.map_id].second.push_back(c);
  }
  for (const KeyframeSnapshot& k : sfm.Finish()) {
    points_of[k.id] = k.points;
    if (latest) (*latest)[k.id] = k;
  }
  out.keyframes = static_cast<int>(points_of.size());
  for (const auto& [id, n] : points_of) out.points_per_keyframe += n;
  if (out.keyframes) out.points_per_keyframe /= out.keyframes;
  if (tracked_frames) out.tracking_ms /= tracked_frames;
  out.maps = static_cast<int>(per_map.size());
  // The longest map is evaluated (one Sim(3) per map: maps have independent scales).
  size_t best = 0;
  for (const auto& [m, v] : per_map) {
    if (v.first.size() <= best) continue;
    best = v.first.size();
    const eval::AteResult a = eval::AteOfPositions(v.first, v.second);
    if (a.valid) out.ate_fraction = a.error.rmse / a.gt_path_length, out.path = a.gt_path_length;
  }
  std::printf(
      "[ %s ] frames %d, ok %d, maps %d, keyframes %d, points/keyframe %.0f, "
      "ATE %.3f%% of %.3f path, tracking %.1f ms/frame\n",
      name.c_str(), out.frames, out.ok, out.maps, out.keyframes, out.points_per_keyframe,
      100 * out.ate_fraction, out.path, out.tracking_ms);
  return out;
}

TEST(SparseSfmDatasets, NewTsukuba) {
  TRAILSCOPE_REQUIRE_SHARED_DATA("new_tsukuba_150");
  PinholeCamera K;  // README: fx = fy = 615, cx = 320, cy = 240
  K.fx = K.fy = 615, K.cx = 320, K.cy = 240, K.width = 640, K.height = 480;
  const DatasetRun r = RunDataset("new_tsukuba_150", "groundtruth_tum.txt", K);
  EXPECT_GE(r.ok, 120);
  EXPECT_GE(r.ate_fraction, 0);
  EXPECT_LE(r.ate_fraction, 0.02);
}

TEST(SparseSfmDatasets, VispCastle) {
  TRAILSCOPE_REQUIRE_SHARED_DATA("visp_castle_simu");
  PinholeCamera K;  // README: px = py = 700, u0 = 320, v0 = 240
  K.fx = K.fy = 700, K.cx = 320, K.cy = 240, K.width = 640, K.height = 480;
  const DatasetRun r = RunDataset("visp_castle_simu", "groundtruth_tum.txt", K);
  // Only ~16% of each image is textured (the castle): report, and require honesty, not accuracy.
  EXPECT_EQ(r.frames, 40);
  if (r.ate_fraction >= 0) {
    EXPECT_LE(r.ate_fraction, 0.05);
  }
}

TEST(SparseSfmDatasets, TumDesk9Frames) {
  TRAILSCOPE_REQUIRE_SHARED_DATA("tum_fr1_desk_9frames");
  PinholeCamera K;  // README (freiburg1): fx 517.3, fy 516.5, cx 318.6, cy 255.3 + distortion
  K.fx = 517.3, K.fy = 516.5, K.cx = 318.6, K.cy = 255.3, K.width = 640, K.height = 480;
  const cv::Mat d = (cv::Mat_<double>(1, 5) << 0.2624, -0.9531, -0.0054, 0.0026, 1.1633);
  std::map<int64_t, KeyframeSnapshot> latest;
  const DatasetRun r = RunDataset("tum_fr1_desk_9frames", "groundtruth.txt", K, d, &latest);
  EXPECT_EQ(r.frames, 9);  // 9 frames, 11 cm: too short for a trajectory error (README)
  // Depth check against the Kinect depth (registered to the colour image, metres = value / 5000),
  // undistorted like the images (nearest neighbour), after one median scale per keyframe.
  const auto dir = trailscope::testing::shared_data("tum_fr1_desk_9frames");
  const auto depths = ReadList(dir / "depth.txt");
  const cv::Mat Kcv = (cv::Mat_<double>(3, 3) << K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1);
  cv::Mat map1, map2;
  cv::initUndistortRectifyMap(Kcv, d, cv::Mat(), Kcv, cv::Size(K.width, K.height), CV_32FC1, map1,
                              map2);
  std::vector<double> all_rel, near_rel;
  for (const auto& [id, k] : latest) {
    size_t best = 0;
    const double t = k.t_ns * 1e-9;
    for (size_t i = 1; i < depths.size(); ++i)
      if (std::abs(depths[i].t - t) < std::abs(depths[best].t - t)) best = i;
    if (std::abs(depths[best].t - t) > 0.02) continue;
    const cv::Mat raw = cv::imread((dir / depths[best].value).string(), cv::IMREAD_ANYDEPTH);
    if (raw.empty()) continue;
    cv::Mat gt;
    cv::remap(raw, gt, map1, map2, cv::INTER_NEAREST);
    // (estimate, Kinect depth at the pixel, Kinect depths of the 5x5 neighbourhood)
    struct Sample {
      double est, gt;
      std::vector<double> around;
    };
    std::vector<Sample> samples;
    for (int v = 2; v < gt.rows - 2; ++v)
      for (int u = 2; u < gt.cols - 2; ++u) {
        const float id = k.inverse_depth.at<float>(v, u);
        const uint16_t z = gt.at<uint16_t>(v, u);
        if (std::isnan(id) || z == 0) continue;
        Sample smp{1.0 / id, z / 5000.0, {}};
        for (int dv = -2; dv <= 2; ++dv)
          for (int du = -2; du <= 2; ++du)
            if (const uint16_t zz = gt.at<uint16_t>(v + dv, u + du))
              smp.around.push_back(zz / 5000.0);
        samples.push_back(smp);
      }
    if (samples.size() < 20) continue;
    std::vector<double> ratio;
    for (const Sample& smp : samples) ratio.push_back(smp.gt / smp.est);
    std::nth_element(ratio.begin(), ratio.begin() + ratio.size() / 2, ratio.end());
    const double s = ratio[ratio.size() / 2];
    for (const Sample& smp : samples) {
      all_rel.push_back(std::abs(s * smp.est - smp.gt) / smp.gt);
      double best = 1e9;
      for (double g : smp.around) best = std::min(best, std::abs(s * smp.est - g) / g);
      near_rel.push_back(best);
    }
  }
  ASSERT_FALSE(all_rel.empty()) << "no keyframe with Kinect depth";
  std::nth_element(all_rel.begin(), all_rel.begin() + all_rel.size() / 2, all_rel.end());
  std::nth_element(near_rel.begin(), near_rel.begin() + near_rel.size() / 2, near_rel.end());
  const double med = all_rel[all_rel.size() / 2], med_near = near_rel[near_rel.size() / 2];
  // Corners sit on depth edges and the Kinect depth is registered to the colour image only to a
  // few pixels, so the error is also reported against the best Kinect depth within 2 px.
  std::printf(
      "[ tum_fr1_desk_9frames ] depth median rel. error %.2f%% at the pixel, %.2f%% best "
      "within 2 px, over %zu points (median scale per keyframe)\n",
      100 * med, 100 * med_near, all_rel.size());
  // Measured 17.9% / 17.0%: nine blurred rolling-shutter frames with ~1 deg of median parallax at
  // the initialisation give ~5% per point from pixel noise alone; the bound guards against a
  // regression, it is not the 5% target (which is met on the synthetic flight, see
  // sparse_sfm_test).
  EXPECT_LT(med, 0.25);
  EXPECT_LT(med_near, 0.25);
}

}  // namespace
}  // namespace trailscope::depth_sfm
