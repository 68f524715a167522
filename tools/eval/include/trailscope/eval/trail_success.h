// Trail success: the ONE rule of conventions.md ("Trail success"), scored per frame.
//
// Given the hypothesis region H (binary mask, non-zero inside, image size) and the ground-truth
// trail mask G (non-zero = trail, same size):
// - Negative example: G holds no trail pixel. Reported separately (negative = true); never a hit,
//   never aligned, and aggregation keeps it out of every hit rate. `false_positive` says whether a
//   hypothesis was produced anyway.
// - Hit: H non-empty and inside_fraction = |H ∩ D(G)| / |H| ≥ 0.7, where D(G) is G dilated by a
//   DISC of radius r = round(0.02 · image width) px (round half away from zero; 640 px → r = 13): a
//   pixel (u, v) is in D(G) when some trail pixel (u', v') has (u−u')² + (v−v')² ≤ r². Pixels
//   outside the image count as non-trail. r = 0 means no dilation.
// - Aligned (the paper's "runs along it"), judged only for elongated H (axis_ratio ≥ 1.5, see
//   principal_axis.h for the moment definition): the trail direction is the principal axis of the
//   UNDILATED ground-truth pixels inside H's bounding box grown by 50% (width and height × 1.5
//   about the box centre, i.e. 25% added on every side, clipped to the image). Aligned when the
//   angle between that axis and H's axis is ≤ 30°. An elongated H whose grown box holds no trail
//   pixel is judged and not aligned. Aligned is reported beside hits; it does not change the
//   pass/fail rule.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace trailscope::eval {

struct TrailSuccessOptions {
  // Minimum fraction of H's pixels inside the dilated ground truth for a hit (conventions.md: 70%).
  double min_inside_fraction = 0.7;
  // Dilation disc radius as a fraction of the image width, rounded to whole pixels
  // (conventions.md: 2% of the image width).
  double dilation_fraction_of_width = 0.02;
  // Maximum angle between H's principal axis and the trail direction for "aligned"
  // (conventions.md: 30°).
  double max_alignment_angle_deg = 30.0;
  // H's bounding box is grown by this fraction (of its width and height, about its centre) to find
  // the ground-truth pixels that give the trail direction (conventions.md: 50%).
  double direction_box_growth = 0.5;
  // Alignment is judged only when H's axis ratio (major/minor std) reaches this
  // (conventions.md: 1.5).
  double min_axis_ratio = 1.5;

  bool IsValid(std::string* error) const;
};

// The dilation radius in pixels for an image of the given width: round(fraction · width).
int TrailDilationRadiusPx(int image_width, const TrailSuccessOptions& options);

// The disc structuring element of radius r: (2r+1)² CV_8UC1, 1 where dx² + dy² ≤ r².
cv::Mat DiscKernel(int radius_px);

// G dilated by the disc of TrailDilationRadiusPx (255 inside, 0 outside).
cv::Mat DilateTrailMask(const cv::Mat& gt_trail, const TrailSuccessOptions& options);

struct TrailFrameScore {
  bool negative = false;                  // ground truth holds no trail: excluded from hit rates
  bool hypothesis_empty = true;           // H has no pixel
  bool false_positive = false;            // negative frame with a non-empty H
  bool hit = false;                       // the pass/fail rule
  int hypothesis_pixels = 0;              // |H|
  int inside_pixels = 0;                  // |H ∩ D(G)|
  double inside_fraction = 0.0;           // inside_pixels / hypothesis_pixels (0 when H is empty)
  double axis_ratio = 0.0;                // H's major/minor std (0 when H is empty)
  bool elongated = false;                 // axis_ratio ≥ min_axis_ratio: alignment judged
  bool aligned = false;                   // elongated and within the angle
  double hypothesis_direction_rad = 0.0;  // H's axis (conventions.md angle)
  double trail_direction_rad = 0.0;       // GT axis inside the grown box (when judged)
  double angle_error_rad = 0.0;           // between the two axes, [0, π/2] (when judged)
  std::string reason;  // why the frame is a hit / miss / not aligned, for reports
};

// Scores one frame. H and G must be CV_8UC1 of the same, non-empty size (else
// std::invalid_argument); any non-zero value means "inside". Throws for invalid options.
TrailFrameScore ScoreTrailFrame(const cv::Mat& hypothesis, const cv::Mat& gt_trail,
                                const TrailSuccessOptions& options = {});

// Same, with the ground truth already dilated by DilateTrailMask (to score many hypotheses, e.g.
// the detector and the baseline, against one frame without dilating twice).
TrailFrameScore ScoreTrailFrameDilated(const cv::Mat& hypothesis, const cv::Mat& gt_trail,
                                       const cv::Mat& gt_dilated,
                                       const TrailSuccessOptions& options = {});

}  // namespace trailscope::eval
