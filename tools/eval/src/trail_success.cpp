#include "trailscope/eval/trail_success.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "trailscope/eval/principal_axis.h"

namespace trailscope::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;

void CheckMask(const cv::Mat& mask, const char* what) {
  if (mask.empty() || mask.type() != CV_8UC1) {
    throw std::invalid_argument(std::string("trail success: ") + what +
                                " must be a non-empty CV_8UC1 mask");
  }
}

void CheckOptions(const TrailSuccessOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("TrailSuccessOptions: " + error);
}

// H's bounding box grown by `growth` (of width and height, about the box centre), clipped.
cv::Rect GrownBox(const cv::Rect& box, double growth, const cv::Size& image) {
  const double cx = box.x + 0.5 * box.width, cy = box.y + 0.5 * box.height;
  const double w = box.width * (1.0 + growth), h = box.height * (1.0 + growth);
  const int x0 = static_cast<int>(std::floor(cx - 0.5 * w));
  const int y0 = static_cast<int>(std::floor(cy - 0.5 * h));
  const int x1 = static_cast<int>(std::ceil(cx + 0.5 * w));
  const int y1 = static_cast<int>(std::ceil(cy + 0.5 * h));
  return cv::Rect(cv::Point(x0, y0), cv::Point(x1, y1)) & cv::Rect(cv::Point(0, 0), image);
}

}  // namespace

bool TrailSuccessOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!(min_inside_fraction > 0.0 && min_inside_fraction <= 1.0))
    return fail("min_inside_fraction must be in (0, 1]");
  if (!(dilation_fraction_of_width >= 0.0 && dilation_fraction_of_width < 1.0))
    return fail("dilation_fraction_of_width must be in [0, 1)");
  if (!(max_alignment_angle_deg >= 0.0 && max_alignment_angle_deg <= 90.0))
    return fail("max_alignment_angle_deg must be in [0, 90]");
  if (!(direction_box_growth >= 0.0 && std::isfinite(direction_box_growth)))
    return fail("direction_box_growth must be finite and >= 0");
  if (!(min_axis_ratio >= 1.0 && std::isfinite(min_axis_ratio)))
    return fail("min_axis_ratio must be finite and >= 1");
  return true;
}

int TrailDilationRadiusPx(int image_width, const TrailSuccessOptions& options) {
  if (image_width <= 0) throw std::invalid_argument("TrailDilationRadiusPx: width must be > 0");
  return static_cast<int>(std::lround(options.dilation_fraction_of_width * image_width));
}

cv::Mat DiscKernel(int radius_px) {
  if (radius_px < 0) throw std::invalid_argument("DiscKernel: radius must be >= 0");
  const int size = 2 * radius_px + 1;
  cv::Mat kernel(size, size, CV_8UC1, cv::Scalar(0));
  for (int dy = -radius_px; dy <= radius_px; ++dy) {
    for (int dx = -radius_px; dx <= radius_px; ++dx) {
      if (dx * dx + dy * dy <= radius_px * radius_px) {
        kernel.at<uchar>(dy + radius_px, dx + radius_px) = 1;
      }
    }
  }
  return kernel;
}

cv::Mat DilateTrailMask(const cv::Mat& gt_trail, const TrailSuccessOptions& options) {
  CheckMask(gt_trail, "ground-truth trail");
  CheckOptions(options);
  cv::Mat binary = gt_trail != 0;  // 255 / 0
  const int radius = TrailDilationRadiusPx(gt_trail.cols, options);
  // Nothing to grow: no dilation (negative frames are common in a run).
  if (radius == 0 || cv::countNonZero(binary) == 0) return binary;
  cv::Mat dilated;
  // Outside the image counts as "no trail": constant 0 border.
  cv::dilate(binary, dilated, DiscKernel(radius), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT,
             cv::Scalar(0));
  return dilated;
}

TrailFrameScore ScoreTrailFrame(const cv::Mat& hypothesis, const cv::Mat& gt_trail,
                                const TrailSuccessOptions& options) {
  const cv::Mat dilated = DilateTrailMask(gt_trail, options);
  return ScoreTrailFrameDilated(hypothesis, gt_trail, dilated, options);
}

TrailFrameScore ScoreTrailFrameDilated(const cv::Mat& hypothesis, const cv::Mat& gt_trail,
                                       const cv::Mat& gt_dilated,
                                       const TrailSuccessOptions& options) {
  CheckMask(hypothesis, "hypothesis");
  CheckMask(gt_trail, "ground-truth trail");
  CheckMask(gt_dilated, "dilated ground truth");
  CheckOptions(options);
  if (hypothesis.size() != gt_trail.size() || gt_dilated.size() != gt_trail.size()) {
    std::ostringstream os;
    os << "trail success: hypothesis " << hypothesis.size() << ", ground truth " << gt_trail.size()
       << " and dilated ground truth " << gt_dilated.size()
       << " must have the same size (resize with ResizeMask first)";
    throw std::invalid_argument(os.str());
  }

  TrailFrameScore score;
  score.hypothesis_pixels = cv::countNonZero(hypothesis);
  score.hypothesis_empty = score.hypothesis_pixels == 0;
  if (cv::countNonZero(gt_trail) == 0) {
    score.negative = true;
    score.false_positive = !score.hypothesis_empty;
    score.reason =
        score.false_positive ? "negative frame with a hypothesis" : "negative frame, no hypothesis";
    return score;
  }
  if (score.hypothesis_empty) {
    score.reason = "miss: empty hypothesis";
    return score;
  }

  cv::Mat inside;
  cv::bitwise_and(hypothesis != 0, gt_dilated != 0, inside);
  score.inside_pixels = cv::countNonZero(inside);
  score.inside_fraction =
      static_cast<double>(score.inside_pixels) / static_cast<double>(score.hypothesis_pixels);
  score.hit = score.inside_fraction >= options.min_inside_fraction;

  const PrincipalAxis h_axis = ComputePrincipalAxis(hypothesis != 0);
  score.axis_ratio = h_axis.axis_ratio;
  score.hypothesis_direction_rad = h_axis.direction_rad;
  score.elongated = h_axis.axis_ratio >= options.min_axis_ratio;

  std::ostringstream reason;
  reason << (score.hit ? "hit" : "miss") << ": " << score.inside_pixels << "/"
         << score.hypothesis_pixels << " px inside the dilated trail";
  if (!score.elongated) {
    reason << "; alignment not judged (axis ratio " << h_axis.axis_ratio << " < "
           << options.min_axis_ratio << ")";
  } else {
    const cv::Rect box =
        GrownBox(cv::boundingRect(hypothesis), options.direction_box_growth, gt_trail.size());
    const cv::Mat gt_roi = gt_trail(box) != 0;
    if (cv::countNonZero(gt_roi) == 0) {
      reason << "; not aligned (no trail pixel near the hypothesis)";
    } else {
      const PrincipalAxis gt_axis = ComputePrincipalAxis(gt_roi);
      score.trail_direction_rad = gt_axis.direction_rad;
      score.angle_error_rad = AxisAngleDifference(h_axis.direction_rad, gt_axis.direction_rad);
      score.aligned = score.angle_error_rad <= options.max_alignment_angle_deg * kPi / 180.0;
      reason << "; " << (score.aligned ? "aligned" : "not aligned") << " ("
             << score.angle_error_rad * 180.0 / kPi << " deg)";
    }
  }
  score.reason = reason.str();
  return score;
}

}  // namespace trailscope::eval
