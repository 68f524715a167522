// How well the validator's `compromised` status flags wrong trail hypotheses.
//
// A frame is "wrong" when it is not a hit by the trail-success rule. Negative frames (no trail in
// the ground truth) have no hit/miss and are left out, as they are from hit rates. Then, with
// "compromised" as the prediction and "wrong" as the truth:
//   precision = |compromised ∧ wrong| / |compromised|, recall = |compromised ∧ wrong| / |wrong|
// (NaN when the denominator is 0).
#pragma once

#include <vector>

#include "trailscope/eval/trail_success.h"

namespace trailscope::eval {

struct ValidatorFrame {
  bool compromised = false;  // validation.status == "compromised"
  bool wrong = false;        // not a hit
};

struct ValidatorScores {
  int frames = 0;
  int compromised = 0;
  int wrong = 0;
  int compromised_and_wrong = 0;  // true positives
  double precision = 0.0;
  double recall = 0.0;
};

ValidatorScores ScoreValidator(const std::vector<ValidatorFrame>& frames);

// Builds the frames from trail scores and per-frame compromised flags (same length, else
// std::invalid_argument), skipping negative frames.
std::vector<ValidatorFrame> ValidatorFramesFromScores(const std::vector<TrailFrameScore>& scores,
                                                      const std::vector<bool>& compromised);

}  // namespace trailscope::eval
