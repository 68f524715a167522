#include "trailscope/validator/validator.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

namespace trailscope::validator {
namespace {

// Smooth fall-off from 1 (x = 0) to 0 (x >= 1) with zero slope at both ends.
double RaisedCosine(double x) { return 0.5 * (1.0 + std::cos(M_PI * std::clamp(x, 0.0, 1.0))); }

}  // namespace

bool ValidatorOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* msg) {
    if (error) *error = msg;
    return false;
  };
  if (!(trail_fraction_of_max >= 0.0 && trail_fraction_of_max < 1.0))
    return fail("trail_fraction_of_max must be in [0, 1)");
  if (median_kernel < 1 || median_kernel % 2 == 0) return fail("median_kernel must be odd >= 1");
  if (!(compromised_fraction > 0.0 && compromised_fraction < 1.0))
    return fail("compromised_fraction must be in (0, 1)");
  if (!std::isfinite(max_mask_age_ms)) return fail("max_mask_age_ms must be finite");
  if (min_component_pixels < 1) return fail("min_component_pixels must be >= 1");
  return true;
}

Validator::Validator(const ValidatorOptions& options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("ValidatorOptions: " + error);
}

double Validator::Confidence(double conflict_fraction, double age_ms, int age_frames) const {
  const double c = std::clamp(conflict_fraction, 0.0, 1.0);
  const double conflict_term = std::exp(-std::log(2.0) * c / options_.compromised_fraction);
  double age_term = 1.0;
  if (options_.max_mask_age_ms > 0.0 && age_ms >= 0.0)
    age_term = std::min(age_term, RaisedCosine(age_ms / options_.max_mask_age_ms));
  if (options_.max_mask_age_frames > 0 && age_frames >= 0)
    age_term = std::min(
        age_term, RaisedCosine(static_cast<double>(age_frames) / options_.max_mask_age_frames));
  return conflict_term * age_term;
}

cv::Mat Validator::TrailRegion(const cv::Mat& field) const {
  double max_f = 0.0;
  cv::minMaxLoc(field, nullptr, &max_f);
  if (std::isfinite(max_f) && max_f > 0.0)
    return field > options_.trail_fraction_of_max * max_f;  // NaN compares false
  return cv::Mat::zeros(field.size(), CV_8U);               // no activity: no trail region
}

ValidationResult Validator::Validate(const cv::Mat& field,
                                     const std::optional<ObstacleMaskInput>& obstacles) const {
  if (field.empty() || field.type() != CV_32FC1)
    throw std::invalid_argument("Validator: field must be a non-empty CV_32FC1 image");
  ValidationResult r;
  if (!obstacles || obstacles->mask.empty()) {
    r.reason = "no_3d: no obstacle mask";
    return r;
  }
  const ObstacleMaskInput& in = *obstacles;
  if (in.mask.type() != CV_8UC1 || in.mask.size() != field.size())
    throw std::invalid_argument("Validator: obstacle mask must be CV_8UC1 of the field's size");
  const bool stale_ms =
      options_.max_mask_age_ms > 0.0 && in.age_ms >= 0.0 && in.age_ms > options_.max_mask_age_ms;
  const bool stale_frames = options_.max_mask_age_frames > 0 && in.age_frames >= 0 &&
                            in.age_frames > options_.max_mask_age_frames;
  if (stale_ms || stale_frames) {
    std::ostringstream os;
    os << "no_3d: stale obstacle mask (" << in.age_ms << " ms, " << in.age_frames << " frames)";
    r.reason = os.str();
    return r;
  }

  r.trail = TrailRegion(field);
  r.obstacles = in.mask != 0;
  if (options_.median_kernel > 1) {
    cv::medianBlur(r.trail, r.trail, options_.median_kernel);
    cv::medianBlur(r.obstacles, r.obstacles, options_.median_kernel);
  }
  cv::bitwise_and(r.trail, r.obstacles, r.conflict);
  r.trail_pixels = cv::countNonZero(r.trail);
  r.obstacle_pixels = cv::countNonZero(r.obstacles);
  r.conflict_pixels = cv::countNonZero(r.conflict);
  r.conflict_fraction =
      r.trail_pixels > 0 ? static_cast<double>(r.conflict_pixels) / r.trail_pixels : 0.0;

  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(r.conflict, labels, stats, centroids, 8, CV_32S);
  for (int i = 1; i < n; ++i) {
    if (stats.at<int>(i, cv::CC_STAT_AREA) < options_.min_component_pixels) continue;
    r.conflict_rects.emplace_back(
        stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
        stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
  }
  r.status = r.conflict_fraction > options_.compromised_fraction ? ValidationStatus::kCompromised
                                                                 : ValidationStatus::kOk;
  r.confidence = Confidence(r.conflict_fraction, in.age_ms, in.age_frames);
  std::ostringstream os;
  os << ToString(r.status) << ": " << r.conflict_pixels << " of " << r.trail_pixels
     << " trail pixels on obstacles (fraction " << r.conflict_fraction << ", limit "
     << options_.compromised_fraction << ")";
  if (r.trail_pixels == 0) os << "; empty trail region";
  r.reason = os.str();
  return r;
}

double Validator::ObstacleFraction(const ValidationResult& result, const cv::Mat& region) {
  if (result.obstacles.empty() || region.empty()) return 0.0;
  if (region.type() != CV_8UC1 || region.size() != result.obstacles.size())
    throw std::invalid_argument("Validator: a region must be CV_8UC1 of the field's size");
  const int inside = cv::countNonZero(region);
  if (inside == 0) return 0.0;
  return cv::countNonZero(region & result.obstacles) / static_cast<double>(inside);
}

}  // namespace trailscope::validator
