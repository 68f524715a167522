// depth_lsd at the edges of its declared ranges (issue 18 item 6): focal lengths at and beyond the
// declared bounds, 16x16 frames, constant frames, options at extreme valid values, and the stereo
// geometry fed a camera or a pose that is not finite in float. Each run must end in a clean result
// (finite poses, depths finite or NaN for none) or a clean std::invalid_argument naming the value.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "flight_runner.h"
#include "trailscope/depth_lsd/depth_map.h"
#include "trailscope/depth_lsd/lsd_slam.h"

namespace trailscope::depth_lsd {
namespace {

using testing::CorridorSequence;
using testing::ToIntrinsics;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

LsdOptions WithInit(Initialization init) {
  LsdOptions o;
  o.initialization = init;
  return o;
}

// Checks one result and the keyframes it changed: every valid pose finite, every depth and
// variance finite or NaN ("none"), never infinite. Returns the number of valid poses.
int ExpectClean(LsdSlam& slam, const TrackResult& r, const std::string& what) {
  if (r.pose_valid) {
    EXPECT_TRUE(r.T_world_cam.translation().allFinite() &&
                r.T_world_cam.quaternion().coeffs().allFinite() &&
                std::isfinite(r.T_world_cam.scale()) && r.T_world_cam.scale() > 0)
        << what << " frame " << r.seq;
  }
  for (int id : r.changed_keyframes) {
    const KeyframeSnapshot s = slam.Snapshot(id);
    EXPECT_TRUE(s.T_world_cam.translation().allFinite()) << what << " keyframe " << id;
    int bad = 0;
    float first_bad = 0;
    for (const cv::Mat* m : {&s.idepth, &s.variance})
      for (int y = 0; y < m->rows; ++y)
        for (int x = 0; x < m->cols; ++x) {
          const float v = m->at<float>(y, x);
          if (!std::isnan(v) && !(std::isfinite(v) && v >= 0) && bad++ == 0) first_bad = v;
        }
    EXPECT_EQ(bad, 0) << what << " keyframe " << id << ": depths or variances like " << first_bad;
  }
  return r.pose_valid ? 1 : 0;
}

// Runs `frames` of the corridor flight rendered at (w, h), handing the core `K` (which need not be
// the camera the frames were rendered with). Returns the number of valid poses.
int RunCorridor(int w, int h, int frames, const PinholeCamera& K, const LsdOptions& o,
                const std::string& what) {
  const auto& seq = CorridorSequence(w, h, frames, 0.02 * frames);
  LsdSlam slam(o, K, 1);
  int valid = 0;
  for (int i = 0; i < frames; ++i)
    valid += ExpectClean(slam, slam.Process(seq.view(i).grey, int64_t{i} * 33333333, i), what);
  return valid;
}

TEST(DepthLsdEdges, IntrinsicsOutsideTheDeclaredRangeAreRefusedWithTheirValues) {
  const PinholeCamera good = ToIntrinsics(testing::MakeK(64, 48));
  struct Case {
    double fx, fy, cx;
    const char* says;
  };
  // 0.1 and 100 x the larger side (64) are the bounds: 6.4 and 6400 pixels.
  const Case cases[] = {
      {1e200, 1e200, good.cx, "fx=1e+200"},   {1e-300, 1e-300, good.cx, "fx=1e-300"},
      {6.39, 50, good.cx, "fx=6.39"},         {50, 6400.5, good.cx, "fy=6400.5"},
      {kInf, kInf, good.cx, "fx=inf"},        {kNaN, 50, good.cx, "> 0"},
      {50, 50, kNaN, "principal point (nan"}, {50, 50, 1e9, "principal point (1e+09"}};
  for (const Case& c : cases)
    for (Initialization init : {Initialization::kRandom, Initialization::kTwoView}) {
      PinholeCamera K = good;
      K.fx = c.fx, K.fy = c.fy, K.cx = c.cx;
      try {
        LsdSlam slam(WithInit(init), K, 1);
        ADD_FAILURE() << "fx=" << c.fx << " fy=" << c.fy << " cx=" << c.cx << " was accepted";
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
      }
    }
}

TEST(DepthLsdEdges, FocalLengthsAtTheDeclaredBoundsRunClean) {
  for (double per_side : {PinholeCamera::kMinFocalPerSide, PinholeCamera::kMaxFocalPerSide})
    for (Initialization init : {Initialization::kRandom, Initialization::kTwoView}) {
      PinholeCamera K = ToIntrinsics(testing::MakeK(64, 48));
      K.fx = K.fy = per_side * 64;
      RunCorridor(64, 48, 30, K, WithInit(init), "f=" + std::to_string(K.fx));
    }
}

TEST(DepthLsdEdges, SixteenBySixteenFramesRunClean) {
  for (Initialization init : {Initialization::kRandom, Initialization::kTwoView}) {
    const PinholeCamera K = ToIntrinsics(testing::MakeK(16, 16));
    RunCorridor(16, 16, 30, K, WithInit(init), "16x16");
    // The smallest frames the core takes with the smallest focal length of their range.
    PinholeCamera tiny = K;
    tiny.fx = tiny.fy = PinholeCamera::kMinFocalPerSide * 16;
    RunCorridor(16, 16, 30, tiny, WithInit(init), "16x16 f=1.6");
  }
  // Below 16 pixels a side: refused by name.
  PinholeCamera K = ToIntrinsics(testing::MakeK(15, 16));
  EXPECT_THROW(LsdSlam(LsdOptions(), K, 1), std::invalid_argument);
}

TEST(DepthLsdEdges, ConstantFramesGiveNoPoseAndNoDepth) {
  for (int value : {0, 128, 255})
    for (Initialization init : {Initialization::kRandom, Initialization::kTwoView}) {
      const PinholeCamera K = ToIntrinsics(testing::MakeK(64, 48));
      LsdSlam slam(WithInit(init), K, 1);
      const cv::Mat flat(48, 64, CV_8U, cv::Scalar(value));
      for (int i = 0; i < 20; ++i) {
        const TrackResult r = slam.Process(flat, int64_t{i} * 33333333, i);
        const std::string what = "constant " + std::to_string(value);
        ExpectClean(slam, r, what);
        // A frame without a single gradient carries no depth: no keyframe may hold an estimate.
        for (int id : r.changed_keyframes) {
          const KeyframeSnapshot s = slam.Snapshot(id);
          EXPECT_EQ(cv::countNonZero(s.idepth == s.idepth), 0) << what << " keyframe " << id;
        }
      }
    }
}

TEST(DepthLsdEdges, OptionsAtExtremeValidValuesRunClean) {
  struct Case {
    const char* name;
    void (*set)(LsdOptions*);
  };
  const Case cases[] = {
      {"sample_step 1e-30", [](LsdOptions* o) { o->stereo.sample_step = 1e-30; }},
      {"sample_step 1e30", [](LsdOptions* o) { o->stereo.sample_step = 1e30; }},
      {"max_idepth 1e300", [](LsdOptions* o) { o->stereo.max_idepth = 1e300; }},
      {"min_idepth 1e-300", [](LsdOptions* o) { o->stereo.min_idepth = 1e-300; }},
      {"min_use_grad 1e-30", [](LsdOptions* o) { o->stereo.min_use_grad = 1e-30; }},
      {"min_use_grad 1e30", [](LsdOptions* o) { o->stereo.min_use_grad = 1e30; }},
      {"camera_pixel_noise 1e300", [](LsdOptions* o) { o->stereo.camera_pixel_noise = 1e300; }},
      {"max_var 1e30, random_init_var 1e30",
       [](LsdOptions* o) { o->filter.max_var = o->filter.random_init_var = 1e30; }},
      {"random_init_var 1e-300", [](LsdOptions* o) { o->filter.random_init_var = 1e-300; }},
  };
  for (const Case& c : cases) {
    LsdOptions o;
    c.set(&o);
    std::string why;
    ASSERT_TRUE(o.IsValid(&why)) << c.name << ": " << why;
    RunCorridor(64, 48, 25, ToIntrinsics(testing::MakeK(64, 48)), o, c.name);
  }
}

// The root of the fx = 1e200 crash: the stereo geometry's rejections passed NaN, so the keyframe
// was sampled at NaN coordinates. A DepthMap (which takes its camera as given) with a focal length
// that is inf in float, or a pose that is not finite, must reject every candidate as geometry and
// leave every hypothesis as it was.
TEST(DepthLsdEdges, VariancesBeyondFloatAreRefusedByName) {
  // random_init_var = 1e300 once gave every random hypothesis an infinite variance.
  LsdOptions o;
  o.filter.random_init_var = 1e300;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("random_init_var"), std::string::npos) << why;
  o = LsdOptions();
  o.filter.max_var = 1e300;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("max_var"), std::string::npos) << why;
  EXPECT_THROW(LsdSlam(o, ToIntrinsics(testing::MakeK(64, 48)), 1), std::invalid_argument);
}

