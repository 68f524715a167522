// IoU, precision and recall of a predicted binary mask against a ground-truth mask (e.g. the
// obstacle mask of ground_ransac against ground-truth obstacles). Non-zero = positive.
// Undefined ratios are NaN (written as null): IoU when both masks are empty, precision when the
// prediction is empty, recall when the ground truth is empty.
#pragma once

#include <opencv2/core.hpp>

namespace trailscope::eval {

struct MaskScores {
  int true_positives = 0;   // predicted and true
  int false_positives = 0;  // predicted, not true
  int false_negatives = 0;  // true, not predicted
  int true_negatives = 0;
  double iou = 0.0;        // TP / (TP + FP + FN)
  double precision = 0.0;  // TP / (TP + FP)
  double recall = 0.0;     // TP / (TP + FN)
};

// Both masks CV_8UC1 of the same size (bring them there with ResizeMask), else
// std::invalid_argument.
MaskScores CompareMasks(const cv::Mat& predicted, const cv::Mat& ground_truth);

}  // namespace trailscope::eval
