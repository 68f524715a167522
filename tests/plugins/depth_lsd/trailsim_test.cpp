// depth_lsd on short trailsim renders (the ground-dominated forest scenes of the acceptance runs).
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "synthetic_sequence.h"
#include "trailscope/depth_lsd/lsd_slam.h"
#include "trailscope/trailsim/pinhole_camera.h"
#include "trailscope/trailsim/renderer.h"
#include "trailscope/trailsim/scenario_params.h"
#include "trailscope/trailsim/world.h"

namespace trailscope::depth_lsd {
namespace {

struct Rendered {
  std::vector<cv::Mat> grey, depth;
  std::vector<Eigen::Isometry3d> poses;
  PinholeCamera K;
};

const Rendered& Render(const std::string& scenario, int frames) {
  static std::map<std::string, std::unique_ptr<Rendered>> cache;
  auto& slot = cache[scenario + std::to_string(frames)];
  if (slot) return *slot;
  slot = std::make_unique<Rendered>();
  const trailsim::World world =
      trailsim::make_world(trailsim::scenario_by_name(scenario), 1, frames);
  const trailscope::PinholeCamera cam = trailsim::camera_for_size(320, 240);
  const trailsim::Renderer renderer(world, cam);
  for (int i = 0; i < frames; ++i) {
    const trailsim::RenderedFrame f = renderer.render(i);
    cv::Mat g;
    cv::cvtColor(f.bgr, g, cv::COLOR_BGR2GRAY);
    slot->grey.push_back(g);
    slot->depth.push_back(f.depth_m);
    slot->poses.push_back(f.T_world_cam);
  }
  slot->K.fx = cam.fx, slot->K.fy = cam.fy, slot->K.cx = cam.cx, slot->K.cy = cam.cy;
  slot->K.width = cam.width, slot->K.height = cam.height;
  return *slot;
}

// Regression: on the ground-dominated trailsim start (curved, seed 1, frame 0) the essential
// matrix's RANSAC returned the ground plane's twin motion (translation ~95° off, the depth map
// flattened: 64% median error). The two-view start must pick the true motion.
TEST(TrailsimTest, TwoViewStartOnGroundPlanePicksTheTrueMotion) {
  const Rendered& r = Render("curved", 40);
  LsdOptions o;
  o.initialization = Initialization::kTwoView;
  LsdSlam slam(o, r.K, 1);
  int init_seq = -1;
  Sim3 T_init;
  for (int i = 0; i < 40 && init_seq < 0; ++i) {
    const TrackResult t = slam.Process(r.grey[i], i * 20000000LL, i);
    if (t.pose_valid) init_seq = i, T_init = t.T_world_cam;
  }
  ASSERT_GE(init_seq, 1) << "two-view never initialised";
  // Translation direction of the initialising frame against the truth (keyframe 0 = frame 0).
  const Eigen::Vector3d gt = (r.poses[0].inverse() * r.poses[init_seq]).translation();
  const double cosang = T_init.translation().normalized().dot(gt.normalized());
  EXPECT_GT(cosang, std::cos(10.0 * M_PI / 180.0))
      << "angle " << std::acos(cosang) * 180 / M_PI << " deg";
  const KeyframeSnapshot s = slam.Snapshot(0);
  const cv::Mat gti = testing::InverseDepth(r.depth[0]);
  const double err =
      testing::MedianRelativeError(s.idepth, gti, testing::MedianScale(s.idepth, gti));
  EXPECT_LT(err, 0.3);
}

}  // namespace
}  // namespace trailscope::depth_lsd
