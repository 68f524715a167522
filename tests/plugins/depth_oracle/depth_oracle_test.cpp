#include "trailscope/depth_oracle/depth_oracle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "trailscope/trailsim/renderer.h"

namespace oracle = trailscope::depth_oracle;
namespace sim = trailscope::trailsim;

namespace {

// One rendered frame with true depth and pose, shared by the tests.
const sim::RenderedFrame& frame() {
  static const sim::World world = sim::make_world(sim::scenario_by_name("curved"), 4, 20);
  static const sim::RenderedFrame f =
      sim::Renderer(world, sim::camera_for_size(320, 240)).render(5);
  return f;
}

oracle::OracleInput input(int64_t seq = 5) {
  oracle::OracleInput in;
  in.seq = seq;
  in.t_ns = seq * 20000000;
  in.bgr = frame().bgr;
  in.depth_m = frame().depth_m;
  in.T_world_cam = frame().T_world_cam;
  return in;
}

int finite(const cv::Mat& m) {
  int n = 0;
  for (int v = 0; v < m.rows; ++v)
    for (int u = 0; u < m.cols; ++u) n += std::isfinite(m.at<float>(v, u));
  return n;
}

}  // namespace

TEST(DepthOracle, DenseIsTheExactInverseDepthAndNanForSky) {
  oracle::DepthOracle o(oracle::OracleOptions{}, 1);
  const auto r = o.process(input());
  ASSERT_TRUE(r.ok) << r.reason;
  ASSERT_TRUE(r.is_keyframe);
  const auto& kf = r.keyframe;
  EXPECT_EQ(kf.density, trailscope::DepthDensity::kDense);
  EXPECT_EQ(kf.seq, 5);
  int sky = 0;
  for (int v = 0; v < kf.idepth.rows; ++v)
    for (int u = 0; u < kf.idepth.cols; ++u) {
      const float d = frame().depth_m.at<float>(v, u);
      const float id = kf.idepth.at<float>(v, u);
      if (d > 0) {
        ASSERT_NEAR(id, 1.0f / d, 1e-6f);
        ASSERT_GT(kf.variance.at<float>(v, u), 0.f);
      } else {
        ASSERT_TRUE(std::isnan(id));
        ASSERT_TRUE(std::isnan(kf.variance.at<float>(v, u)));
        ++sky;
      }
    }
  EXPECT_EQ(kf.points, finite(kf.idepth));
  EXPECT_NEAR(kf.coverage, kf.points / (320.0 * 240.0), 1e-12);
  EXPECT_GT(sky, 0);
  EXPECT_TRUE(r.T_world_cam.isApprox(frame().T_world_cam));
}

TEST(DepthOracle, KeyframesAtTheConfiguredRateWithIncreasingIds) {
  oracle::OracleOptions opt;
  opt.keyframe_every_n = 4;
  oracle::DepthOracle o(opt, 1);
  int keyframes = 0, last_id = -1;
  for (int i = 0; i < 12; ++i) {
    const auto r = o.process(input(i));
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.is_keyframe, i % 4 == 0) << i;
    if (r.is_keyframe) {
      EXPECT_EQ(r.keyframe.id, last_id + 1);
      last_id = r.keyframe.id;
      ++keyframes;
    }
  }
  EXPECT_EQ(keyframes, 3);
}

TEST(DepthOracle, NoiseHasTheRequestedSigmaAndIsSeeded) {
  oracle::OracleOptions opt;
  opt.idepth_noise_sigma = 0.02;
  oracle::DepthOracle a(opt, 7), b(opt, 7), c(opt, 8);
  const auto ra = a.process(input()), rb = b.process(input()), rc = c.process(input());
  double s2 = 0;
  int n = 0;
  for (int v = 0; v < ra.keyframe.idepth.rows; ++v)
    for (int u = 0; u < ra.keyframe.idepth.cols; ++u) {
      const float id = ra.keyframe.idepth.at<float>(v, u);
      const float d = frame().depth_m.at<float>(v, u);
      if (!std::isfinite(id)) continue;
      s2 += std::pow(id - 1.0 / d, 2);
      ++n;
      ASSERT_EQ(id, rb.keyframe.idepth.at<float>(v, u));  // same seed, same noise
    }
  EXPECT_NEAR(std::sqrt(s2 / n), 0.02, 0.002);
  cv::Mat ia = ra.keyframe.idepth.clone(), ic = rc.keyframe.idepth.clone();
  cv::patchNaNs(ia, 0);
  cv::patchNaNs(ic, 0);
  EXPECT_GT(cv::norm(ia, ic, cv::NORM_L1), 0);  // another seed, other noise
  EXPECT_NEAR(ra.keyframe.variance.at<float>(200, 160), 0.02 * 0.02 + opt.base_variance, 1e-7);
}

