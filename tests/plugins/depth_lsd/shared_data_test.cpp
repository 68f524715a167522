// LsdSlam on the rendered sequences in ../shared/data with ground-truth poses (skipped when
// absent): new_tsukuba_150 (CG, 640x480 colour, run at 320x240) and visp_castle_simu (40 frames
// 640x480 grey).
#include "shared_data.h"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "trailscope/depth_lsd/lsd_slam.h"
#include "trailscope/eval/absolute_trajectory_error.h"

namespace trailscope::depth_lsd {
namespace {

struct TumSequence {
  std::vector<std::string> images;
  std::vector<Vec3> positions;
};

// Pairs rgb.txt and groundtruth_tum.txt line by line (both list the frames in order).
TumSequence ReadTum(const std::filesystem::path& dir) {
  TumSequence s;
  std::ifstream rgb(dir / "rgb.txt"), gt(dir / "groundtruth_tum.txt");
  std::string line;
  while (std::getline(rgb, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    double t;
    std::string f;
    is >> t >> f;
    s.images.push_back((dir / f).string());
  }
  while (std::getline(gt, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    double t, x, y, z;
    is >> t >> x >> y >> z;
    s.positions.emplace_back(x, y, z);
  }
  return s;
}

struct SharedRun {
  int frames = 0, lost = 0, keyframes = 0, valid = 0;
  eval::AteResult al;
};

SharedRun RunTum(const TumSequence& s, const PinholeCamera& K, const LsdOptions& o, double resize,
                 int max_frames) {
  LsdSlam slam(o, K, 1);
  SharedRun out;
  std::vector<Vec3> est, gt;
  const int n = std::min<int>(max_frames, std::min(s.images.size(), s.positions.size()));
  for (int i = 0; i < n; ++i) {
    cv::Mat img = cv::imread(s.images[i], cv::IMREAD_GRAYSCALE);
    if (img.empty()) ADD_FAILURE() << "cannot read " << s.images[i];
    if (resize != 1.0) cv::resize(img, img, cv::Size(K.width, K.height), 0, 0, cv::INTER_AREA);
    const TrackResult r = slam.Process(img, static_cast<int64_t>(i) * 33333333, i);
    ++out.frames;
    out.lost += r.state == TrackingState::kLost;
    if (r.pose_valid) {
      ++out.valid;
      est.push_back(r.T_world_cam.translation());
      gt.push_back(s.positions[i]);
    }
  }
  out.keyframes = slam.num_keyframes();
  out.al = eval::AteOfPositions(est, gt);
  return out;
}

void Report(const char* name, const SharedRun& r) {
  std::printf(
      "[%s] frames %d, with pose %d, lost %d, keyframes %d, ATE %.4f on path %.3f = %.2f%%\n", name,
      r.frames, r.valid, r.lost, r.keyframes, r.al.error.rmse, r.al.gt_path_length,
      100 * r.al.rmse_fraction_of_path);
}

TEST(SharedDataTest, NewTsukuba) {
  TRAILSCOPE_REQUIRE_SHARED_DATA("new_tsukuba_150");
  const TumSequence s = ReadTum(::trailscope::testing::shared_data("new_tsukuba_150"));
  ASSERT_GE(s.images.size(), 100u);
  PinholeCamera
      K;  // camera.yaml: fx = fy = 615, (320, 240) at 640x480; halved (pixel-centre aware)
  K.fx = K.fy = 615, K.cx = 320, K.cy = 240, K.width = 640, K.height = 480;
  K = AtLevel(K, 1);
  LsdOptions o;
  o.initialization = Initialization::kTwoView;  // random init measured 9.3% ATE here (report)
  const SharedRun r = RunTum(s, K, o, 0.5, 150);
  Report("tsukuba two-view 320x240", r);
  EXPECT_EQ(r.lost, 0);
  EXPECT_GT(r.valid, 130);
  ASSERT_TRUE(r.al.valid);
  EXPECT_LT(r.al.rmse_fraction_of_path, 0.03);  // measured 1.5%
}

TEST(SharedDataTest, VispCastle) {
  TRAILSCOPE_REQUIRE_SHARED_DATA("visp_castle_simu");
  const TumSequence s = ReadTum(::trailscope::testing::shared_data("visp_castle_simu"));
  ASSERT_GE(s.images.size(), 30u);
  PinholeCamera K;  // Config/chateau_depth.xml: px = py = 700, (320, 240)
  K.fx = K.fy = 700, K.cx = 320, K.cy = 240, K.width = 640, K.height = 480;
  LsdOptions o;
  o.initialization = Initialization::kTwoView;
  const SharedRun r = RunTum(s, K, o, 1.0, 40);
  Report("castle two-view 640x480", r);
  EXPECT_EQ(r.lost, 0);
  EXPECT_GT(r.valid, 30);
  ASSERT_TRUE(r.al.valid);
  EXPECT_LT(r.al.rmse_fraction_of_path, 0.03);  // measured 1.6%
}

}  // namespace
}  // namespace trailscope::depth_lsd
