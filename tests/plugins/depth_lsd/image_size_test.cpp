// Frames whose sides are not multiples of 16 (KITTI's 1226x370 and 1241x376): the core crops to
// the centred multiple-of-16 window and answers in the input's pixel frame (issue 22, item 2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "flight_runner.h"
#include "trailscope/depth_lsd/lsd_slam.h"
#include "trailscope/depth_lsd/work_window.h"

namespace trailscope::depth_lsd {
namespace {

TEST(WorkWindowTest, CentredMultipleOf16WindowAndShiftedPrincipalPoint) {
  PinholeCamera K;
  K.fx = 707.1, K.fy = 707.1, K.cx = 601.9, K.cy = 183.1, K.width = 1226, K.height = 370;
  const WorkWindow w = WorkWindow::For(K);
  EXPECT_EQ(w.rect, cv::Rect(5, 1, 1216, 368));
  EXPECT_EQ(w.work.width, 1216);
  EXPECT_EQ(w.work.height, 368);
  EXPECT_DOUBLE_EQ(w.work.cx, 601.9 - 5);
  EXPECT_DOUBLE_EQ(w.work.cy, 183.1 - 1);
  EXPECT_DOUBLE_EQ(w.work.fx, K.fx);
  EXPECT_TRUE(IsUsableByLsd(w.work, nullptr));

  K.width = 1241, K.height = 376;
  EXPECT_EQ(WorkWindow::For(K).rect, cv::Rect(4, 4, 1232, 368));
  K.width = 640, K.height = 480;  // already a multiple of 16: the whole frame
  EXPECT_EQ(WorkWindow::For(K).rect, cv::Rect(0, 0, 640, 480));
  K.width = 15;
  EXPECT_THROW(WorkWindow::For(K), std::invalid_argument);
}

TEST(WorkWindowTest, CropIsAViewAndEmbedPutsItBackWithNanOutside) {
  PinholeCamera K;
  K.fx = K.fy = 500, K.cx = 20, K.cy = 10, K.width = 37, K.height = 19;
  const WorkWindow w = WorkWindow::For(K);  // 32x16 at (2, 1)
  cv::Mat img(19, 37, CV_32F);
  for (int y = 0; y < 19; ++y)
    for (int x = 0; x < 37; ++x) img.at<float>(y, x) = 100.f * y + x;
  const cv::Mat c = w.Crop(img);
  EXPECT_EQ(c.size(), cv::Size(32, 16));
  EXPECT_EQ(c.data, img.ptr<uchar>(1) + 2 * sizeof(float));
  const cv::Mat back = w.Embed(c, NAN);
  EXPECT_EQ(back.size(), img.size());
  EXPECT_TRUE(std::isnan(back.at<float>(0, 0)));
  EXPECT_TRUE(std::isnan(back.at<float>(18, 36)));
  EXPECT_FLOAT_EQ(back.at<float>(1, 2), img.at<float>(1, 2));
  EXPECT_FLOAT_EQ(back.at<float>(16, 33), img.at<float>(16, 33));
  EXPECT_THROW(w.Crop(cv::Mat(19, 36, CV_32F)), std::invalid_argument);
}

// Fraction of the pixels with both depths whose relative inverse-depth error (after the median
// scale) exceeds 25%: at depth discontinuities a map in the wrong pixel frame is off by a factor.
double GrossErrorFraction(const cv::Mat& est, const cv::Mat& gt) {
  const double scale = testing::MedianScale(est, gt);
  int n = 0, gross = 0;
  for (int i = 0; i < est.rows * est.cols; ++i) {
    const float a = est.ptr<float>()[i], b = gt.ptr<float>()[i];
    if (std::isnan(a) || std::isnan(b)) continue;
    ++n;
    gross += std::abs(a * scale - b) > 0.25 * b;
  }
  return n ? static_cast<double>(gross) / n : 1.0;
}

// A corridor flight rendered at the odd size, with narrow panels standing in it (depth edges).
// Keyframe depth is compared with the rendered depth in the input's pixel frame, and with the
// rendered depth shifted by the crop offset (what a map left in the window's frame would match).
void FlyAtSize(int width, int height, double f, double cx, double cy) {
  testing::Sequence seq;
  seq.k.width = width, seq.k.height = height, seq.k.fx = seq.k.fy = f, seq.k.cx = cx, seq.k.cy = cy;
  seq.poses = testing::CorridorFlight(30, 0.6);
  seq.scene = ts::make_corridor_scene(7, 512);
  for (int i = 0; i < 8; ++i) {  // 0.3 m wide panels 2.5-6 m ahead, across the corridor
    const double x = -2.4 + 0.65 * i, z = 2.5 + 0.5 * i;
    seq.scene.push_back(
        {{x, -1.5, z}, {0.3, 0, 0}, {0, 2.5, 0}, ts::make_noise_texture(256, 40 + i)});
  }
  seq.cache.resize(seq.poses.size());
  LsdOptions o;
  o.initialization = Initialization::kTwoView;
  const testing::RunOutput run = testing::RunSequence(seq, o, 1);
  const eval::AteResult al = testing::Ate(seq, run);
  int ok = 0;
  for (const TrackResult& r : run.results) ok += r.state == TrackingState::kOk;
  const WorkWindow w = WorkWindow::For(testing::ToIntrinsics(seq.k));
  std::vector<double> err, gross, gross_shifted;
  for (const auto& [id, s] : run.latest) {
    ASSERT_EQ(s.idepth.size(), cv::Size(width, height)) << "keyframe " << id;
    ASSERT_EQ(s.variance.size(), cv::Size(width, height));
    ASSERT_EQ(s.grey.size(), cv::Size(width, height));
    for (int x = 0; x < width; ++x) {  // nothing outside the window
      if (w.rect.y > 0) {
        EXPECT_TRUE(std::isnan(s.idepth.at<float>(0, x)));
      }
      if (w.rect.y > 0) {
        EXPECT_TRUE(std::isnan(s.idepth.at<float>(height - 1, x)));
      }
    }
    for (int y = 0; y < height; ++y) {
      if (w.rect.x > 0) {
        EXPECT_TRUE(std::isnan(s.idepth.at<float>(y, 0)));
      }
      if (w.rect.x > 0) {
        EXPECT_TRUE(std::isnan(s.idepth.at<float>(y, width - 1)));
      }
    }
    const cv::Mat gt = testing::InverseDepth(seq.view(s.seq).depth);
    cv::Mat shifted(gt.size(), CV_32F, cv::Scalar(NAN));
    gt(cv::Rect(0, 0, w.rect.width, w.rect.height)).copyTo(shifted(w.rect));
    err.push_back(testing::MedianRelativeError(s.idepth, gt, testing::MedianScale(s.idepth, gt)));
    gross.push_back(GrossErrorFraction(s.idepth, gt));
    gross_shifted.push_back(GrossErrorFraction(s.idepth, shifted));
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  const double med = median(err), g = median(gross), g_shifted = median(gross_shifted);
  std::printf(
      "%dx%d (window %dx%d at %d,%d): ok %d of %zu, lost %d, keyframes %d, ATE %.3f%% of %.3f m, "
      "keyframe depth median error %.4f, pixels > 25%% off %.4f (against the crop-offset ground "
      "truth %.4f)\n",
      width, height, w.rect.width, w.rect.height, w.rect.x, w.rect.y, ok, run.results.size(),
      run.lost, run.keyframes, 100 * al.rmse_fraction_of_path, al.gt_path_length, med, g,
      g_shifted);
  EXPECT_EQ(run.lost, 0);
  EXPECT_GE(ok, 20);
  ASSERT_TRUE(al.valid);
  EXPECT_LT(al.rmse_fraction_of_path, 0.02);
  EXPECT_LT(med, 0.10);
  EXPECT_LT(g, 0.75 * g_shifted);
}

TEST(ImageSizeTest, Kitti1226x370) { FlyAtSize(1226, 370, 707.1, 601.9, 183.1); }
TEST(ImageSizeTest, Kitti1241x376) { FlyAtSize(1241, 376, 718.9, 607.2, 185.2); }

TEST(ImageSizeTest, FrameOfAnotherSizeIsRefused) {
  PinholeCamera K;
  K.fx = K.fy = 700, K.cx = 600, K.cy = 180, K.width = 1226, K.height = 370;
  LsdSlam slam(LsdOptions(), K, 1);
  EXPECT_THROW(slam.Process(cv::Mat(370, 1216, CV_8U, cv::Scalar(0)), 0, 0), std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::depth_lsd
