#include "trailscope/detector_swarm/conspicuity.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace trailscope::detector_swarm {

bool ConspicuityOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* msg) {
    if (error) *error = msg;
    return false;
  };
  if (work_width < 16 || work_height < 16) return fail("conspicuity: work size must be >= 16x16");
  if (map_width < 8 || map_height < 8) return fail("conspicuity: map size must be >= 8x8");
  if (pyramid_levels < 2 || pyramid_levels > 12) return fail("conspicuity: pyramid_levels 2..12");
  if (centre_surround.empty()) return fail("conspicuity: centre_surround is empty");
  for (const auto& [c, s] : centre_surround) {
    if (c < 0 || s <= c || s >= pyramid_levels)
      return fail("conspicuity: centre_surround pairs need 0 <= c < s < pyramid_levels");
  }
  int w = work_width, h = work_height;
  for (int l = 1; l < pyramid_levels; ++l) {
    w = (w + 1) / 2;
    h = (h + 1) / 2;
  }
  if (w < 1 || h < 1) return fail("conspicuity: work size too small for the pyramid");
  if (!(intensity_gate >= 0.0 && intensity_gate < 1.0))
    return fail("conspicuity: intensity_gate in [0, 1)");
  if (!(colour_gain > 0.0)) return fail("conspicuity: colour_gain must be > 0");
  if (median_ksize != 0 && median_ksize != 1 && median_ksize != 3 && median_ksize != 5)
    return fail("conspicuity: median_ksize must be 0/1 (off), 3 or 5");
  return true;
}

Conspicuity::Conspicuity(const ConspicuityOptions& options) : options_(options) {
  std::string err;
  if (!options_.IsValid(&err)) throw std::invalid_argument(err);
}

void Conspicuity::ComputeChannels(const cv::Mat& bgr, cv::Mat* intensity, cv::Mat* rg,
                                  cv::Mat* by) const {
  CV_Assert(bgr.type() == CV_8UC3);
  intensity->create(bgr.size(), CV_32F);
  rg->create(bgr.size(), CV_32F);
  by->create(bgr.size(), CV_32F);
  float imax = 0.0f;
  for (int r = 0; r < bgr.rows; ++r) {
    const uint8_t* p = bgr.ptr<uint8_t>(r);
    float* pi = intensity->ptr<float>(r);
    for (int c = 0; c < bgr.cols; ++c, p += 3) {
      pi[c] = (static_cast<float>(p[0]) + p[1] + p[2]) * (1.0f / 3.0f);
      imax = std::max(imax, pi[c]);
    }
  }
  const float gate = static_cast<float>(options_.intensity_gate) * imax;
  const float gain = static_cast<float>(options_.colour_gain);
  const float k = options_.yellow_half_abs_rg ? 0.5f : 1.0f;
  auto sat = [](float v) { return std::min(255.0f, std::max(0.0f, v)); };
  for (int r = 0; r < bgr.rows; ++r) {
    const uint8_t* p = bgr.ptr<uint8_t>(r);
    const float* pi = intensity->ptr<float>(r);
    float* prg = rg->ptr<float>(r);
    float* pby = by->ptr<float>(r);
    for (int c = 0; c < bgr.cols; ++c, p += 3) {
      const float i = pi[c];
      if (!(i > gate) || i <= 0.0f) {
        prg[c] = 0.0f;
        pby[c] = 0.0f;
        continue;
      }
      const float b = p[0], g = p[1], rr = p[2];
      const float s = gain / i;
      // algorithms.md: R, G, B, Y broadly tuned colour channels, /I, ×85, saturated.
      const float cr = sat(std::max(0.0f, rr - 0.5f * (g + b)) * s);
      const float cg = sat(std::max(0.0f, g - 0.5f * (rr + b)) * s);
      const float cb = sat(std::max(0.0f, b - 0.5f * (rr + g)) * s);
      const float cy = sat(std::max(0.0f, 0.5f * (rr + g) - b - k * std::fabs(rr - g)) * s);
      prg[c] = cr - cg;
      pby[c] = cb - cy;
    }
  }
}

void Conspicuity::CentreSurround(const std::vector<cv::Mat>& pyramid, cv::Mat* positive,
                                 cv::Mat* negative) {
  const cv::Size map_size(options_.map_width, options_.map_height);
  *positive = cv::Mat::zeros(map_size, CV_32F);
  *negative = cv::Mat::zeros(map_size, CV_32F);
  cv::Mat surround, diff, pos, neg, pos_m, neg_m, n;
  for (const auto& [c, s] : options_.centre_surround) {
    const cv::Mat& centre = pyramid[c];
    cv::resize(pyramid[s], surround, centre.size(), 0, 0, cv::INTER_LINEAR);
    cv::subtract(centre, surround, diff);
    // Half-wave rectification in both signs: on-off / off-on, RG / GR, BY / YB.
    cv::max(diff, 0.0, pos);
    cv::min(diff, 0.0, neg);
    neg = -neg;
    if (centre.size() != map_size) {
      cv::resize(pos, pos_m, map_size, 0, 0, cv::INTER_LINEAR);
      cv::resize(neg, neg_m, map_size, 0, 0, cv::INTER_LINEAR);
    } else {
      pos_m = pos;
      neg_m = neg;
    }
    NormaliseMap(pos_m, options_.normaliser, &n);
    *positive += n;
    NormaliseMap(neg_m, options_.normaliser, &n);
    *negative += n;
  }
}

void Conspicuity::Compute(const cv::Mat& bgr, ConspicuityMaps* out) {
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    throw std::invalid_argument("Conspicuity::Compute: need a non-empty CV_8UC3 image");
  }
  const cv::Size work_size(options_.work_width, options_.work_height);
  const cv::Mat* work = &bgr;
  if (bgr.size() != work_size) {
    cv::resize(bgr, work_, work_size, 0, 0, cv::INTER_AREA);
    work = &work_;
  }
  cv::Mat i0, rg0, by0;
  ComputeChannels(*work, &i0, &rg0, &by0);
  const int max_level = options_.pyramid_levels - 1;
  cv::buildPyramid(i0, pyr_i_, max_level);
  cv::buildPyramid(rg0, pyr_rg_, max_level);
  cv::buildPyramid(by0, pyr_by_, max_level);

  std::array<cv::Mat, kNumFeatures> sums;
  CentreSurround(pyr_i_, &sums[kIntensityOn], &sums[kIntensityOff]);
  CentreSurround(pyr_rg_, &sums[kRedGreen], &sums[kGreenRed]);
  CentreSurround(pyr_by_, &sums[kBlueYellow], &sums[kYellowBlue]);
  for (int f = 0; f < kNumFeatures; ++f) {
    NormaliseMap(sums[f], options_.normaliser, &out->features[f]);
  }
  // Intensity conspicuity = mean of on/off; colour = mean of the four opponent maps.
  cv::Mat intensity = 0.5f * (out->features[kIntensityOn] + out->features[kIntensityOff]);
  cv::Mat colour = 0.25f * (out->features[kRedGreen] + out->features[kGreenRed] +
                            out->features[kBlueYellow] + out->features[kYellowBlue]);
  auto finish = [this](const cv::Mat& m, cv::Mat* dst) {
    cv::Mat n;
    NormaliseMap(m, options_.normaliser, &n);
    cv::Mat u8;
    StretchTo8U(n, &u8);
    if (options_.median_ksize >= 3) {
      cv::medianBlur(u8, *dst, options_.median_ksize);
    } else {
      *dst = u8;
    }
  };
  finish(intensity, &out->intensity);
  finish(colour, &out->colour);
}

}  // namespace trailscope::detector_swarm
