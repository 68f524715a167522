// A tiling colour texture with a mip pyramid, sampled trilinearly (so distant surfaces do not alias
// and flicker, which would break the photometric consistency of consecutive frames).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <opencv2/core.hpp>
#include <vector>

namespace trailscope::trailsim {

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
    int size = 0;            // power of two
    std::vector<float> rgb;  // 4 floats a texel: r, g, b, 0
  };
  void bilinear(const Level& lv, float x, float y, float out[4]) const;
  std::vector<Level> levels_;
  float texel_m_ = 0.01f;
  float inv_texel_m_ = 100.f;
};

namespace texture_detail {

// floor() without a libm call (SSE2 has no rounding instruction).
inline int fast_floor(float x) {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<float>(i));
}

// log2 for x >= 1, continuous and piecewise linear in the mantissa (exact at powers of two);
// the mip level only needs to be smooth, not exact.
inline float fast_log2(float x) {
  uint32_t bits;
  std::memcpy(&bits, &x, sizeof(bits));
  const int e = static_cast<int>((bits >> 23) & 255u) - 127;
  const float m = static_cast<float>(bits & 0x7FFFFFu) * (1.f / 8388608.f);  // mantissa - 1
  return static_cast<float>(e) + m;
}

}  // namespace texture_detail

inline void Texture::bilinear(const Level& lv, float x, float y, float out[4]) const {
  const int ix = texture_detail::fast_floor(x), iy = texture_detail::fast_floor(y);
  const float ax = x - static_cast<float>(ix), ay = y - static_cast<float>(iy);
  const int m = lv.size - 1;
  const int x0 = ix & m, y0 = iy & m;
  const int x1 = (x0 + 1) & m, y1 = (y0 + 1) & m;
  const float* p00 = &lv.rgb[(static_cast<size_t>(y0) * lv.size + x0) * 4];
  const float* p01 = &lv.rgb[(static_cast<size_t>(y0) * lv.size + x1) * 4];
  const float* p10 = &lv.rgb[(static_cast<size_t>(y1) * lv.size + x0) * 4];
  const float* p11 = &lv.rgb[(static_cast<size_t>(y1) * lv.size + x1) * 4];
  const float w00 = (1 - ax) * (1 - ay), w01 = ax * (1 - ay), w10 = (1 - ax) * ay, w11 = ax * ay;
  // Four lanes (RGB + padding) so that the compiler can use one SIMD register per texel.
  for (int c = 0; c < 4; ++c) out[c] = w00 * p00[c] + w01 * p01[c] + w10 * p10[c] + w11 * p11[c];
}

inline void Texture::sample(float s_m, float t_m, float footprint_m, float out[3]) const {
  const int top = static_cast<int>(levels_.size()) - 1;
  const float ratio = footprint_m * inv_texel_m_;
  const float lod = ratio > 1.f ? texture_detail::fast_log2(ratio) : 0.f;
  if (lod >= static_cast<float>(top)) {
    const float* p = levels_[top].rgb.data();
    out[0] = p[0], out[1] = p[1], out[2] = p[2];
    return;
  }
  const int l0 = static_cast<int>(lod);
  const float f = lod - static_cast<float>(l0);
  const float scale0 = inv_texel_m_ / static_cast<float>(1 << l0);
  alignas(16) float o0[4];
  bilinear(levels_[l0], s_m * scale0 - 0.5f, t_m * scale0 - 0.5f, o0);
  if (f > 0.02f) {
    alignas(16) float o1[4];
    const float scale1 = scale0 * 0.5f;
    bilinear(levels_[l0 + 1], s_m * scale1 - 0.5f, t_m * scale1 - 0.5f, o1);
    for (int c = 0; c < 4; ++c) o0[c] += f * (o1[c] - o0[c]);
  }
  out[0] = o0[0], out[1] = o0[1], out[2] = o0[2];
}

}  // namespace trailscope::trailsim
