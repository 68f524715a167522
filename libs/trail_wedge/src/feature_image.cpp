#include "trailscope/trail_wedge/feature_image.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace trailscope::trail_wedge {
namespace {
constexpr uint16_t kNoBin = 0xFFFF;
}  // namespace

bool FeatureOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (work_width < 16 || work_height < 12)
    return fail("work_width x work_height must be at least 16x12");
  if (smoothing_sigma < 0) return fail("smoothing_sigma must be >= 0");
  if (texture_scale < 1 || texture_scale > 8) return fail("texture_scale must be in 1..8");
  if (texture_window < 2) return fail("texture_window must be >= 2");
  if (obstacle_median < 1 || obstacle_median % 2 == 0)
    return fail("obstacle_median must be odd and >= 1");
  if (appearance_bins < 0 || appearance_bins == 1 || appearance_bins > kMaxAppearanceBins)
    return fail("appearance_bins must be 0 or in 2..8");
  return true;
}

void SpanStats::Add(const SpanStats& o) {
  used += o.used, pixels += o.pixels, obstacles += o.obstacles;
  for (int c = 0; c < kNumChannels; ++c) sum[c] += o.sum[c], sum_sq[c] += o.sum_sq[c];
}

double SpanStats::Variance(int c) const {
  if (used <= 0) return 0.0;
  const double m = sum[c] / used;
  return std::max(0.0, sum_sq[c] / used - m * m);
}

void FeatureImage::Compute(const cv::Mat& bgr, const cv::Mat& obstacles,
                           const FeatureOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("trail_wedge features: " + why);
  if (bgr.empty() || bgr.type() != CV_8UC3)
    throw std::invalid_argument("trail_wedge features: the frame must be CV_8UC3 (BGR)");
  if (!obstacles.empty() && obstacles.type() != CV_8UC1)
    throw std::invalid_argument("trail_wedge features: the obstacle mask must be CV_8U");
  width_ = options.work_width, height_ = options.work_height, image_size_ = bgr.size();
  const cv::Size work(width_, height_);

  // The texture's size first, then the working size from it: both are integer reductions here
  // (640x480 -> 320x240 -> 160x120), which OpenCV's area resize does on its fast path, while a
  // 4x reduction straight from the frame takes it four times as long.
  const cv::Size texture_size(width_ * options.texture_scale, height_ * options.texture_scale);
  cv::resize(bgr, texture_bgr_, texture_size, 0, 0, cv::INTER_AREA);
  cv::resize(texture_bgr_, small_, work, 0, 0, cv::INTER_AREA);
  small_.convertTo(lab_, CV_32FC3, 1.0 / 255.0);
  cv::cvtColor(lab_, lab_, cv::COLOR_BGR2Lab);  // L 0..100, a and b about -100..100
  cv::Mat lab_planes[3];
  cv::split(lab_, lab_planes);
  channels_[kLightness] = lab_planes[0];
  channels_[kColourA] = lab_planes[1];
  channels_[kColourB] = lab_planes[2];
  cv::magnitude(lab_planes[1], lab_planes[2], channels_[kChroma]);

  cv::cvtColor(texture_bgr_, grey_, cv::COLOR_BGR2GRAY);
  grey_.convertTo(grey_f_, CV_32F);
  const cv::Size window(options.texture_window, options.texture_window);
  cv::boxFilter(grey_f_, mean_, CV_32F, window);
  cv::sqrBoxFilter(grey_f_, mean_sq_, CV_32F, window);
  cv::Mat variance = mean_sq_ - mean_.mul(mean_);
  cv::max(variance, 0.0, variance);
  cv::sqrt(variance, variance);
  cv::resize(variance, channels_[kTexture], work, 0, 0, cv::INTER_AREA);

  if (options.smoothing_sigma > 0)
    for (auto& ch : channels_)
      cv::GaussianBlur(ch, ch, cv::Size(), options.smoothing_sigma, options.smoothing_sigma,
                       cv::BORDER_REPLICATE);

  has_obstacles_ = !obstacles.empty() && cv::countNonZero(obstacles) > 0;
  obstacles_ = cv::Mat::zeros(work, CV_8U);
  if (has_obstacles_) {
    cv::Mat binary = obstacles > 0, filtered;
    if (options.obstacle_median > 1)
      cv::medianBlur(binary, filtered, options.obstacle_median);
    else
      filtered = binary;
    cv::resize(filtered, obstacles_, work, 0, 0, cv::INTER_NEAREST);
    obstacles_ = obstacles_ > 0;
    obstacles_ /= 255;
  }

  // Every entry is written below but the first column of each row, which is zeroed there.
  prefix_.resize(static_cast<size_t>(height_) * (width_ + 1) * kStride);
  const bool exclude = options.exclude_obstacles && has_obstacles_;
  for (int v = 0; v < height_; ++v) {
    double* row = &prefix_[static_cast<size_t>(v) * (width_ + 1) * kStride];
    std::fill_n(row, kStride, 0.0);
    const uint8_t* obstacle = obstacles_.ptr<uint8_t>(v);
    const float* ch[kNumChannels];
    for (int c = 0; c < kNumChannels; ++c) ch[c] = channels_[c].ptr<float>(v);
    for (int u = 0; u < width_; ++u) {
      const double* prev = row + u * kStride;
      double* next_row = row + (u + 1) * kStride;
      double* next = next_row;
      const bool use = !(exclude && obstacle[u]);
      next[0] = prev[0] + (use ? 1.0 : 0.0);
      next[1] = prev[1] + obstacle[u];
      for (int c = 0; c < kNumChannels; ++c) {
        const double x = use ? ch[c][u] : 0.0;
        next[2 + c] = prev[2 + c] + x;
        next[2 + kNumChannels + c] = prev[2 + kNumChannels + c] + x * x;
      }
    }
  }
  ComputeBins(options.appearance_bins, exclude);
}

