#include "trailscope/trailsim/texture.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace trailscope::trailsim {

Texture::Texture(const cv::Mat& rgb, float texel_m)
    : texel_m_(texel_m), inv_texel_m_(1.f / texel_m) {
  if (rgb.type() != CV_32FC3 || rgb.rows != rgb.cols || rgb.rows < 1 ||
      (rgb.rows & (rgb.rows - 1)) != 0)
    throw std::invalid_argument("Texture: need a square power-of-two CV_32FC3 image");
  if (!(texel_m > 0)) throw std::invalid_argument("Texture: texel_m must be > 0");
  Level l0;
  l0.size = rgb.rows;
  l0.rgb.assign(static_cast<size_t>(l0.size) * l0.size * 4, 0.f);
  for (int y = 0; y < l0.size; ++y) {
    const float* row = rgb.ptr<float>(y);
    for (int x = 0; x < l0.size; ++x)
      for (int c = 0; c < 3; ++c)
        l0.rgb[(static_cast<size_t>(y) * l0.size + x) * 4 + c] = row[3 * x + c];
  }
  levels_.push_back(std::move(l0));
  // Box-filtered mip levels down to 1x1.
  while (levels_.back().size > 1) {
    const Level& a = levels_.back();
    Level b;
    b.size = a.size / 2;
    b.rgb.assign(static_cast<size_t>(b.size) * b.size * 4, 0.f);
    for (int y = 0; y < b.size; ++y)
      for (int x = 0; x < b.size; ++x)
        for (int c = 0; c < 3; ++c) {
          auto px = [&](int yy, int xx) {
            return a.rgb[(static_cast<size_t>(yy) * a.size + xx) * 4 + c];
          };
          b.rgb[(static_cast<size_t>(y) * b.size + x) * 4 + c] =
              0.25f * (px(2 * y, 2 * x) + px(2 * y, 2 * x + 1) + px(2 * y + 1, 2 * x) +
                       px(2 * y + 1, 2 * x + 1));
        }
    levels_.push_back(std::move(b));
  }
}

void Texture::mean(float out[3]) const {
  const float* p = levels_.back().rgb.data();
  out[0] = p[0], out[1] = p[1], out[2] = p[2];
}

}  // namespace trailscope::trailsim
