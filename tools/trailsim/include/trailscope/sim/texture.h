// A tiling colour texture with a mip pyramid, sampled trilinearly (so distant surfaces do not alias
// and flicker, which would break the photometric consistency of consecutive frames).
#pragma once

#include <opencv2/core.hpp>

#include <cmath>
#include <vector>

namespace trailscope::sim {

class Texture {
 public:
  Texture() = default;
  // `rgb`: CV_32FC3, square, power-of-two size, linear RGB; it tiles (wraps) in both directions.
  // `texel_m`: world size of one level-0 texel.
  Texture(const cv::Mat& rgb, float texel_m);

  // Colour at texture coordinates (s, t) in metres, for a pixel footprint of `footprint_m`.
  void sample(float s_m, float t_m, float footprint_m, float out[3]) const;
  float texel_m() const { return texel_m_; }
  bool empty() const { return levels_.empty(); }
  // Mean colour of the texture (the coarsest level).
  void mean(float out[3]) const;

 private:
  struct Level {
    int size = 0;  // power of two
    std::vector<float> rgb;
  };
  void bilinear(const Level& lv, float x, float y, float out[3]) const;
  std::vector<Level> levels_;
  float texel_m_ = 0.01f;
  float inv_texel_m_ = 100.f;
};

}  // namespace trailscope::sim
