#include "trailscope/eval/mask_resize.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace trailscope::eval {
namespace {

TEST(MaskResizeTest, AreaThresholdKeepsPixelsAtLeastHalfCovered) {
  cv::Mat m(4, 4, CV_8UC1, cv::Scalar(0));
  m(cv::Rect(0, 0, 2, 2)).setTo(255);  // top-left block fully covered
  m.at<uchar>(2, 2) = 7;               // bottom-right block: 1/4 covered
  m.at<uchar>(0, 2) = 255;
  m.at<uchar>(1, 2) = 255;  // top-right block: 2/4 covered
  const cv::Mat half = ResizeMask(m, cv::Size(2, 2));
  ASSERT_EQ(half.size(), cv::Size(2, 2));
  EXPECT_EQ(half.at<uchar>(0, 0), 255);
  EXPECT_EQ(half.at<uchar>(0, 1), 255);  // exactly 0.5 counts
  EXPECT_EQ(half.at<uchar>(1, 1), 0);
  EXPECT_EQ(half.at<uchar>(1, 0), 0);
  MaskResizeOptions strict;
  strict.threshold = 0.75;
  EXPECT_EQ(ResizeMask(m, cv::Size(2, 2), strict).at<uchar>(0, 1), 0);
}

TEST(MaskResizeTest, NearestSamplesTheSourcePixel) {
  cv::Mat m(4, 4, CV_8UC1, cv::Scalar(0));
  m.at<uchar>(0, 0) = 1;
  MaskResizeOptions nearest;
  nearest.method = MaskResizeMethod::kNearest;
  const cv::Mat n = ResizeMask(m, cv::Size(2, 2), nearest);
  EXPECT_EQ(n.at<uchar>(0, 0), 255);
  EXPECT_EQ(cv::countNonZero(n), 1);
  EXPECT_EQ(cv::countNonZero(ResizeMask(m, cv::Size(2, 2))), 0);  // 1/4 coverage
}

TEST(MaskResizeTest, EnlargingKeepsTheShape) {
  cv::Mat m(2, 2, CV_8UC1, cv::Scalar(0));
  m.at<uchar>(0, 0) = 255;
  MaskResizeOptions nearest;
  nearest.method = MaskResizeMethod::kNearest;
  const cv::Mat a = ResizeMask(m, cv::Size(4, 4));
  const cv::Mat n = ResizeMask(m, cv::Size(4, 4), nearest);
  EXPECT_EQ(cv::countNonZero(n), 4);
  EXPECT_EQ(cv::countNonZero(a != n), 0);  // bilinear + 0.5 gives the same 2×2 block here
  EXPECT_EQ(cv::countNonZero(n(cv::Rect(0, 0, 2, 2))), 4);
}

TEST(MaskResizeTest, SameSizeBinarisesAndBadInputThrows) {
  cv::Mat m(3, 3, CV_8UC1, cv::Scalar(0));
  m.at<uchar>(1, 1) = 3;
  EXPECT_EQ(ResizeMask(m, m.size()).at<uchar>(1, 1), 255);
  EXPECT_THROW(ResizeMask(cv::Mat(), cv::Size(2, 2)), std::invalid_argument);
  EXPECT_THROW(ResizeMask(m, cv::Size(0, 2)), std::invalid_argument);
  MaskResizeOptions bad;
  bad.threshold = 0;
  EXPECT_THROW(ResizeMask(m, cv::Size(2, 2), bad), std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::eval
