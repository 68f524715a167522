#include "trailscope/detector_swarm/map_ops.h"

#include <cmath>
#include <stdexcept>

namespace trailscope::detector_swarm {

void StretchTo(const cv::Mat& src, float lo, float hi, cv::Mat* dst) {
  if (src.empty() || src.channels() != 1) {
    throw std::invalid_argument("StretchTo: need a non-empty single-channel map");
  }
  double mn = 0.0, mx = 0.0;
  cv::minMaxLoc(src, &mn, &mx);
  if (!(mx > mn)) {
    dst->create(src.size(), CV_32F);
    dst->setTo(cv::Scalar(lo));
    return;
  }
  const double scale = (hi - lo) / (mx - mn);
  src.convertTo(*dst, CV_32F, scale, lo - mn * scale);
}

void StretchTo8U(const cv::Mat& src, cv::Mat* dst) {
  if (src.empty() || src.channels() != 1) {
    throw std::invalid_argument("StretchTo8U: need a non-empty single-channel map");
  }
  double mn = 0.0, mx = 0.0;
  cv::minMaxLoc(src, &mn, &mx);
  if (!(mx > mn)) {
    dst->create(src.size(), CV_8U);
    dst->setTo(cv::Scalar(0));
    return;
  }
  const double scale = 255.0 / (mx - mn);
  src.convertTo(*dst, CV_8U, scale, -mn * scale);
}

double BottomWeightedMean(const cv::Mat& map32f) {
  CV_Assert(map32f.type() == CV_32F);
  const int h = map32f.rows;
  double sum = 0.0, wsum = 0.0;
  for (int r = 0; r < h; ++r) {
    const float* row = map32f.ptr<float>(r);
    double rs = 0.0;
    for (int c = 0; c < map32f.cols; ++c) rs += row[c];
    const double w = std::sqrt(static_cast<double>(r) / h);  // row 0 (top) has weight 0
    sum += w * rs;
    wsum += w * map32f.cols;
  }
  return wsum > 0.0 ? sum / wsum : 0.0;
}

double MeanOfOtherLocalMaxima(const cv::Mat& map32f, float min_value) {
  CV_Assert(map32f.type() == CV_32F);
  double gmax = 0.0;
  cv::minMaxLoc(map32f, nullptr, &gmax);
  double sum = 0.0;
  int count = 0;
  bool skipped_global = false;
  for (int r = 1; r + 1 < map32f.rows; ++r) {
    const float* up = map32f.ptr<float>(r - 1);
    const float* mid = map32f.ptr<float>(r);
    const float* dn = map32f.ptr<float>(r + 1);
    for (int c = 1; c + 1 < map32f.cols; ++c) {
      const float v = mid[c];
      if (v < min_value) continue;
      if (v > up[c - 1] && v > up[c] && v > up[c + 1] && v > mid[c - 1] && v > mid[c + 1] &&
          v > dn[c - 1] && v > dn[c] && v > dn[c + 1]) {
        if (!skipped_global && v == gmax) {
          skipped_global = true;  // the global maximum is not one of the "other" maxima
          continue;
        }
        sum += v;
        ++count;
      }
    }
  }
  return count > 0 ? sum / count : 0.0;
}

double NormaliserGain(const cv::Mat& stretched32f, Normaliser normaliser) {
  constexpr double kMax = 255.0;  // N(·) works on maps stretched to 0..255
  double mean = 0.0;
  if (normaliser == Normaliser::kTrailBiased) {
    mean = BottomWeightedMean(stretched32f);
  } else {
    mean = MeanOfOtherLocalMaxima(stretched32f, 0.0f);
  }
  const double f = (kMax - mean) / kMax;
  return f * f;
}

void NormaliseMap(const cv::Mat& src, Normaliser normaliser, cv::Mat* dst) {
  cv::Mat stretched;
  StretchTo(src, 0.0f, 255.0f, &stretched);
  const double gain = NormaliserGain(stretched, normaliser);
  stretched.convertTo(*dst, CV_32F, gain);
}

}  // namespace trailscope::detector_swarm
