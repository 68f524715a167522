// depth_oracle at the edges of its declared ranges (issue 18 item 6): 16x16 frames, constant images
// and depths, depths at the ends of float's range, and options at the ends of theirs. Each frame
// gives a clean result: a finite pose, a keyframe whose inverse depth is finite and positive or NaN
// (none), or a result with ok false and a reason.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "trailscope/depth_oracle/depth_oracle.h"
#include "trailscope/trailsim/renderer.h"

namespace oracle = trailscope::depth_oracle;
namespace sim = trailscope::trailsim;

namespace {

const sim::RenderedFrame& Rendered() {
  static const sim::World world = sim::make_world(sim::scenario_by_name("curved"), 4, 20);
  static const sim::RenderedFrame f = sim::Renderer(world, sim::camera_for_size(64, 48)).render(5);
  return f;
}

void ExpectClean(const oracle::OracleResult& r, cv::Size size, const std::string& what) {
  if (!r.ok) {
    EXPECT_FALSE(r.reason.empty()) << what;
    return;
  }
  EXPECT_TRUE(r.T_world_cam.matrix().allFinite()) << what;
  if (!r.is_keyframe) return;
  const oracle::OracleKeyframe& k = r.keyframe;
  ASSERT_EQ(k.idepth.size(), size) << what;
  int points = 0;
  for (int y = 0; y < k.idepth.rows; ++y)
    for (int x = 0; x < k.idepth.cols; ++x) {
      const float d = k.idepth.at<float>(y, x), v = k.variance.at<float>(y, x);
      if (std::isnan(d)) continue;
      ++points;
      ASSERT_TRUE(std::isfinite(d) && d > 0 && std::isfinite(v) && v > 0)
          << what << " (" << x << ", " << y << ") idepth " << d << " variance " << v;
    }
  EXPECT_EQ(points, k.points) << what;
  EXPECT_TRUE(std::isfinite(k.coverage) && k.coverage >= 0 && k.coverage <= 1) << what;
}

void RunOracle(const oracle::OracleOptions& o, const cv::Mat& bgr, const cv::Mat& depth,
               const std::string& what) {
  oracle::DepthOracle d(o, 2);
  for (int i = 0; i < 3; ++i) {
    oracle::OracleInput in;
    in.seq = i, in.t_ns = int64_t{i} * 20000000;
    in.bgr = bgr, in.depth_m = depth;
    in.T_world_cam = Rendered().T_world_cam;
    ExpectClean(d.process(in), bgr.size(), what);
  }
}

TEST(DepthOracleEdges, TinyAndConstantFramesGiveACleanResult) {
  for (trailscope::DepthDensity density :
       {trailscope::DepthDensity::kDense, trailscope::DepthDensity::kSemiDense,
        trailscope::DepthDensity::kSparse}) {
    oracle::OracleOptions o;
    o.density = density, o.keyframe_every_n = 1;
    const std::string name = trailscope::ToString(density);
    cv::Mat bgr16, depth16;
    cv::resize(Rendered().bgr, bgr16, cv::Size(16, 16), 0, 0, cv::INTER_AREA);
    cv::resize(Rendered().depth_m, depth16, cv::Size(16, 16), 0, 0, cv::INTER_NEAREST);
    RunOracle(o, bgr16, depth16, name + " 16x16");
    RunOracle(o, cv::Mat(1, 1, CV_8UC3, cv::Scalar::all(9)), cv::Mat(1, 1, CV_32F, cv::Scalar(3.f)),
              name + " 1x1");
    for (int value : {0, 255})
      RunOracle(o, cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(value)), Rendered().depth_m,
                name + " constant image " + std::to_string(value));
    RunOracle(o, Rendered().bgr, cv::Mat(48, 64, CV_32F, cv::Scalar(2.f)),
              name + " constant depth");
  }
}

TEST(DepthOracleEdges, DepthsAtTheEndsOfFloatsRangeAreCleanlyLeftOut) {
  const float values[] = {std::numeric_limits<float>::denorm_min(),
                          1e-30f,
                          1e30f,
                          std::numeric_limits<float>::max(),
                          std::numeric_limits<float>::infinity(),
                          -1.f,
                          std::numeric_limits<float>::quiet_NaN()};
  for (float value : values) {
    oracle::OracleOptions o;
    o.keyframe_every_n = 1;
    cv::Mat depth = Rendered().depth_m.clone();
    depth(cv::Rect(0, 0, 32, 24)).setTo(value);
    RunOracle(o, Rendered().bgr, depth, "depth " + std::to_string(value));
  }
}

