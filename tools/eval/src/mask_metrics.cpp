#include "trailscope/eval/mask_metrics.h"

#include <opencv2/core.hpp>
#include <stdexcept>

#include "trailscope/eval/statistics.h"

namespace trailscope::eval {

MaskScores CompareMasks(const cv::Mat& predicted, const cv::Mat& ground_truth) {
  if (predicted.empty() || ground_truth.empty() || predicted.type() != CV_8UC1 ||
      ground_truth.type() != CV_8UC1) {
    throw std::invalid_argument("CompareMasks: masks must be non-empty CV_8UC1 images");
  }
  if (predicted.size() != ground_truth.size()) {
    throw std::invalid_argument("CompareMasks: masks differ in size (resize with ResizeMask)");
  }
  const cv::Mat p = predicted != 0, g = ground_truth != 0;
  MaskScores s;
  s.true_positives = cv::countNonZero(p & g);
  const int predicted_count = cv::countNonZero(p);
  const int truth_count = cv::countNonZero(g);
  s.false_positives = predicted_count - s.true_positives;
  s.false_negatives = truth_count - s.true_positives;
  s.true_negatives =
      static_cast<int>(p.total()) - s.true_positives - s.false_positives - s.false_negatives;
  s.iou = RatioOrNaN(s.true_positives, s.true_positives + s.false_positives + s.false_negatives);
  s.precision = RatioOrNaN(s.true_positives, predicted_count);
  s.recall = RatioOrNaN(s.true_positives, truth_count);
  return s;
}

}  // namespace trailscope::eval
