// Trail success over a whole run: scores each frame's hypothesis AND the fixed baseline region
// against the ground truth by the one rule (trail_success.h), keeps the per-frame scores, and
// summarises them on every frame or on keyframes only (the paper's mode).
//
//   TrailSuccessEvaluator eval(options);
//   for each frame: eval.Process(seq, keyframe, ReadMask(TrailMaskPath(run, seq)), gt_mask);
//   TrailSuccessSummary all = eval.Summarize(Detector::kHypothesis, FrameSet::kAll);
//   TrailSuccessSummary kf  = eval.Summarize(Detector::kBaseline, FrameSet::kKeyframes);
//
// A ground-truth mask of another size than the hypothesis is first brought to the hypothesis size
// with ResizeMask (hypotheses are at the size of the frames the source emits).
#pragma once

#include <cstdint>
#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

#include "trailscope/eval/baseline_region.h"
#include "trailscope/eval/mask_resize.h"
#include "trailscope/eval/trail_success.h"
#include "trailscope/eval/trail_success_summary.h"

namespace trailscope::eval {

struct TrailSuccessEvaluatorOptions {
  TrailSuccessOptions rule;        // the conventions.md rule
  BaselineRegionOptions baseline;  // the fixed baseline ellipse
  MaskResizeOptions gt_resize;     // when the ground truth is not at the hypothesis size

  bool IsValid(std::string* error) const;
};

struct TrailFrameEvaluation {
  int64_t seq = 0;
  bool keyframe = false;
  TrailFrameScore hypothesis;  // the run's hypothesis region
  TrailFrameScore baseline;    // the fixed baseline region
};

class TrailSuccessEvaluator {
 public:
  enum class Source { kHypothesis, kBaseline };
  enum class FrameSet { kAll, kKeyframes };

  // Throws std::invalid_argument for invalid options.
  explicit TrailSuccessEvaluator(const TrailSuccessEvaluatorOptions& options = {});

  // Scores one frame. `hypothesis` and `gt_trail` are CV_8UC1 masks (non-zero inside); an empty
  // cv::Mat hypothesis means "no hypothesis" (scored as an empty H, a miss).
  const TrailFrameEvaluation& Process(int64_t seq, bool keyframe, const cv::Mat& hypothesis,
                                      const cv::Mat& gt_trail);

  TrailSuccessSummary Summarize(Source source, FrameSet frames) const;
  const std::vector<TrailFrameEvaluation>& frames() const { return frames_; }

 private:
  const cv::Mat& Baseline(const cv::Size& size);

  TrailSuccessEvaluatorOptions options_;
  std::vector<TrailFrameEvaluation> frames_;
  std::map<std::pair<int, int>, cv::Mat> baseline_cache_;  // per image size
};

}  // namespace trailscope::eval
