// Aggregation of per-frame trail-success scores into counts and rates.
//
// Rates exclude negative frames (conventions.md: negatives are reported separately, never in hit
// rates). A rate with an empty denominator is NaN (written as null), not 0.
#pragma once

#include <vector>

#include "trailscope/eval/trail_success.h"

namespace trailscope::eval {

struct TrailSuccessSummary {
  int frames = 0;                    // all scored frames
  int positive_frames = 0;           // frames whose ground truth holds a trail
  int hits = 0;                      // positive frames that pass the rule
  int empty_hypotheses = 0;          // positive frames with an empty H (misses)
  int alignment_judged = 0;          // positive frames with an elongated H
  int aligned = 0;                   // of those, aligned with the trail
  int hits_aligned = 0;              // hits that are also aligned
  int negative_frames = 0;           // frames without a trail (reported separately)
  int false_positives = 0;           // negative frames with a non-empty H
  double hit_rate = 0.0;             // hits / positive_frames
  double aligned_rate = 0.0;         // aligned / alignment_judged
  double false_positive_rate = 0.0;  // false_positives / negative_frames
};

TrailSuccessSummary SummarizeTrailSuccess(const std::vector<TrailFrameScore>& scores);

}  // namespace trailscope::eval
