// Per-pixel appearance channels of one frame at a small working size, with per-row prefix sums so
// that the mean and variance of any horizontal span cost a few subtractions. Framework-free.
//
// Channels (why each): CIE L*a*b* lightness and the two colour axes (a trail is told from its
// surroundings by colour or brightness on most trails), local texture (the standard deviation of
// grey in a small window at twice the working size: packed earth is smoother than leaf litter,
// grass or bushes) and chroma sqrt(a*^2 + b*^2) (bare ground is less saturated than vegetation).
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace trailscope::trail_wedge {

enum Channel { kLightness = 0, kColourA, kColourB, kTexture, kChroma, kNumChannels };

constexpr int kMaxAppearanceBins = 8;  // per channel
constexpr int kMaxHistogramBins = kMaxAppearanceBins * kMaxAppearanceBins * kMaxAppearanceBins;

struct FeatureOptions {
  int work_width = 160;  // every channel is computed at this size
  int work_height = 120;
  // Gaussian smoothing of every channel, working pixels (0 = none): removes JPEG and render
  // speckle that would otherwise inflate every span's variance alike.
  double smoothing_sigma = 1.0;
  // Texture: grey standard deviation in a texture_window x texture_window box, computed at
  // texture_scale x the working size and area-reduced to it.
  int texture_scale = 2;
  int texture_window = 3;
  // Median filter (odd side, at the mask's own size) on an obstacle mask before use: removes the
  // specks a semi-dense depth map leaves (the paper's detector uses 5x5 as well).
  int obstacle_median = 5;
  // Span statistics over non-obstacle pixels only: a wedge next to a bush is then compared with
  // the ground beside it, not with the bush.
  bool exclude_obstacles = true;
  // Appearance bins per channel of L*, a*, b* for the rarity histograms (wedge_score.h), with the
  // bin edges at this frame's quantiles of each channel, so that every bin holds about as many
  // pixels whatever the camera's exposure and white balance. 0: no histograms.
  int appearance_bins = 5;

  bool IsValid(std::string* why) const;
};

// Sums over a set of pixels: count of pixels used for the statistics, all pixels, obstacle
// pixels, and per channel the sum and the sum of squares.
struct SpanStats {
  double used = 0, pixels = 0, obstacles = 0;
  std::array<double, kNumChannels> sum{}, sum_sq{};
  void Add(const SpanStats& o);
  double Mean(int c) const { return used > 0 ? sum[c] / used : 0.0; }
  double Variance(int c) const;  // population variance, >= 0
};

class FeatureImage {
 public:
  // `bgr`: CV_8UC3, any size. `obstacles`: CV_8U, any size, nonzero = obstacle, or empty.
  // Throws std::invalid_argument on a wrong type or invalid options.
  void Compute(const cv::Mat& bgr, const cv::Mat& obstacles, const FeatureOptions& options);

  int width() const { return width_; }
  int height() const { return height_; }
  cv::Size image_size() const { return image_size_; }  // the input frame's size
  bool has_obstacles() const { return has_obstacles_; }
  const cv::Mat& channel(int c) const { return channels_[c]; }  // CV_32F, working size
  const cv::Mat& obstacles() const { return obstacles_; }       // CV_8U 0/1, working size

  // Adds the pixels u in [u0, u1) of row v (clipped to the image; an empty span adds nothing).
  void AddSpan(int v, int u0, int u1, SpanStats* stats) const;

  // Appearance histograms (0 bins when FeatureOptions::appearance_bins is 0), over every
  // kBinColumnStep-th column (a histogram needs fewer pixels than the moments do). AddBins adds
  // one count per counted used pixel u in [u0, u1) of row v to counts[bin] (counts has
  // histogram_bins() entries). RowBins: the counts of whole rows v0, v0 + step, v0 + 2 step, ... to
  // the bottom, histogram_bins() entries (null without histograms or for v0 below the image); a
  // table of such sums per step is built on the first call with that step (not safe to call
  // concurrently).
  static constexpr int kBinColumnStep = 2;
  int histogram_bins() const { return histogram_bins_; }
  void AddBins(int v, int u0, int u1, float* counts) const;
  const uint32_t* RowBins(int v0, int step) const;

 private:
  void ComputeBins(int per_channel, bool exclude);
  // Per row, per column boundary: used, obstacles, then sum and sum_sq of each channel.
  static constexpr int kStride = 2 + 2 * kNumChannels;
  int width_ = 0, height_ = 0;
  cv::Size image_size_;
  bool has_obstacles_ = false;
  std::array<cv::Mat, kNumChannels> channels_;
  cv::Mat obstacles_;
  std::vector<double> prefix_;
  int histogram_bins_ = 0;
  cv::Mat bin_;                       // CV_16U bin per pixel, kNoBin where not used
  cv::Mat level_;                     // scratch: one channel in 256 levels
  std::vector<uint16_t> row_counts_;  // height x histogram_bins_
  // Per step: rows_below[v * bins + b] = Σ row_counts_ over rows v, v + step, ... (lazy).
  mutable std::vector<std::vector<uint32_t>> rows_below_;
  cv::Mat texture_bgr_, small_, lab_, grey_, grey_f_, mean_, mean_sq_;  // scratch
};

}  // namespace trailscope::trail_wedge
