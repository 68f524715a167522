// How trail-like a wedge is: the appearance contrast between its interior and a flank on each
// side, signed priors on what bare ground looks like beside vegetation, a penalty for obstacles
// seen in 3-D inside it, and similarity to the trail's remembered appearance.
//
// Contrast per side is the Bhattacharyya distance between the interior's and the flank's Gaussian
// per channel (Bhattacharyya 1943; for normals 4·D_B = Δμ²/(σ1²+σ2²) + 2 ln((σ1²+σ2²)/(2σ1σ2))),
// summed over the weighted channels: it grows with a mean difference relative to the spread and
// with a difference in spread (a smooth trail between textured verges), and needs no training.
#pragma once

#include <array>
#include <string>

#include "trailscope/trail_wedge/feature_image.h"
#include "trailscope/trail_wedge/wedge.h"

namespace trailscope::trail_wedge {

// The trail's remembered appearance: per channel mean and variance, blended frame to frame.
struct AppearanceMemory {
  bool valid = false;
  std::array<double, kNumChannels> mean{}, variance{};
  void Blend(const SpanStats& interior, double rate);  // the first call copies
};

constexpr int kMaxBands = 8;

enum class ContrastMeasure {
  kFisher,         // Δμ²/(σ1²+σ2²) per channel: homogeneous interiors win
  kBhattacharyya,  // 4·D_B: also rewards a difference in spread
};

struct ScoreOptions {
  // Each flank's width, as a fraction of the interior's width on the same row.
  double flank_width = 0.5;
  double min_flank_px = 2;  // ... but at least this many working pixels
  // Rows nearest the apex that are not scored (fraction of the wedge's height): there the spans
  // are a pixel or two wide and say nothing.
  double top_skip = 0.15;
  int row_step = 2;  // every row_step-th row is scored (speed)
  // The scored rows are split into this many bands from near to far; each band's interior is
  // compared with the flanks beside it and a side's score is the mean over the bands.
  int bands = 3;
  ContrastMeasure measure = ContrastMeasure::kBhattacharyya;
  // Channel weights of the contrast.
  double lightness_weight = 1.0;
  double colour_weight = 1.0;  // each of a* and b*
  double texture_weight = 1.0;
  // Signed priors (in units of the pooled standard deviation, clipped to ±2, times 0.5 times
  // the weight): the interior less saturated than the flank, the interior smoother than the flank.
  double saturation_weight = 1.0;
  double smoothness_weight = 1.0;
  // A side counts only when its in-image, non-obstacle flank has at least this fraction of the
  // interior's pixels; with both sides the score is the smaller side's, with one side it is
  // one_sided_weight times that side's (a trail at the image border shows one verge). One verge
  // is half the evidence: a strip of grass between a trail and the image border has the trail's
  // whole contrast on its one side.
  double min_flank_fraction = 0.05;
  double one_sided_weight = 0.5;
  // Weight of the verges' likeness: both sides of a trail are the same kind of vegetation, while a
  // strip of grass beside the trail has the trail on one side and something else on the other.
  // The contrast score is multiplied by 1 + weight · (mean over the bands of
  // exp(−D_B(left flank, right flank))), so like verges amplify a contrast but never make one; a
  // wedge with one side seen gets one_sided_verge_similarity in its place. 0 disables.
  double verge_similarity_weight = 0.3;
  double one_sided_verge_similarity = 0.5;
  // Rarity: a trail's look is rare in the scene around it, while a strip of grass between the
  // trail and a trunk looks like the grass everywhere else, however much it differs from its two
  // flanks (global contrast; Cheng et al., "Global contrast based salient region detection",
  // CVPR 2011, on colour histograms). rarity = 1 − Bhattacharyya coefficient of the interior's
  // appearance histogram (FeatureOptions::appearance_bins) and that of the rest of the same rows;
  // the contrast score (before the memory term is added) is multiplied by rarity^rarity_exponent.
  // A wedge whose histogram rows hold no used pixel gets rarity 0. 0 disables.
  double rarity_exponent = 1.0;
  int rarity_row_step = 4;  // the histograms from every this-th row (fewer than the moments need)
  // A wedge covering less than this fraction of the image is scaled down in proportion.
  double min_area = 0.04;
  // Obstacles seen in 3-D: score times (1 − excess)^obstacle_exponent, where excess is the
  // interior's obstacle fraction, minus the flanks' when relative_obstacles (a noisy mask that
  // marks ground everywhere alike then does not move the wedge; off by default: it also lets a
  // wedge over a trunk pass when bushes flank it). 0 disables.
  double obstacle_exponent = 3.0;
  bool relative_obstacles = false;
  // Weight of the similarity to the remembered appearance (exp(−D_B) with lightness counted at
  // half weight, since exposure drifts).
  double memory_weight = 0.3;

  bool IsValid(std::string* why) const;
};

struct WedgeScore {
  double total = 0;            // what the search maximises (>= 0)
  double left = 0, right = 0;  // per-side contrast plus priors (0 when the side is not seen)
  bool left_seen = false, right_seen = false;
  double area_fraction = 0;      // interior pixels / image pixels
  double obstacle_excess = 0;    // in [0, 1]
  double memory_similarity = 0;  // in [0, 1], 0 without memory
  double verge_similarity = 0;   // in [0, 1]
  double rarity = 0;             // in [0, 1], 0 when not computed
  SpanStats interior, left_flank, right_flank;
};

// Scores `wedge` on `features`; `memory` may be null or not valid (no memory term).
WedgeScore ScoreWedge(const FeatureImage& features, const Wedge& wedge, const ScoreOptions& options,
                      const AppearanceMemory* memory);

// The per-channel weighted 4·D_B between two sets of pixels (exposed for tests and diagnostics).
double Contrast(const SpanStats& a, const SpanStats& b, const ScoreOptions& options);

}  // namespace trailscope::trail_wedge
