// Diagnostics of SparseSfm on a recording in the TUM (or trailsim) layout (not a test; reads ground
// truth only to score):
//   sfm_real_diag DIR [FRAMES] [STEP]
// rectifies with DIR/camera.yaml as source_video does, feeds every STEP-th frame, prints per frame
// the state, the reason, the track counts and the ground-truth motion since the previous fed frame,
// and at the end the state counts and the ATE over the ok frames (one Sim(3), exact stamps).
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "trailscope/depth_sfm/sparse_sfm.h"
#include "trailscope/eval/absolute_trajectory_error.h"
#include "tum_sequence.h"

namespace sfm = trailscope::depth_sfm;
namespace ts = trailscope::testing;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s DIR [FRAMES] [STEP]\n", argv[0]);
    return 2;
  }
  const ts::TumSequence s = ts::ReadTumSequence(argv[1]);
  const int frames = argc > 2 ? std::atoi(argv[2]) : static_cast<int>(s.frames.size());
  const int step = argc > 3 ? std::max(1, std::atoi(argv[3])) : 1;
  const int w = s.camera.width, h = s.camera.height;
  const trailscope::Rectifier rect(s.camera, w, h);
  const trailscope::CameraModel& cam = rect.output_camera();
  trailscope::PinholeCamera K;
  K.fx = cam.fx, K.fy = cam.fy, K.cx = cam.cx, K.cy = cam.cy, K.width = w, K.height = h;
  sfm::SparseSfm sf(sfm::SfmOptions(), K, 5);
  std::vector<Eigen::Vector3d> est, gt;
  std::map<std::string, int> counts;
  int first_ok = -1, after = 0, ok_after = 0;
  const ts::TumPose* prev_gt = nullptr;
  for (int i = 0, n = 0; i < static_cast<int>(s.frames.size()) && n < frames; i += step, ++n) {
    cv::Mat raw = cv::imread(s.frames[i].path, cv::IMREAD_GRAYSCALE), img;
    rect.apply(raw, &img);
    const sfm::FrameResult r = sf.Process(img, s.frames[i].t_ns, i);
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
      est.push_back(r.T_world_cam.t);
      gt.push_back(g->centre);
    }
    std::printf(
        "%4d %-12s map %d kf %3lld tracks %4d pts %4d inl %4d gt %4.1f deg %4.1f mm %6.1f ms  %s\n",
        i, st.c_str(), r.map_id, static_cast<long long>(r.keyframe_id), r.tracked_features,
        r.tracked_points, r.pose_inliers, dang, dpos, r.timings.total_ms, r.reason.c_str());
  }
  std::printf("states:");
  for (const auto& [k, v] : counts) std::printf(" %s %d", k.c_str(), v);
  std::printf("; ok after the first ok %d/%d = %.1f%%\n", ok_after, after,
              after ? 100.0 * ok_after / after : 0.0);
  const trailscope::eval::AteResult a = trailscope::eval::AteOfPositions(est, gt);
  if (a.valid)
    std::printf("ATE %.4f m RMSE over %zu poses, path %.4f m = %.2f%%\n", a.error.rmse, est.size(),
                a.gt_path_length, 100 * a.error.rmse / a.gt_path_length);
  return 0;
}
