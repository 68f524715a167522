#include "trailscope/eval/trail_success_evaluator.h"

#include <stdexcept>

namespace trailscope::eval {

bool TrailSuccessEvaluatorOptions::IsValid(std::string* error) const {
  if (!rule.IsValid(error) || !baseline.IsValid(error)) return false;
  if (!(gt_resize.threshold > 0.0 && gt_resize.threshold <= 1.0)) {
    if (error) *error = "gt_resize.threshold must be in (0, 1]";
    return false;
  }
  return true;
}

TrailSuccessEvaluator::TrailSuccessEvaluator(const TrailSuccessEvaluatorOptions& options)
    : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) {
    throw std::invalid_argument("TrailSuccessEvaluatorOptions: " + error);
  }
}

const cv::Mat& TrailSuccessEvaluator::Baseline(const cv::Size& size) {
  const auto key = std::make_pair(size.width, size.height);
  auto it = baseline_cache_.find(key);
  if (it == baseline_cache_.end()) {
    it = baseline_cache_.emplace(key, BaselineRegion(size, options_.baseline)).first;
  }
  return it->second;
}

const TrailFrameEvaluation& TrailSuccessEvaluator::Process(int64_t seq, bool keyframe,
                                                           const cv::Mat& hypothesis,
                                                           const cv::Mat& gt_trail) {
  if (gt_trail.empty() || gt_trail.type() != CV_8UC1) {
    throw std::invalid_argument("TrailSuccessEvaluator: ground truth must be a CV_8UC1 mask");
  }
  const cv::Size size = hypothesis.empty() ? gt_trail.size() : hypothesis.size();
  const cv::Mat gt = ResizeMask(gt_trail, size, options_.gt_resize);
  const cv::Mat h = hypothesis.empty() ? cv::Mat(size, CV_8UC1, cv::Scalar(0)) : hypothesis;
  const cv::Mat dilated = DilateTrailMask(gt, options_.rule);  // once, for both scores
  TrailFrameEvaluation e;
  e.seq = seq;
  e.keyframe = keyframe;
  e.hypothesis = ScoreTrailFrameDilated(h, gt, dilated, options_.rule);
  e.baseline = ScoreTrailFrameDilated(Baseline(size), gt, dilated, options_.rule);
  frames_.push_back(std::move(e));
  return frames_.back();
}

TrailSuccessSummary TrailSuccessEvaluator::Summarize(Source source, FrameSet set) const {
  std::vector<TrailFrameScore> scores;
  for (const TrailFrameEvaluation& f : frames_) {
    if (set == FrameSet::kKeyframes && !f.keyframe) continue;
    scores.push_back(source == Source::kHypothesis ? f.hypothesis : f.baseline);
  }
  return SummarizeTrailSuccess(scores);
}

}  // namespace trailscope::eval