void FeatureImage::ComputeBins(int per_channel, bool exclude) {
  histogram_bins_ = per_channel * per_channel * per_channel;
  if (per_channel == 0) return;
  bin_.create(height_, width_, CV_16U);
  bin_.setTo(0);
  const cv::Mat used = exclude ? (obstacles_ == 0) : cv::Mat();
  // Per channel, each of 256 levels between the used pixels' min and max goes to the bin that
  // holds its mid-quantile: bins of about equal counts, without a sort.
  for (int c = 0, stride = 1; c < 3; ++c, stride *= per_channel) {
    double lo = 0, hi = 0;
    cv::minMaxLoc(channels_[c], &lo, &hi, nullptr, nullptr, used);
    if (!(hi > lo)) continue;  // one value (or no used pixel): everything in bin 0
    channels_[c].convertTo(level_, CV_8U, 255.0 / (hi - lo), -lo * 255.0 / (hi - lo));
    std::array<int, 256> count{};
    for (int v = 0; v < height_; ++v) {
      const uint8_t* level = level_.ptr<uint8_t>(v);
      const uint8_t* obstacle = obstacles_.ptr<uint8_t>(v);
      if (exclude)
        for (int u = 0; u < width_; ++u) count[level[u]] += obstacle[u] == 0;
      else
        for (int u = 0; u < width_; ++u) ++count[level[u]];
    }
    double total = 0;
    for (int n : count) total += n;
    std::array<uint16_t, 256> to_bin{};
    double below = 0;
    for (int l = 0; l < 256; ++l) {
      const double mid = (below + 0.5 * count[l]) / total;
      to_bin[l] = static_cast<uint16_t>(
          std::min(per_channel - 1, static_cast<int>(mid * per_channel)) * stride);
      below += count[l];
    }
    for (int v = 0; v < height_; ++v) {
      const uint8_t* level = level_.ptr<uint8_t>(v);
      uint16_t* bin = bin_.ptr<uint16_t>(v);
      for (int u = 0; u < width_; ++u) bin[u] = static_cast<uint16_t>(bin[u] + to_bin[level[u]]);
    }
  }
  rows_below_.clear();
  row_counts_.assign(static_cast<size_t>(height_) * histogram_bins_, 0);
  for (int v = 0; v < height_; ++v) {
    uint16_t* bin = bin_.ptr<uint16_t>(v);
    const uint8_t* obstacle = obstacles_.ptr<uint8_t>(v);
    uint16_t* counts = &row_counts_[static_cast<size_t>(v) * histogram_bins_];
    for (int u = 0; u < width_; ++u) {
      if (exclude && obstacle[u])
        bin[u] = kNoBin;
      else if (u % kBinColumnStep == 0)
        ++counts[bin[u]];
    }
  }
}

void FeatureImage::AddBins(int v, int u0, int u1, float* counts) const {
  if (histogram_bins_ == 0 || v < 0 || v >= height_) return;
  u0 = std::max(u0, 0), u1 = std::min(u1, width_);
  u0 += (kBinColumnStep - u0 % kBinColumnStep) % kBinColumnStep;  // the counted columns
  const uint16_t* bin = bin_.ptr<uint16_t>(v);
  for (int u = u0; u < u1; u += kBinColumnStep)
    if (bin[u] != kNoBin) counts[bin[u]] += 1.0f;
}

const uint32_t* FeatureImage::RowBins(int v0, int step) const {
  if (histogram_bins_ == 0 || step < 1 || v0 >= height_) return nullptr;
  step = std::min(step, height_);                    // every step past the bottom sums one row
  if (v0 < 0) v0 += (-v0 + step - 1) / step * step;  // the first of v0 + k·step in the image
  if (v0 >= height_) return nullptr;
  if (rows_below_.size() <= static_cast<size_t>(step)) rows_below_.resize(step + 1);
  std::vector<uint32_t>& table = rows_below_[step];
  const size_t bins = histogram_bins_;
  if (table.empty()) {
    table.assign(height_ * bins, 0);
    for (int v = height_ - 1; v >= 0; --v)
      for (size_t b = 0; b < bins; ++b)
        table[v * bins + b] =
            row_counts_[v * bins + b] + (v + step < height_ ? table[(v + step) * bins + b] : 0);
  }
  return &table[v0 * bins];
}

void FeatureImage::AddSpan(int v, int u0, int u1, SpanStats* stats) const {
  if (v < 0 || v >= height_) return;
  u0 = std::max(u0, 0), u1 = std::min(u1, width_);
  if (u1 <= u0) return;
  const double* row = &prefix_[static_cast<size_t>(v) * (width_ + 1) * kStride];
  const double* a = row + u0 * kStride;
  const double* b = row + u1 * kStride;
  stats->pixels += u1 - u0;
  stats->used += b[0] - a[0];
  stats->obstacles += b[1] - a[1];
  for (int c = 0; c < kNumChannels; ++c) {
    stats->sum[c] += b[2 + c] - a[2 + c];
    stats->sum_sq[c] += b[2 + kNumChannels + c] - a[2 + kNumChannels + c];
  }
}

}  // namespace trailscope::trail_wedge
