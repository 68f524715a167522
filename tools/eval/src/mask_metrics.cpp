#include "trailscope/eval/mask_metrics.h"

#include <limits>
#include <opencv2/core.hpp>
#include <stdexcept>

namespace trailscope::eval {
namespace {

double Ratio(int numerator, int denominator) {
  return denominator == 0 ? std::numeric_limits<double>::quiet_NaN()
                          : static_cast<double>(numerator) / denominator;
}

}  // namespace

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
  s.iou = Ratio(s.true_positives, s.true_positives + s.false_positives + s.false_negatives);
  s.precision = Ratio(s.true_positives, predicted_count);
  s.recall = Ratio(s.true_positives, truth_count);
  return s;
}

}  // namespace trailscope::eval
