#include "trailscope/eval/trail_success_evaluator.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace trailscope::eval {
namespace {

using Source = TrailSuccessEvaluator::Source;
using FrameSet = TrailSuccessEvaluator::FrameSet;

// 160×120 frames; the baseline ellipse spans columns 60..99 and rows 80..119.
cv::Mat Trail(int first_col, int last_col) {
  cv::Mat gt(120, 160, CV_8UC1, cv::Scalar(0));
  gt.colRange(first_col, last_col + 1).setTo(255);
  return gt;
}

cv::Mat Box(int x, int y, int w, int h) {
  cv::Mat m(120, 160, CV_8UC1, cv::Scalar(0));
  m(cv::Rect(x, y, w, h)).setTo(255);
  return m;
}

TEST(TrailSuccessEvaluatorTest, ScoresHypothesisAndBaselinePerFrameAndMode) {
  TrailSuccessEvaluator eval;
  // Frame 0 (keyframe): trail straight ahead; hypothesis on it. Both hit.
  eval.Process(0, true, Box(70, 40, 20, 60), Trail(55, 105));
  // Frame 1: trail on the left; hypothesis on it, the baseline misses.
  eval.Process(1, false, Box(10, 40, 20, 60), Trail(0, 40));
  // Frame 2 (keyframe): trail on the left, no hypothesis (empty Mat): both miss.
  eval.Process(2, true, cv::Mat(), Trail(0, 40));
  // Frame 3: negative example.
  eval.Process(3, false, Box(10, 40, 20, 60), cv::Mat(120, 160, CV_8UC1, cv::Scalar(0)));

  ASSERT_EQ(eval.frames().size(), 4u);
  EXPECT_TRUE(eval.frames()[0].baseline.hit);
  EXPECT_FALSE(eval.frames()[1].baseline.hit);
  EXPECT_TRUE(eval.frames()[2].hypothesis.hypothesis_empty);

  const TrailSuccessSummary all = eval.Summarize(Source::kHypothesis, FrameSet::kAll);
  EXPECT_EQ(all.positive_frames, 3);
  EXPECT_EQ(all.hits, 2);
  EXPECT_EQ(all.negative_frames, 1);
  EXPECT_EQ(all.false_positives, 1);
  EXPECT_DOUBLE_EQ(all.hit_rate, 2.0 / 3.0);
  const TrailSuccessSummary kf = eval.Summarize(Source::kHypothesis, FrameSet::kKeyframes);
  EXPECT_EQ(kf.positive_frames, 2);
  EXPECT_DOUBLE_EQ(kf.hit_rate, 0.5);
  const TrailSuccessSummary base = eval.Summarize(Source::kBaseline, FrameSet::kAll);
  EXPECT_EQ(base.hits, 1);
  EXPECT_EQ(base.false_positives, 1);  // the baseline always "sees" a trail
}

TEST(TrailSuccessEvaluatorTest, GroundTruthIsResizedToTheHypothesis) {
  TrailSuccessEvaluator eval;
  cv::Mat gt_big(240, 320, CV_8UC1, cv::Scalar(0));
  gt_big.colRange(110, 210).setTo(255);  // columns 55..104 at 160×120
  const TrailFrameEvaluation& e = eval.Process(0, false, Box(70, 40, 20, 60), gt_big);
  EXPECT_TRUE(e.hypothesis.hit);
  EXPECT_THROW(eval.Process(1, false, Box(0, 0, 1, 1), cv::Mat()), std::invalid_argument);
  TrailSuccessEvaluatorOptions bad;
  bad.rule.min_inside_fraction = 0;
  EXPECT_THROW(TrailSuccessEvaluator{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::eval
