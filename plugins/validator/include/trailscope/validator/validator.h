// validator's algorithm core (paper §"Validating Path Presence"; algorithms.md "validator"): flags
// frames whose trail hypothesis overlaps the obstacles seen in 3-D. Framework-free: the node
// adapter feeds it the detector's neural field and the latest obstacle mask with its age.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "trailscope/types/validation_status.h"

namespace trailscope::validator {

// The verdict is a ValidationStatus (trailscope/types/): kOk, a fresh mask and a conflict fraction
// <= compromised_fraction; kCompromised, a fresh mask and a conflict fraction above it; kNo3d, no
// mask or a stale one, nothing to validate against.

struct ValidatorOptions {
  // ν: a pixel is trail when F > ν·max F (algorithms.md: ν = 0.5 of max).
  double trail_fraction_of_max = 0.5;
  // Median filter side applied to the binary trail and obstacle masks before they are compared
  // (algorithms.md: 5x5 on both; removes specks). 1 disables; odd.
  int median_kernel = 5;
  // Status `compromised` when conflict pixels / trail pixels exceeds this (algorithms.md: 0.2).
  double compromised_fraction = 0.2;
  // A mask older than this is stale (status no_3d). <= 0 disables the ms test. Matches the
  // graph's max_age_ms of 2000 used in architecture.md's example.
  double max_mask_age_ms = 2000.0;
  // A mask older than this many frames is stale. <= 0 disables the frame test.
  int max_mask_age_frames = 0;
  // Conflict components smaller than this many pixels get no rectangle (they still count in
  // the fraction).
  int min_component_pixels = 1;

  // Confidence (in [0, 1]) = C(c) · A(age):
  //   C(c)   = exp(−ln 2 · c / compromised_fraction): 1 without conflict, 0.5 exactly at the
  //            compromised threshold, strictly falling with the conflict fraction c;
  //   A(age) = (1 + cos(π · min(age / max_age, 1))) / 2: 1 for a brand-new mask, falling
  //            smoothly (zero slope at both ends) to 0 at the staleness limit, where the status
  //            turns no_3d, whose confidence is 0 — so confidence is continuous in the age.
  // With both limits (ms and frames) set, A is the smaller of the two; with neither, A = 1.

  bool IsValid(std::string* error) const;
};

struct ObstacleMaskInput {
  cv::Mat mask;         // CV_8U, field size; non-zero = obstacle (the detector's M)
  double age_ms = 0.0;  // age of the 3-D data the mask came from; < 0 = unknown
  int age_frames = 0;   // same in frames; < 0 = unknown
};

struct ValidationResult {
  ValidationStatus status = ValidationStatus::kNo3d;
  double confidence = 0.0;
  double conflict_fraction = 0.0;  // conflict pixels / trail pixels (0 when no trail pixel)
  int trail_pixels = 0, obstacle_pixels = 0, conflict_pixels = 0;
  std::vector<cv::Rect> conflict_rects;  // bounding rectangles of 8-connected conflict components
  cv::Mat trail, obstacles, conflict;    // CV_8U 0/255 masks after the median (empty if no_3d)
  std::string reason;
};

class Validator {
 public:
  explicit Validator(const ValidatorOptions& options);  // throws std::invalid_argument if invalid

  // `field`: the detector's neural field (CV_32F, e.g. 80x60). Throws std::invalid_argument on a
  // wrong type, or a mask whose size differs from the field's.
  ValidationResult Validate(const cv::Mat& field,
                            const std::optional<ObstacleMaskInput>& obstacles) const;

  // The trail pixels of `field` (CV_32F): F > ν·max F, 0/255 CV_8U, before the median; all 0 when
  // the field has no positive finite maximum.
  cv::Mat TrailRegion(const cv::Mat& field) const;

  // The confidence formula alone (see ValidatorOptions).
  double Confidence(double conflict_fraction, double age_ms, int age_frames) const;

  // The fraction of `region`'s pixels (CV_8U of the field's size, nonzero = inside) that lie on
  // `result`'s obstacles (after the median): 0 for an empty region or a result without
  // obstacles. With a second estimate of the trail's region, the part of a hypothesis's conflict
  // that the trail itself shows too is obstacle-mask noise on the ground, not a hypothesis on an
  // obstacle. Throws std::invalid_argument on a region of another type or size.
  static double ObstacleFraction(const ValidationResult& result, const cv::Mat& region);

  const ValidatorOptions& options() const { return options_; }

 private:
  ValidatorOptions options_;
};

}  // namespace trailscope::validator
