// Grey float image pyramid (levels 0..4, 2x2 averaging) with central-difference gradients, stored
// interleaved as (I, gx, gy, |g|²) per pixel so one bilinear lookup serves the tracker.
#pragma once

#include <array>
#include <opencv2/core.hpp>

#include "trailscope/depth_lsd/intrinsics.h"
#include "trailscope/depth_lsd/options.h"

namespace trailscope::depth_lsd {

struct ImagePyramid {
  // igg[l]: CV_32FC4 (intensity, d/dx, d/dy, squared gradient magnitude); border gradients are 0.
  std::array<cv::Mat, kPyramidLevels> igg;
  // image[l]: CV_32F intensity only (same values as channel 0 of igg[l]).
  std::array<cv::Mat, kPyramidLevels> image;

  int width(int level) const { return image[level].cols; }
  int height(int level) const { return image[level].rows; }
};

// Builds the pyramid of a grey image (CV_8U or CV_32F, one channel) whose size must equal the
// intrinsics' size, a multiple of 16. Throws std::invalid_argument otherwise.
ImagePyramid BuildPyramid(const cv::Mat& grey, const PinholeCamera& K);

// Bilinear sample of a CV_32FC4 image at (x, y); the caller guarantees 0 ≤ x < cols−1, 0 ≤ y <
// rows−1.
inline void SampleBilinear4(const cv::Mat& m, float x, float y, float out[4]) {
  const int ix = static_cast<int>(x), iy = static_cast<int>(y);
  const float dx = x - ix, dy = y - iy;
  const float w00 = (1 - dx) * (1 - dy), w01 = dx * (1 - dy), w10 = (1 - dx) * dy, w11 = dx * dy;
  const float* p0 = m.ptr<float>(iy) + 4 * ix;
  const float* p1 = p0 + m.step1();
  for (int c = 0; c < 4; ++c)
    out[c] = w00 * p0[c] + w01 * p0[4 + c] + w10 * p1[c] + w11 * p1[4 + c];
}

// Raw-pointer versions for inner loops: `data` is row 0, `stride` the row length in floats.
inline void SampleBilinear4(const float* data, int stride, float x, float y, float out[4]) {
  const int ix = static_cast<int>(x), iy = static_cast<int>(y);
  const float dx = x - ix, dy = y - iy;
  const float w00 = (1 - dx) * (1 - dy), w01 = dx * (1 - dy), w10 = (1 - dx) * dy, w11 = dx * dy;
  const float* p0 = data + static_cast<ptrdiff_t>(iy) * stride + 4 * ix;
  const float* p1 = p0 + stride;
  for (int c = 0; c < 4; ++c)
    out[c] = w00 * p0[c] + w01 * p0[4 + c] + w10 * p1[c] + w11 * p1[4 + c];
}
inline float SampleBilinear(const float* data, int stride, float x, float y) {
  const int ix = static_cast<int>(x), iy = static_cast<int>(y);
  const float dx = x - ix, dy = y - iy;
  const float* p0 = data + static_cast<ptrdiff_t>(iy) * stride + ix;
  const float* p1 = p0 + stride;
  return (1 - dy) * ((1 - dx) * p0[0] + dx * p0[1]) + dy * ((1 - dx) * p1[0] + dx * p1[1]);
}

// Bilinear sample of a CV_32F image; same preconditions.
inline float SampleBilinear(const cv::Mat& m, float x, float y) {
  const int ix = static_cast<int>(x), iy = static_cast<int>(y);
  const float dx = x - ix, dy = y - iy;
  const float* p0 = m.ptr<float>(iy) + ix;
  const float* p1 = p0 + m.step1();
  return (1 - dy) * ((1 - dx) * p0[0] + dx * p0[1]) + dy * ((1 - dx) * p1[0] + dx * p1[1]);
}

}  // namespace trailscope::depth_lsd
