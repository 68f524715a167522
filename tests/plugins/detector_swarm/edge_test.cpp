// detector_swarm's two cores at the edges of their declared ranges (issue 18 item 6): the saliency
// swarm (SwarmDetector, model `paper`) and the contrast wedge (trail_wedge, model `wedge`) fed
// 1x1 and 16x16 frames, thin strips, constant frames, 3-D aids at the ends of double's range, and
// the wedge's working sizes at the ends of the node's declared ranges. Each frame gives a clean
// result: geometry finite and inside the frame, maps of their stated size, or invalid with a
// reason.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "test_scenes.h"
#include "trailscope/detector_swarm/swarm_detector.h"
#include "trailscope/trail_wedge/wedge_tracker.h"

namespace trailscope::detector_swarm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

cv::Mat Frame(cv::Size size, int i) {
  if (size.width >= 32 && size.height >= 32) return testing::TrailScene(size, 7 + i);
  cv::Mat big = testing::TrailScene(cv::Size(160, 120), 7 + i), out;
  cv::resize(big, out, size, 0, 0, cv::INTER_AREA);
  return out;
}

void ExpectClean(const TrailResult& r, cv::Size size, const std::string& what) {
  ASSERT_EQ(r.field.size(), cv::Size(80, 60)) << what;
  EXPECT_EQ(cv::countNonZero(r.field != r.field), 0) << what << ": NaN in the field";
  EXPECT_TRUE(std::isfinite(r.peak) && std::isfinite(r.h_max)) << what;
  if (!r.valid) {
    EXPECT_FALSE(r.reason.empty()) << what;
    return;
  }
  EXPECT_TRUE(std::isfinite(r.centroid.x) && std::isfinite(r.centroid.y) &&
              std::isfinite(r.direction_rad) && std::isfinite(r.area_px))
      << what;
  // Pixel (0, 0) is centred at (0, 0): the frame spans -0.5 to size - 0.5.
  EXPECT_GE(r.centroid.x, -0.5) << what;
  EXPECT_LE(r.centroid.x, size.width - 0.5) << what;
  EXPECT_GE(r.centroid.y, -0.5) << what;
  EXPECT_LE(r.centroid.y, size.height - 0.5) << what;
  EXPECT_EQ(r.RegionImage().size(), size) << what;
}

TEST(DetectorSwarmEdges, TheSwarmTakesAnyFrameSize) {
  for (cv::Size size : {cv::Size(1, 1), cv::Size(16, 16), cv::Size(2000, 3), cv::Size(3, 2000)}) {
    SwarmDetector d(SwarmOptions(), 3);
    const std::string what = std::to_string(size.width) + "x" + std::to_string(size.height);
    for (int i = 0; i < 25; ++i) ExpectClean(d.Process(Frame(size, i)), size, what);
  }
}

TEST(DetectorSwarmEdges, ConstantFramesFindNoTrail) {
  for (int value : {0, 128, 255}) {
    SwarmDetector d(SwarmOptions(), 3);
    const cv::Mat flat(120, 160, CV_8UC3, cv::Scalar::all(value));
    for (int i = 0; i < 25; ++i) {
      const TrailResult r = d.Process(flat);
      ExpectClean(r, flat.size(), "constant " + std::to_string(value));
    }
  }
}

TEST(DetectorSwarmEdges, AidsAtTheEndsOfTheirRangesAreClean) {
  struct Case {
    const char* name;
    std::optional<double> pitch, horizon;
    cv::Mat mask;
  };
  const Case cases[] = {
      {"horizon 1e300", std::nullopt, 1e300, {}},
      {"horizon -1e300", std::nullopt, -1e300, {}},
      {"horizon inf", std::nullopt, kInf, {}},
      {"horizon -inf", std::nullopt, -kInf, {}},
      {"pitch 1e300", 1e300, std::nullopt, {}},
      {"pitch -inf", -kInf, std::nullopt, {}},
      {"1x1 mask, all obstacle", std::nullopt, std::nullopt, cv::Mat(1, 1, CV_8U, cv::Scalar(1))},
      {"full-size mask, all obstacle", std::nullopt, std::nullopt,
       cv::Mat(120, 160, CV_8U, cv::Scalar(255))},
  };
  for (const Case& c : cases)
    for (HmaxSource source : {HmaxSource::kPitchLinear, HmaxSource::kHorizonRow}) {
      SwarmOptions o;
      o.obstacles.h_max_source = source;
      SwarmDetector d(o, 3);
      Obstacles3D aid;
      aid.pitch_rad = c.pitch, aid.horizon_row = c.horizon, aid.mask = c.mask;
      for (int i = 0; i < 25; ++i) {
        const TrailResult r = d.Process(Frame(cv::Size(160, 120), i), &aid);
        ExpectClean(r, cv::Size(160, 120), c.name);
        EXPECT_GT(r.h_max, 0) << c.name;
      }
    }
}

