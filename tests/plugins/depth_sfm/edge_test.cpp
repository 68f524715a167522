// depth_sfm at the edges of its declared ranges (issue 18 item 6): focal lengths at and beyond the
// declared bounds, 16x16 frames, constant frames and options at extreme valid values. Each run
// ends in a clean result (finite poses, inverse depths finite and positive or NaN for none) or a
// clean std::invalid_argument naming the value.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "synthetic_flight.h"
#include "trailscope/depth_sfm/sparse_sfm.h"

namespace trailscope::depth_sfm {
namespace {

// The corridor flight rendered at 160x120 (f = 125), 40 frames over 1.2 m, optionally resized.
std::vector<cv::Mat> SmallFlight(int w = 160, int h = 120) {
  static const std::vector<cv::Mat> frames = [] {
    trailscope::testing::PinholeK k;
    k.width = 160, k.height = 120, k.fx = k.fy = 125, k.cx = 79.5, k.cy = 59.5;
    const auto scene = trailscope::testing::make_corridor_scene(3);
    std::vector<cv::Mat> out;
    for (const auto& T : testing::CorridorFlight(40, 1.2))
      out.push_back(trailscope::testing::render_rects(scene, k, T).grey);
    return out;
  }();
  if (w == 160 && h == 120) return frames;
  std::vector<cv::Mat> out;
  for (const cv::Mat& f : frames) {
    cv::Mat s;
    cv::resize(f, s, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    out.push_back(s);
  }
  return out;
}

PinholeCamera SmallK(int w = 160, int h = 120) {
  PinholeCamera K;
  K.width = w, K.height = h, K.fx = K.fy = 125.0 * w / 160, K.cx = (w - 1) * 0.5,
  K.cy = (h - 1) * 0.5;
  return K;
}

// Runs the frames; every valid pose finite, every keyframe's inverse depth finite and > 0 or NaN.
// Returns the number of frames with a valid pose.
int RunClean(const std::vector<cv::Mat>& frames, const PinholeCamera& K, const SfmOptions& o,
             const std::string& what) {
  SparseSfm sfm(o, K, 3);
  int valid = 0;
  auto check_keyframes = [&](const std::vector<KeyframeSnapshot>& kfs) {
    for (const KeyframeSnapshot& s : kfs) {
      EXPECT_TRUE(s.T_world_cam.t.allFinite() && std::isfinite(s.T_world_cam.s))
          << what << " keyframe " << s.id;
      for (int y = 0; y < s.inverse_depth.rows; ++y)
        for (int x = 0; x < s.inverse_depth.cols; ++x) {
          const float v = s.inverse_depth.at<float>(y, x), var = s.variance.at<float>(y, x);
          if (!std::isnan(v)) {
            ASSERT_TRUE(std::isfinite(v) && v > 0 && std::isfinite(var) && var >= 0)
                << what << " keyframe " << s.id << " (" << x << ", " << y << ") = " << v;
          }
        }
    }
  };
  for (size_t i = 0; i < frames.size(); ++i) {
    const FrameResult r =
        sfm.Process(frames[i], static_cast<int64_t>(i) * 33333333, static_cast<int>(i));
    if (r.pose_valid) {
      ++valid;
      EXPECT_EQ(r.state, TrackingState::kOk) << what;
      EXPECT_TRUE(r.T_world_cam.t.allFinite() && r.T_world_cam.q.coeffs().allFinite() &&
                  std::isfinite(r.T_world_cam.s))
          << what << " frame " << i;
    }
    check_keyframes(r.keyframes);
  }
  check_keyframes(sfm.Finish());
  return valid;
}

TEST(DepthSfmEdges, IntrinsicsOutsideTheDeclaredRangeAreRefusedWithTheirValues) {
  const double inf = std::numeric_limits<double>::infinity();
  // 0.1 and 100 x the larger side (160) are the bounds: 16 and 16000 pixels.
  const std::pair<double, const char*> cases[] = {{1e200, "fx=1e+200"},
                                                  {1e-300, "fx=1e-300"},
                                                  {15.9, "fx=15.9"},
                                                  {16000.5, "fx=16000.5"},
                                                  {inf, "fx=inf"}};
  for (const auto& [f, says] : cases) {
    PinholeCamera K = SmallK();
    K.fx = K.fy = f;
    try {
      SparseSfm sfm(SfmOptions(), K, 3);
      ADD_FAILURE() << "f=" << f << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  }
}

TEST(DepthSfmEdges, FocalLengthsAtTheDeclaredBoundsRunClean) {
  for (double per_side : {PinholeCamera::kMinFocalPerSide, PinholeCamera::kMaxFocalPerSide}) {
    PinholeCamera K = SmallK();
    K.fx = K.fy = per_side * 160;
    RunClean(SmallFlight(), K, SfmOptions(), "f=" + std::to_string(K.fx));
  }
}

TEST(DepthSfmEdges, SixteenBySixteenFramesRunClean) {
  RunClean(SmallFlight(16, 16), SmallK(16, 16), SfmOptions(), "16x16");
  PinholeCamera tiny = SmallK(16, 16);
  tiny.fx = tiny.fy = PinholeCamera::kMinFocalPerSide * 16;
  RunClean(SmallFlight(16, 16), tiny, SfmOptions(), "16x16 f=1.6");
}

TEST(DepthSfmEdges, ConstantFramesNeverGiveAPose) {
  for (int value : {0, 128, 255}) {
    const std::vector<cv::Mat> flat(20, cv::Mat(120, 160, CV_8U, cv::Scalar(value)));
    EXPECT_EQ(RunClean(flat, SmallK(), SfmOptions(), "constant " + std::to_string(value)), 0);
  }
}

}  // namespace
}  // namespace trailscope::depth_sfm
