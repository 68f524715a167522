// Bottom-up conspicuity maps (Itti, Koch, Niebur 1998 style) as the original detector computes them
// (Santana et al. 2013; algorithms.md "Conspicuity").
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

#include "trailscope/detector_swarm/map_ops.h"

namespace trailscope::detector_swarm {

struct ConspicuityOptions {
  // Size the input frame is resized to before saliency (algorithms.md: 320x240).
  int work_width = 320;
  int work_height = 240;
  // Size of the conspicuity maps, and of every other map of the detector (algorithms.md: 80x60).
  int map_width = 80;
  int map_height = 60;
  // Number of Gaussian pyramid levels, level 0 = the 320x240 work image (algorithms.md: nine).
  int pyramid_levels = 9;
  // Centre-surround (c, s) level pairs (algorithms.md / Itti 1998).
  std::vector<std::pair<int, int>> centre_surround = {{2, 5}, {2, 6}, {3, 6},
                                                      {3, 7}, {4, 7}, {4, 8}};
  // Colour channels are computed only where I > intensity_gate·max(I), 0 elsewhere (Itti 1998).
  double intensity_gate = 0.1;
  // R, G, B, Y are multiplied by this and saturated to 0..255 (authors' code: 85 = 255/3).
  double colour_gain = 85.0;
  // Y = max(0, (r+g)/2 - b - k|r-g|): false → k = 1 (authors' code, default), true → k = 1/2
  // (Itti's paper).
  bool yellow_half_abs_rg = false;
  // N(·) used at every normalisation step: trail-biased (default) or Itti's.
  Normaliser normaliser = Normaliser::kTrailBiased;
  // Exponent p of N(·)'s gain ((255 - m)/255)^p, at every step (scales, features, conspicuity and
  // the top-down map). Departs from algorithms.md and both papers (p = 2):
  // with p = 2 the two polarities of a feature (on/off, RG/GR, BY/YB) get nearly equal weights, so
  // the intensity and colour conspicuity of a wide trail barely differ from the grass beside it
  // (trail/other 0.84-1.13), the field forms on the trail's edges and the learned appearance locks
  // onto grass. A larger p favours the sparser polarity, the trail's; 8 measured best on trailsim
  // (docs/notes/2026-12-14-detector-swarm-options.md).
  double normaliser_exponent = 8.0;
  // Median filter applied to the final 0..255 conspicuity maps (algorithms.md: 3x3).
  int median_ksize = 3;

  bool IsValid(std::string* error) const;
};

// The six feature maps, in this order, after the per-feature N(Σ N(scale maps)).
enum Feature { kIntensityOn = 0, kIntensityOff, kRedGreen, kGreenRed, kBlueYellow, kYellowBlue };
constexpr int kNumFeatures = 6;

struct ConspicuityMaps {
  cv::Mat intensity;                           // CV_8U map_height x map_width, 0..255
  cv::Mat colour;                              // CV_8U map_height x map_width, 0..255
  std::array<cv::Mat, kNumFeatures> features;  // CV_32F map size, N(·)-normalised feature maps
};

// Stateless; owns scratch buffers only (so one instance must not be used by two threads at once).
class Conspicuity {
 public:
  // Throws std::invalid_argument when options are not valid.
  explicit Conspicuity(const ConspicuityOptions& options);

  // `bgr`: CV_8UC3 image of any size (resized to work size with area interpolation when needed).
  void Compute(const cv::Mat& bgr, ConspicuityMaps* out);

  // The per-pixel channels at work size (CV_32F): intensity I, R−G and B−Y opponent inputs.
  // Exposed for tests.
  void ComputeChannels(const cv::Mat& bgr_work, cv::Mat* intensity, cv::Mat* rg, cv::Mat* by) const;

  const ConspicuityOptions& options() const { return options_; }

 private:
  // Σ over centre-surround pairs of N(rectified difference), for both signs, at map size.
  void CentreSurround(const std::vector<cv::Mat>& pyramid, cv::Mat* positive, cv::Mat* negative);

  ConspicuityOptions options_;
  cv::Mat work_, i0_, rg0_, by0_;
  std::vector<cv::Mat> pyr_i_, pyr_rg_, pyr_by_;
  cv::Mat surround_, pos_, neg_, pos_m_, neg_m_;
  std::array<cv::Mat, kNumFeatures> sums_;
};

}  // namespace trailscope::detector_swarm