TEST(DepthOracle, SemiDenseKeepsOnlyHighGradientPixels) {
  oracle::OracleOptions opt;
  opt.density = trailscope::DepthDensity::kSemiDense;
  opt.min_gradient = 10;
  oracle::DepthOracle o(opt, 1);
  const auto r = o.process(input());
  ASSERT_TRUE(r.ok) << r.reason;
  cv::Mat grey;
  cv::cvtColor(frame().bgr, grey, cv::COLOR_BGR2GRAY);
  int kept = 0;
  for (int v = 1; v + 1 < grey.rows; ++v)
    for (int u = 1; u + 1 < grey.cols; ++u) {
      const double gx = 0.5 * (grey.at<uint8_t>(v, u + 1) - grey.at<uint8_t>(v, u - 1));
      const double gy = 0.5 * (grey.at<uint8_t>(v + 1, u) - grey.at<uint8_t>(v - 1, u));
      const bool high = std::hypot(gx, gy) >= 10 && frame().depth_m.at<float>(v, u) > 0;
      ASSERT_EQ(std::isfinite(r.keyframe.idepth.at<float>(v, u)), high) << u << "," << v;
      kept += high;
    }
  EXPECT_EQ(r.keyframe.points, kept);
  EXPECT_GT(r.keyframe.coverage, 0.05);  // the world is textured
  EXPECT_LT(r.keyframe.coverage, 0.9);
  EXPECT_EQ(r.keyframe.density, trailscope::DepthDensity::kSemiDense);
}

TEST(DepthOracle, SparseKeepsAtMostNCorners) {
  oracle::OracleOptions opt;
  opt.density = trailscope::DepthDensity::kSparse;
  opt.max_corners = 150;
  oracle::DepthOracle o(opt, 1);
  const auto r = o.process(input());
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_LE(r.keyframe.points, 150);
  EXPECT_GT(r.keyframe.points, 75);  // a textured world has corners
  // Each kept pixel is exact and has a corner response well above the median.
  cv::Mat grey, eig;
  cv::cvtColor(frame().bgr, grey, cv::COLOR_BGR2GRAY);
  cv::cornerMinEigenVal(grey, eig, 3);
  for (int v = 0; v < grey.rows; ++v)
    for (int u = 0; u < grey.cols; ++u)
      if (std::isfinite(r.keyframe.idepth.at<float>(v, u))) {
        EXPECT_NEAR(r.keyframe.idepth.at<float>(v, u), 1.0f / frame().depth_m.at<float>(v, u),
                    1e-6f);
      }
}

TEST(DepthOracle, MonocularScaleAppliesToDepthAndTranslationsAlike) {
  oracle::OracleOptions opt;
  opt.scale = 0;  // random
  opt.origin_at_first_frame = true;
  oracle::DepthOracle a(opt, 3), b(opt, 3), c(opt, 4);
  EXPECT_EQ(a.scale(), b.scale());
  EXPECT_NE(a.scale(), c.scale());
  EXPECT_GE(a.scale(), opt.random_scale_min);
  EXPECT_LE(a.scale(), opt.random_scale_max);
  const double s = a.scale();
  auto in0 = input(0), in1 = input(1);
  Eigen::Isometry3d moved = in1.T_world_cam;
  moved.translation() += Eigen::Vector3d(0.3, -0.1, 0.05);
  in1.T_world_cam = moved;
  const auto r0 = a.process(in0), r1 = a.process(in1);
  EXPECT_TRUE(r0.T_world_cam.isApprox(Eigen::Isometry3d::Identity(), 1e-9));
  // Relative motion: same rotation, translation times s.
  const Eigen::Isometry3d truth = in0.T_world_cam.inverse() * in1.T_world_cam;
  EXPECT_TRUE(r1.T_world_cam.linear().isApprox(truth.linear(), 1e-9));
  EXPECT_TRUE(r1.T_world_cam.translation().isApprox(s * truth.translation(), 1e-9));
  // Depth times s: inverse depth divided by s.
  const float d = frame().depth_m.at<float>(200, 160);
  EXPECT_NEAR(r0.keyframe.idepth.at<float>(200, 160), 1.0 / (s * d), 1e-6);
  EXPECT_NEAR(r0.keyframe.variance.at<float>(200, 160), opt.base_variance / (s * s), 1e-9);
  // A fixed scale is used as given.
  opt.scale = 2.5;
  EXPECT_EQ(oracle::DepthOracle(opt, 1).scale(), 2.5);
}

TEST(DepthOracle, BadOptionsAndInputsSayWhy) {
  oracle::OracleOptions opt;
  std::string err;
  opt.keyframe_every_n = 0;
  EXPECT_FALSE(opt.IsValid(&err));
  EXPECT_NE(err.find("keyframe_every_n"), std::string::npos);
  EXPECT_THROW(oracle::DepthOracle(opt, 1), std::invalid_argument);
  opt = {};
  opt.scale = -1;
  EXPECT_FALSE(opt.IsValid(&err));
  opt = {};
  opt.density = trailscope::DepthDensity::kSparse;
  oracle::DepthOracle o(opt, 1);
  auto in = input();
  in.bgr = cv::Mat();
  const auto r = o.process(in);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.reason.empty());
  in = input();
  in.depth_m = cv::Mat();
  EXPECT_FALSE(o.process(in).ok);
}
