// The on-line learned trail appearance (top-down saliency) of the original detector
// (Santana et al. 2013; algorithms.md "Learned appearance").
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "trailscope/detector_swarm/conspicuity.h"

namespace trailscope::detector_swarm {

struct AppearanceOptions {
  // Frames 0 .. learning_frames-1 are the learning phase: agents see the bottom-up maps
  // (algorithms.md: 50).
  int learning_frames = 50;
  // The sample region is where the min-max stretched field exceeds this (algorithms.md: 240/255).
  double sample_field_threshold = 240.0 / 255.0;
  // Flood fill of the saliency map from the seed: ± this range in grey levels (algorithms.md: 20).
  int flood_range = 20;
  // true: the range is relative to the seed (cv::FLOODFILL_FIXED_RANGE, "from the seed ± 20");
  // false: relative to the neighbouring pixel (floating range).
  bool flood_fixed_range = true;
  // Flood-fill connectivity, 4 or 8 (algorithms.md: 8).
  int flood_connectivity = 8;
  // Bins per axis of the c1c2c3 histogram (algorithms.md: 16, i.e. 16^3 bins).
  int histogram_bins = 16;
  // Weight of a new L2-normalised sample histogram in the running one (algorithms.md: 0.1).
  double histogram_blend = 0.1;
  // Median filter on the back-projection P_trail (algorithms.md: 3x3).
  int backprojection_median_ksize = 3;
  // Feature-score smoothing s ← a·s + (1 − a)·s_new (algorithms.md: a = 0.98).
  double score_smoothing = 0.98;
  // Median filter on the top-down conspicuity maps (algorithms.md: 3x3).
  int topdown_median_ksize = 3;
  // Learn during the learning phase too (true, default), or only from its end on (false). The
  // authors' code runs its trail analyser and top-down scores only once the learning phase is over
  // (AntSystem::run calls TrailAnalyzer::run only when !learningMode). false measured worse on
  // trailsim — whatever the bottom-up field holds at frame 50 is then learnt wholesale — so the
  // default keeps learning from frame 0 (docs/notes/2026-12-14-detector-swarm-options.md).
  bool learn_in_learning_phase = true;
  // The first sample sets the model instead of being blended in (authors' code: the first
  // TrailAnalyzer histogram is taken as is, and the first top-down score update uses weight 0,
  // s ← s_new). false (default): blend it into the start (histogram 0, scores 1) like any other.
  bool first_sample_initialises = false;
  // Which saliency map the sample is flood-filled on: the previous frame's top-down saliency
  // stretch(½·TD_intensity + ½·TD_colour) once there is one (true; authors' code:
  // TrailAnalyzer::run gets Saliency::getTDSalMap() after the first post-learning frame), or always
  // the bottom-up mean of the two conspicuity maps (false, default). On the bottom-up map the ±20
  // fill leaks over the whole smooth grass/trail surround, so the model learns the surround with
  // the trail. true measured worse: the outcome is fixed by where the field is at the end of
  // the learning phase, so the default stays with algorithms.md's bottom-up map
  // (docs/notes/2026-12-14-detector-swarm-options.md).
  bool sample_on_topdown = false;
  // Minimum number of pixels inside and outside the sample mask for a score/histogram update.
  int min_sample_pixels = 1;

  bool IsValid(std::string* error) const;
};

// What one learning step did, and why.
struct AppearanceUpdate {
  bool sampled = false;    // a sample mask was found and the model was updated
  int sample_pixels = 0;   // pixels in the flood-filled sample mask
  cv::Point seed{-1, -1};  // flood-fill seed (map coordinates)
  std::string reason;      // why no sample was taken, empty when sampled
};

class AppearanceModel {
 public:
  // `normaliser` and `normaliser_exponent` are the N(·) of the conspicuity stage. Throws
  // std::invalid_argument on bad options.
  AppearanceModel(const AppearanceOptions& options, Normaliser normaliser,
                  double normaliser_exponent);

  // Learns from this frame: samples the trail where the (motion-compensated) previous field is high
  // and updates the colour histogram and the feature scores. `bgr_map`: CV_8UC3 at map size;
  // `field`: CV_32F at map size.
  AppearanceUpdate Learn(const cv::Mat& bgr_map, const ConspicuityMaps& maps, const cv::Mat& field);

  // The maps fed to the agents after the learning phase: stretch(mean(top-down map, P_trail)) for
  // intensity and colour (CV_8U). Without any learned histogram P_trail is left out; without any
  // informative feature score the bottom-up map stands in for the top-down one.
  void AgentMaps(const cv::Mat& bgr_map, const ConspicuityMaps& maps, cv::Mat* intensity,
                 cv::Mat* colour);

  // The back-projection of the running histogram onto `bgr_map` (CV_8U, stretched, median).
  void BackProject(const cv::Mat& bgr_map, cv::Mat* p_trail);

  // Top-down conspicuity of one modality (features [first, last)); false when no score differs
  // from 1 (no information yet).
  bool TopDown(const ConspicuityMaps& maps, int first, int last, cv::Mat* out) const;

  // The c1c2c3 histogram bin of every pixel (CV_32S), c_k = atan(channel / max(other two)).
  void BinIndices(const cv::Mat& bgr_map, cv::Mat* bins) const;

  const std::array<double, kNumFeatures>& scores() const { return scores_; }
  const std::vector<float>& histogram() const { return histogram_; }
  bool has_histogram() const { return has_histogram_; }

 private:
  AppearanceOptions options_;
  Normaliser normaliser_;
  double normaliser_exponent_;
  std::array<double, kNumFeatures> scores_;
  std::vector<float> histogram_;
  bool has_histogram_ = false;
  cv::Mat bins_;
  cv::Mat td_saliency_;  // CV_8U, the last top-down saliency (empty until AgentMaps made one)
  // bin_lut_[num·256 + den]: the histogram bin of atan(num / den) for 8-bit num, den.
  std::vector<uint8_t> bin_lut_;
};

}  // namespace trailscope::detector_swarm
