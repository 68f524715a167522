#include "trailscope/depth_lsd/image_pyramid.h"

#include <gtest/gtest.h>

namespace trailscope::depth_lsd {
namespace {

PinholeCamera K640() {
  PinholeCamera K;
  K.fx = K.fy = 500, K.cx = 319.5, K.cy = 239.5, K.width = 640, K.height = 480;
  return K;
}

TEST(ImagePyramidTest, LevelsHaveHalvedSizesAndExactRampGradients) {
  const PinholeCamera K = K640();
  cv::Mat img(480, 640, CV_32F);
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x) img.at<float>(y, x) = 0.2f * x + 0.1f * y;
  const ImagePyramid p = BuildPyramid(img, K);
  for (int l = 0; l < kPyramidLevels; ++l) {
    EXPECT_EQ(p.width(l), 640 >> l);
    EXPECT_EQ(p.height(l), 480 >> l);
    const cv::Vec4f g = p.igg[l].at<cv::Vec4f>(p.height(l) / 2, p.width(l) / 2);
    // A linear ramp stays linear under 2x2 averaging; its slope doubles per level.
    EXPECT_NEAR(g[1], 0.2f * (1 << l), 1e-3);
    EXPECT_NEAR(g[2], 0.1f * (1 << l), 1e-3);
    EXPECT_NEAR(g[3], g[1] * g[1] + g[2] * g[2], 1e-3);
  }
}

TEST(ImagePyramidTest, LevelIntrinsicsKeepPixelCentres) {
  const PinholeCamera K = K640();
  const PinholeCamera K1 = AtLevel(K, 1);
  // The level-1 pixel (u1) covers level-0 pixels 2u1, 2u1+1: centre 2u1 + 0.5.
  EXPECT_DOUBLE_EQ(2 * K1.cx + 0.5, K.cx);
  EXPECT_DOUBLE_EQ(K1.fx, 250);
  EXPECT_EQ(AtLevel(K, 4).width, 40);
}

TEST(ImagePyramidTest, RefusesSizesThatAreNotMultiplesOf16) {
  PinholeCamera K = K640();
  K.width = 630;
  std::string why;
  EXPECT_FALSE(IsUsableByLsd(K, &why));
  EXPECT_EQ(why, "lsd::Intrinsics: width and height must be positive multiples of 16, got 630x480");
  EXPECT_THROW(BuildPyramid(cv::Mat(480, 630, CV_8U, cv::Scalar(0)), K), std::invalid_argument);
  EXPECT_THROW(BuildPyramid(cv::Mat(480, 640, CV_8U, cv::Scalar(0)), K), std::invalid_argument);
  EXPECT_THROW(BuildPyramid(cv::Mat(480, 640, CV_8UC3, cv::Scalar(0)), K640()),
               std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::depth_lsd