TEST(DepthLsdEdges, GeometryThatIsNotFiniteInFloatRejectsEveryCandidate) {
  const auto k = testing::MakeK(64, 48);
  const auto scene = ts::make_corridor_scene(21);
  const auto T0 = testing::Pose({0, 0, 0}, 0), T1 = testing::Pose({0.05, 0, 0.02}, 0.01);
  const cv::Mat img0 = ts::render_rects(scene, k, T0).grey,
                img1 = ts::render_rects(scene, k, T1).grey;
  const SE3 rel = testing::Relative(T1, T0);
  struct Case {
    const char* name;
    double fx;
    SE3 pose;
  };
  const double nan = kNaN;
  const Case cases[] = {
      {"fx 1e200", 1e200, rel},
      {"fx 1e-300", 1e-300, rel},
      {"NaN translation", k.fx, SE3(rel.quaternion(), Vec3(nan, 0, 0))},
      {"1e300 translation", k.fx, SE3(rel.quaternion(), Vec3(1e300, -1e300, 1e300))},
  };
  for (const Case& c : cases) {
    PinholeCamera K = ToIntrinsics(k);
    K.fx = K.fy = c.fx;
    const LsdOptions o;
    const ImagePyramid p0 = BuildPyramid(img0, K), p1 = BuildPyramid(img1, K);
    DepthMap dm(K, o);
    dm.SetKeyframeImage(p0);
    ASSERT_GT(dm.candidates().size(), 100u) << c.name;
    std::mt19937_64 rng(3);
    dm.InitializeRandom(&rng);
    const std::vector<DepthHypothesis> before = dm.hypotheses();
    const StereoStats st = dm.Update(p0, p1, c.pose);
    EXPECT_EQ(st.skipped_geometry, st.candidates) << c.name;
    for (size_t i = 0; i < before.size(); ++i) {
      ASSERT_EQ(before[i].valid, dm.hypotheses()[i].valid) << c.name;
      if (before[i].valid) {
        ASSERT_EQ(before[i].idepth, dm.hypotheses()[i].idepth) << c.name;
      }
    }
  }
}

}  // namespace
}  // namespace trailscope::depth_lsd
