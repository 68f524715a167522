// Diagnostics of LsdSlam on a real (or rendered) recording in the TUM layout (not a test; reads
// ground truth only to score):
//   depth_lsd_real_diag DIR [FRAMES] [STEP] [key=value ...]
// rectifies with DIR/camera.yaml as source_video does, feeds every STEP-th frame (a lower frame
// rate), prints per frame the state, the reason, the tracking residuals and the ground-truth motion
// since the previous fed frame, and at the end the state counts and the ATE (exact stamps).
// Keys: init=two_view|random, and a few options (see Apply()).
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "trailscope/depth_lsd/lsd_slam.h"
#include "trailscope/eval/absolute_trajectory_error.h"
#include "tum_sequence.h"

namespace lsd = trailscope::depth_lsd;
namespace ts = trailscope::testing;

namespace {

bool Apply(const std::string& kv, lsd::LsdOptions* o) {
  const size_t eq = kv.find('=');
  if (eq == std::string::npos) return false;
  const std::string k = kv.substr(0, eq), v = kv.substr(eq + 1);
  const double d = std::atof(v.c_str());
  if (k == "init")
    o->initialization =
        v == "random" ? lsd::Initialization::kRandom : lsd::Initialization::kTwoView;
  else if (k == "min_parallax_px")
    o->two_view.min_parallax_px = d;
  else if (k == "max_wait")
    o->two_view.max_wait_frames = static_cast<int>(d);
  else if (k == "min_inlier_ratio")
    o->two_view.min_inlier_ratio = d;
  else if (k == "min_good_ratio")
    o->tracker.min_good_ratio = d;
  else if (k == "max_abs_residual")
    o->tracker.max_abs_residual = d;
  else if (k == "camera_pixel_noise")
    o->stereo.camera_pixel_noise = d;
  else if (k == "motion_model")
    o->use_motion_model = d != 0;
  else if (k == "min_corner_fraction")
    o->two_view.min_corner_fraction = d;
  else if (k == "min_tpar")
    o->two_view.min_translation_parallax_px = d;
  else if (k == "kf_usage_weight")
    o->keyframe.kf_usage_weight = d;
  else if (k == "kf_dist_weight")
    o->keyframe.kf_dist_weight = d;
  else if (k == "min_frames_between_kf")
    o->keyframe.min_frames_between_keyframes = static_cast<int>(d);
  else if (k == "min_good_per_pixel")
    o->tracker.min_good_per_pixel = d;
  else if (k == "finest_level")
    o->tracker.finest_level = static_cast<int>(d);
  else
    return false;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s DIR [FRAMES] [STEP] [key=value ...]\n", argv[0]);
    return 2;
  }
  const ts::TumSequence s = ts::ReadTumSequence(argv[1]);
  const int frames = argc > 2 ? std::atoi(argv[2]) : static_cast<int>(s.frames.size());
  const int step = argc > 3 ? std::max(1, std::atoi(argv[3])) : 1;
  lsd::LsdOptions o;
  o.initialization = lsd::Initialization::kTwoView;
  for (int i = 4; i < argc; ++i)
    if (!Apply(argv[i], &o)) {
      std::fprintf(stderr, "unknown option %s\n", argv[i]);
      return 2;
    }
  const int w = s.camera.width, h = s.camera.height;
  const trailscope::Rectifier rect(s.camera, w, h);
  const trailscope::CameraModel& cam = rect.output_camera();
  trailscope::PinholeCamera K;
  K.fx = cam.fx, K.fy = cam.fy, K.cx = cam.cx, K.cy = cam.cy, K.width = w, K.height = h;
  std::printf("camera %dx%d fx %.2f fy %.2f cx %.2f cy %.2f (rectified)\n", w, h, K.fx, K.fy, K.cx,
              K.cy);
  lsd::LsdSlam slam(o, K, 7);
  std::vector<lsd::Vec3> est, gt;
  std::map<std::string, int> counts;
  int first_ok = -1, after = 0, ok_after = 0;
  const ts::TumPose* prev_gt = nullptr;
  for (int i = 0, n = 0; i < static_cast<int>(s.frames.size()) && n < frames; i += step, ++n) {
    cv::Mat raw = cv::imread(s.frames[i].path, cv::IMREAD_GRAYSCALE), img;
    rect.apply(raw, &img);
    const lsd::TrackResult r = slam.Process(img, s.frames[i].t_ns, i);
    const std::string st = trailscope::ToString(r.state);
    ++counts[st];
    if (r.state == trailscope::TrackingState::kOk && first_ok < 0) first_ok = n;
    if (first_ok >= 0) ++after, ok_after += r.state == trailscope::TrackingState::kOk;
    const ts::TumPose* g = s.PoseAt(s.frames[i].t_ns);
    double dang = NAN, dpos = NAN;
    if (g && prev_gt) {
      dang = g->q_world_cam.angularDistance(prev_gt->q_world_cam) * 180 / M_PI;
      dpos = (g->centre - prev_gt->centre).norm() * 1000;
    }
    prev_gt = g;
    if (r.state == trailscope::TrackingState::kOk && g) {
      est.push_back(r.T_world_cam.translation());
      gt.push_back(g->centre);
    }
    std::printf(
        "%4d %-12s kf %3d%s good %5.3f used %6d/%6d it %d/%d/%d/%d gt %4.1f deg %4.1f mm "
        "%5.1f ms  %s\n",
        i, st.c_str(), r.keyframe_id, r.is_new_keyframe ? "*" : " ", r.residuals.good_ratio(),
        r.residuals.used, r.residuals.total, r.iterations[4], r.iterations[3], r.iterations[2],
        r.iterations[1], dang, dpos, r.timings.total_ms, r.reason.c_str());
  }
  std::printf("states:");
  for (const auto& [k, v] : counts) std::printf(" %s %d", k.c_str(), v);
  std::printf("; ok after the first ok %d/%d = %.1f%%; keyframes %d\n", ok_after, after,
              after ? 100.0 * ok_after / after : 0.0, slam.num_keyframes());
  const trailscope::eval::AteResult al = trailscope::eval::AteOfPositions(est, gt);
  if (al.valid)
    std::printf("ATE %.4f m RMSE over %zu poses, path %.4f m = %.2f%%\n", al.error.rmse, est.size(),
                al.gt_path_length, 100 * al.rmse_fraction_of_path);
  return 0;
}
