#include "trailscope/depth_lsd/image_pyramid.h"

#include <stdexcept>
#include <string>

namespace trailscope::depth_lsd {
namespace {

void FillGradients(const cv::Mat& img, cv::Mat* igg) {
  const int w = img.cols, h = img.rows;
  igg->create(h, w, CV_32FC4);
  igg->setTo(cv::Scalar::all(0));
  for (int y = 0; y < h; ++y) {
    const float* r = img.ptr<float>(y);
    float* o = igg->ptr<float>(y);
    for (int x = 0; x < w; ++x) o[4 * x] = r[x];
  }
  for (int y = 1; y < h - 1; ++y) {
    const float* r = img.ptr<float>(y);
    const float* up = img.ptr<float>(y - 1);
    const float* dn = img.ptr<float>(y + 1);
    float* o = igg->ptr<float>(y);
    for (int x = 1; x < w - 1; ++x) {
      const float gx = 0.5f * (r[x + 1] - r[x - 1]);
      const float gy = 0.5f * (dn[x] - up[x]);
      o[4 * x + 1] = gx;
      o[4 * x + 2] = gy;
      o[4 * x + 3] = gx * gx + gy * gy;
    }
  }
}

}  // namespace

ImagePyramid BuildPyramid(const cv::Mat& grey, const PinholeCamera& K) {
  if (grey.empty() || grey.channels() != 1 || (grey.depth() != CV_8U && grey.depth() != CV_32F))
    throw std::invalid_argument("lsd::BuildPyramid: need a one-channel CV_8U or CV_32F image");
  if (grey.cols != K.width || grey.rows != K.height)
    throw std::invalid_argument("lsd::BuildPyramid: image is " + std::to_string(grey.cols) + "x" +
                                std::to_string(grey.rows) + ", intrinsics say " +
                                std::to_string(K.width) + "x" + std::to_string(K.height));
  if (grey.cols % 16 != 0 || grey.rows % 16 != 0)
    throw std::invalid_argument("lsd::BuildPyramid: image size must be a multiple of 16");
  ImagePyramid p;
  if (grey.depth() == CV_8U) {
    grey.convertTo(p.image[0], CV_32F);
  } else {
    p.image[0] = grey.clone();
  }
  for (int l = 1; l < kPyramidLevels; ++l) {
    const cv::Mat& src = p.image[l - 1];
    cv::Mat dst(src.rows / 2, src.cols / 2, CV_32F);
    for (int y = 0; y < dst.rows; ++y) {
      const float* a = src.ptr<float>(2 * y);
      const float* b = src.ptr<float>(2 * y + 1);
      float* o = dst.ptr<float>(y);
      for (int x = 0; x < dst.cols; ++x)
        o[x] = 0.25f * (a[2 * x] + a[2 * x + 1] + b[2 * x] + b[2 * x + 1]);
    }
    p.image[l] = dst;
  }
  for (int l = 0; l < kPyramidLevels; ++l) FillGradients(p.image[l], &p.igg[l]);
  return p;
}

}  // namespace trailscope::depth_lsd