TEST(DepthOracleEdges, OptionsAtTheEndsOfTheirRangesGiveACleanResult) {
  struct Case {
    const char* name;
    void (*set)(oracle::OracleOptions*);
  };
  const Case cases[] = {
      {"scale 1e6", [](oracle::OracleOptions* o) { o->scale = 1e6; }},
      {"scale 1e-6", [](oracle::OracleOptions* o) { o->scale = 1e-6; }},
      {"random scale 1e-6..1e6",
       [](oracle::OracleOptions* o) {
         o->scale = 0, o->random_scale_min = 1e-6, o->random_scale_max = 1e6;
       }},
      {"depth range 1e-300..1e300",
       [](oracle::OracleOptions* o) { o->min_depth_m = 1e-300, o->max_depth_m = 1e300; }},
      {"noise 1e300, variance 1e300",
       [](oracle::OracleOptions* o) { o->idepth_noise_sigma = 1e300, o->base_variance = 1e300; }},
      {"variance 1e-300", [](oracle::OracleOptions* o) { o->base_variance = 1e-300; }},
      {"sparse, one corner, huge spacing",
       [](oracle::OracleOptions* o) {
         o->density = trailscope::DepthDensity::kSparse, o->max_corners = 1;
         o->corner_min_distance_px = 1e300, o->corner_quality = 1e-300;
       }},
      {"sparse, many corners",
       [](oracle::OracleOptions* o) {
         o->density = trailscope::DepthDensity::kSparse, o->max_corners = 1 << 30;
         o->corner_quality = 0.999999, o->corner_min_distance_px = 0;
       }},
      {"semi-dense, gradient 0",
       [](oracle::OracleOptions* o) {
         o->density = trailscope::DepthDensity::kSemiDense, o->min_gradient = 0;
       }},
      {"semi-dense, gradient 1e300",
       [](oracle::OracleOptions* o) {
         o->density = trailscope::DepthDensity::kSemiDense, o->min_gradient = 1e300;
       }},
  };
  for (const Case& c : cases) {
    oracle::OracleOptions o;
    o.keyframe_every_n = 1;
    c.set(&o);
    std::string why;
    ASSERT_TRUE(o.IsValid(&why)) << c.name << ": " << why;
    RunOracle(o, Rendered().bgr, Rendered().depth_m, c.name);
  }
}

// corner_min_distance_px = 1e300 (valid: >= 0) once crashed OpenCV's corner detector.
TEST(DepthOracleEdges, AHugeCornerDistanceGivesOneCorner) {
  oracle::OracleOptions o;
  o.keyframe_every_n = 1, o.density = trailscope::DepthDensity::kSparse,
  o.corner_min_distance_px = 1e300;
  oracle::DepthOracle d(o, 2);
  oracle::OracleInput in;
  in.bgr = Rendered().bgr, in.depth_m = Rendered().depth_m, in.T_world_cam = Rendered().T_world_cam;
  const oracle::OracleResult r = d.process(in);
  ASSERT_TRUE(r.is_keyframe) << r.reason;
  EXPECT_LE(r.keyframe.points, 1);
}

// scale = 1e300 once gave every estimate an inverse depth of 0, 1e-300 one of infinity, and a
// variance of 1e300 an infinite variance.
TEST(DepthOracleEdges, ScalesAndVariancesBeyondTheMapsFloatsAreRefusedOrLeftOut) {
  for (double scale : {1e300, 1e-300, 1e6 * 1.01, -1.0}) {
    oracle::OracleOptions o;
    o.scale = scale;
    std::string why;
    EXPECT_FALSE(o.IsValid(&why)) << scale;
    EXPECT_NE(why.find("scale"), std::string::npos) << why;
    EXPECT_THROW(oracle::DepthOracle(o, 1), std::invalid_argument) << scale;
  }
  oracle::OracleOptions o;
  o.scale = 0, o.random_scale_min = 1e-300, o.random_scale_max = 1e300;
  EXPECT_FALSE(o.IsValid(nullptr));
  // A variance float cannot hold: no estimate anywhere, a clean empty keyframe.
  o = oracle::OracleOptions();
  o.keyframe_every_n = 1, o.base_variance = 1e300;
  oracle::DepthOracle d(o, 2);
  oracle::OracleInput in;
  in.bgr = Rendered().bgr, in.depth_m = Rendered().depth_m, in.T_world_cam = Rendered().T_world_cam;
  const oracle::OracleResult r = d.process(in);
  ASSERT_TRUE(r.is_keyframe) << r.reason;
  EXPECT_EQ(r.keyframe.points, 0);
  EXPECT_EQ(cv::countNonZero(r.keyframe.idepth == r.keyframe.idepth), 0);
}

}  // namespace
