#include "trailscope/sim/texture.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace trailscope::sim {

namespace {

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

}  // namespace

Texture::Texture(const cv::Mat& rgb, float texel_m) : texel_m_(texel_m), inv_texel_m_(1.f / texel_m) {
  if (rgb.type() != CV_32FC3 || rgb.rows != rgb.cols || rgb.rows < 1 ||
      (rgb.rows & (rgb.rows - 1)) != 0)
    throw std::invalid_argument("Texture: need a square power-of-two CV_32FC3 image");
  if (!(texel_m > 0)) throw std::invalid_argument("Texture: texel_m must be > 0");
  Level l0;
  l0.size = rgb.rows;
  l0.rgb.resize(static_cast<size_t>(l0.size) * l0.size * 3);
  for (int y = 0; y < l0.size; ++y) {
    const float* row = rgb.ptr<float>(y);
    std::copy(row, row + 3 * l0.size, l0.rgb.begin() + static_cast<size_t>(y) * l0.size * 3);
  }
  levels_.push_back(std::move(l0));
  // Box-filtered mip levels down to 1x1.
  while (levels_.back().size > 1) {
    const Level& a = levels_.back();
    Level b;
    b.size = a.size / 2;
    b.rgb.resize(static_cast<size_t>(b.size) * b.size * 3);
    for (int y = 0; y < b.size; ++y)
      for (int x = 0; x < b.size; ++x)
        for (int c = 0; c < 3; ++c) {
          auto px = [&](int yy, int xx) { return a.rgb[(static_cast<size_t>(yy) * a.size + xx) * 3 + c]; };
          b.rgb[(static_cast<size_t>(y) * b.size + x) * 3 + c] =
              0.25f * (px(2 * y, 2 * x) + px(2 * y, 2 * x + 1) + px(2 * y + 1, 2 * x) +
                       px(2 * y + 1, 2 * x + 1));
        }
    levels_.push_back(std::move(b));
  }
}

void Texture::bilinear(const Level& lv, float x, float y, float out[3]) const {
  const int ix = fast_floor(x), iy = fast_floor(y);
  const float ax = x - static_cast<float>(ix), ay = y - static_cast<float>(iy);
  const int m = lv.size - 1;
  const int x0 = ix & m, y0 = iy & m;
  const int x1 = (x0 + 1) & m, y1 = (y0 + 1) & m;
  const float* p00 = &lv.rgb[(static_cast<size_t>(y0) * lv.size + x0) * 3];
  const float* p01 = &lv.rgb[(static_cast<size_t>(y0) * lv.size + x1) * 3];
  const float* p10 = &lv.rgb[(static_cast<size_t>(y1) * lv.size + x0) * 3];
  const float* p11 = &lv.rgb[(static_cast<size_t>(y1) * lv.size + x1) * 3];
  const float w00 = (1 - ax) * (1 - ay), w01 = ax * (1 - ay), w10 = (1 - ax) * ay, w11 = ax * ay;
  for (int c = 0; c < 3; ++c) out[c] = w00 * p00[c] + w01 * p01[c] + w10 * p10[c] + w11 * p11[c];
}

void Texture::sample(float s_m, float t_m, float footprint_m, float out[3]) const {
  const int top = static_cast<int>(levels_.size()) - 1;
  const float ratio = footprint_m * inv_texel_m_;
  float lod = ratio > 1.f ? fast_log2(ratio) : 0.f;
  if (lod >= static_cast<float>(top)) {
    const float* p = levels_[top].rgb.data();
    out[0] = p[0], out[1] = p[1], out[2] = p[2];
    return;
  }
  const int l0 = static_cast<int>(lod);
  const float f = lod - static_cast<float>(l0);
  const float scale0 = inv_texel_m_ / static_cast<float>(1 << l0);
  bilinear(levels_[l0], s_m * scale0 - 0.5f, t_m * scale0 - 0.5f, out);
  if (f > 0.02f) {
    float o1[3];
    const float scale1 = scale0 * 0.5f;
    bilinear(levels_[l0 + 1], s_m * scale1 - 0.5f, t_m * scale1 - 0.5f, o1);
    for (int c = 0; c < 3; ++c) out[c] += f * (o1[c] - out[c]);
  }
}

void Texture::mean(float out[3]) const {
  const float* p = levels_.back().rgb.data();
  out[0] = p[0], out[1] = p[1], out[2] = p[2];
}

}  // namespace trailscope::sim
