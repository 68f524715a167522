#include "trailscope/depth_sfm/feature_tracker.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "planes_scene.h"

namespace trailscope::depth_sfm {
namespace {

cv::Mat Texture(uint32_t seed) {
  cv::Mat t = trailscope::testing::make_noise_texture(1024, seed);
  return t(cv::Rect(100, 100, 640, 480)).clone();
}

TEST(FeatureTracker, DetectionIsBucketedAndSpaced) {
  FeatureOptions o;
  const FeatureTracker tracker(o);
  const cv::Mat img = Texture(1);
  const std::vector<cv::Point2f> pts = tracker.Detect(img, {});
  EXPECT_LE(static_cast<int>(pts.size()), o.max_features + o.grid_cols * o.grid_rows);
  EXPECT_GE(static_cast<int>(pts.size()), o.max_features * 3 / 4);
  std::vector<int> per_cell(o.grid_cols * o.grid_rows, 0);
  for (const cv::Point2f& p : pts) {
    EXPECT_GE(p.x, o.border_px);
    EXPECT_LT(p.x, img.cols - o.border_px);
    ++per_cell[static_cast<int>(p.y / (480.0 / o.grid_rows)) * o.grid_cols +
               static_cast<int>(p.x / (640.0 / o.grid_cols))];
  }
  const int cap = (o.max_features + o.grid_cols * o.grid_rows - 1) / (o.grid_cols * o.grid_rows);
  for (int c : per_cell) {
    EXPECT_GE(c, 1) << "an empty bucket on a textured image";
    EXPECT_LE(c, cap);
  }
  for (size_t i = 0; i < pts.size(); ++i)
    for (size_t j = i + 1; j < pts.size(); ++j)
      EXPECT_GE(cv::norm(pts[i] - pts[j]), o.min_distance_px - 1e-4);
}

TEST(FeatureTracker, ExistingPointsFillTheirBuckets) {
  const FeatureTracker tracker{FeatureOptions()};
  const cv::Mat img = Texture(2);
  const std::vector<cv::Point2f> first = tracker.Detect(img, {});
  const std::vector<cv::Point2f> again = tracker.Detect(img, first);
  EXPECT_LT(again.size(), first.size() / 10) << "full buckets must not receive new corners";
  for (const cv::Point2f& p : again)
    for (const cv::Point2f& q : first)
      EXPECT_GE(cv::norm(p - q), FeatureOptions().min_distance_px - 1e-4);
}

TEST(FeatureTracker, LowContrastCellsUseTheLowThreshold) {
  FeatureOptions o;
  const FeatureTracker tracker(o);
  cv::Mat img = Texture(3);
  cv::Mat left = img(cv::Rect(0, 0, 320, 480));
  left.convertTo(left, CV_8U, 0.15, 110);  // contrast below the main FAST threshold
  const std::vector<cv::Point2f> pts = tracker.Detect(img, {});
  int in_left = 0;
  for (const cv::Point2f& p : pts) in_left += p.x < 300;
  EXPECT_GT(in_left, 100);
  o.fast_min_threshold = o.fast_threshold;  // fallback off
  int in_left_off = 0;
  for (const cv::Point2f& p : FeatureTracker(o).Detect(img, {})) in_left_off += p.x < 300;
  EXPECT_LT(in_left_off, 20);
}

TEST(FeatureTracker, TracksAKnownSubpixelShift) {
  const FeatureTracker tracker{FeatureOptions()};
  const cv::Mat a = Texture(4);
  cv::Mat b;
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 3.5, 0, 1, -2.25);
  cv::warpAffine(a, b, shift, a.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  const std::vector<cv::Point2f> pts = tracker.Detect(a, {});
  std::vector<cv::Point2f> next;
  std::vector<unsigned char> ok;
  tracker.Track(tracker.BuildPyramid(a), tracker.BuildPyramid(b), pts, {}, &next, &ok);
  int good = 0, tracked = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (!ok[i]) continue;
    ++tracked;
    good += cv::norm(next[i] - pts[i] - cv::Point2f(3.5f, -2.25f)) < 0.1;
  }
  EXPECT_GE(tracked, 0.9 * pts.size());
  EXPECT_GE(good, 0.95 * tracked);
}

TEST(FeatureTracker, BlankOrUnrelatedImagesLoseTracks) {
  const FeatureTracker tracker{FeatureOptions()};
  const cv::Mat a = Texture(5);
  const std::vector<cv::Point2f> pts = tracker.Detect(a, {});
  const cv::Mat blank(480, 640, CV_8U, cv::Scalar(128));
  EXPECT_TRUE(tracker.Detect(blank, {}).empty());
  std::vector<cv::Point2f> next;
  std::vector<unsigned char> ok;
  tracker.Track(tracker.BuildPyramid(a), tracker.BuildPyramid(blank), pts, {}, &next, &ok);
  EXPECT_EQ(std::count(ok.begin(), ok.end(), 1), 0);
  tracker.Track(tracker.BuildPyramid(a), tracker.BuildPyramid(Texture(6)), pts, {}, &next, &ok);
  EXPECT_LT(std::count(ok.begin(), ok.end(), 1), static_cast<long>(pts.size() / 10))
      << "forward-backward check must reject tracks into an unrelated image";
}

TEST(FeatureTracker, InvalidOptionsThrow) {
  FeatureOptions o;
  o.klt_window_px = 20;
  EXPECT_THROW(FeatureTracker{o}, std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::depth_sfm