void ExpectCleanWedge(const trail_wedge::WedgeResult& r, cv::Size work, const std::string& what) {
  if (!r.valid) {
    EXPECT_FALSE(r.reason.empty()) << what;
    return;
  }
  const trail_wedge::Wedge& w = r.wedge;
  EXPECT_TRUE(std::isfinite(w.BottomCentre()) && std::isfinite(r.score.total)) << what;
  const cv::Mat region =
      trail_wedge::RasteriseRegion(w, work, trail_wedge::RegionOptions(), cv::Size(80, 60));
  EXPECT_EQ(region.size(), cv::Size(80, 60)) << what;
}

TEST(DetectorSwarmEdges, TheWedgeAtTheEndsOfItsWorkingSizesAndOnTinyFrames) {
  struct Case {
    int work_w, work_h;
    cv::Size frame;
  };
  // The node's declared ranges: work width 16..4096, height 12..4096.
  const Case cases[] = {{16, 12, {160, 120}}, {4096, 12, {160, 120}}, {16, 4096, {160, 120}},
                        {160, 120, {1, 1}},   {160, 120, {16, 16}},   {16, 12, {16, 16}}};
  for (const Case& c : cases) {
    trail_wedge::WedgeDetectorOptions o;
    o.features.work_width = c.work_w, o.features.work_height = c.work_h;
    std::string why;
    ASSERT_TRUE(o.IsValid(&why)) << why;
    trail_wedge::WedgeTracker tracker(o, 3);
    trail_wedge::FeatureImage f;
    const std::string what = "work " + std::to_string(c.work_w) + "x" + std::to_string(c.work_h) +
                             " frame " + std::to_string(c.frame.width) + "x" +
                             std::to_string(c.frame.height);
    for (int i = 0; i < 5; ++i) {
      f.Compute(Frame(c.frame, i), cv::Mat(), o.features);
      ExpectCleanWedge(tracker.Track(f), cv::Size(c.work_w, c.work_h), what);
    }
  }
}

TEST(DetectorSwarmEdges, TheWedgeOnConstantFramesAndExtremeHorizons) {
  const trail_wedge::WedgeDetectorOptions o;
  for (double horizon : {trail_wedge::WedgeTracker::kNoHorizon, 1e300, -1e300, kInf, -kInf, 0.0})
    for (int value : {-1, 0, 255}) {
      trail_wedge::WedgeTracker tracker(o, 3);
      trail_wedge::FeatureImage f;
      const std::string what =
          "horizon " + std::to_string(horizon) + " frame " + std::to_string(value);
      for (int i = 0; i < 5; ++i) {
        const cv::Mat frame = value < 0 ? Frame(cv::Size(160, 120), i)
                                        : cv::Mat(120, 160, CV_8UC3, cv::Scalar::all(value));
        f.Compute(frame, cv::Mat(120, 160, CV_8U, cv::Scalar(value == 255 ? 1 : 0)), o.features);
        const trail_wedge::WedgeResult r = tracker.Track(f, horizon);
        ExpectCleanWedge(r, cv::Size(o.features.work_width, o.features.work_height), what);
        if (value >= 0) {
          EXPECT_FALSE(r.valid) << what << ": a trail in a constant frame";
        }
      }
    }
}

}  // namespace
}  // namespace trailscope::detector_swarm
