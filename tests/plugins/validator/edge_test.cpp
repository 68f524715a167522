// The validator core at the edges of its declared ranges (issue 18 item 6): 1x1 and 16x16 fields,
// constant fields (zero, one value, the largest float), masks all obstacle or all free, ages at the
// ends of double's range, and the options at the ends of theirs. Each call gives a clean result:
// a status, a confidence in [0, 1], counts that add up, masks of the field's size.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "trailscope/validator/validator.h"

namespace trailscope::validator {
namespace {

void ExpectClean(const ValidationResult& r, cv::Size size, const std::string& what) {
  EXPECT_TRUE(std::isfinite(r.confidence) && r.confidence >= 0 && r.confidence <= 1)
      << what << ": confidence " << r.confidence;
  EXPECT_TRUE(std::isfinite(r.conflict_fraction) && r.conflict_fraction >= 0 &&
              r.conflict_fraction <= 1)
      << what;
  EXPECT_LE(r.conflict_pixels, r.trail_pixels) << what;
  EXPECT_LE(r.conflict_pixels, r.obstacle_pixels) << what;
  if (r.status != ValidationStatus::kNo3d) {
    EXPECT_EQ(r.trail.size(), size) << what;
    EXPECT_EQ(r.conflict.size(), size) << what;
    for (const cv::Rect& rect : r.conflict_rects)
      EXPECT_EQ(rect & cv::Rect(cv::Point(), size), rect) << what << ": a rectangle outside";
  }
  EXPECT_FALSE(r.reason.empty()) << what;
}

cv::Mat Ramp(cv::Size size) {
  cv::Mat f(size, CV_32F);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) f.at<float>(y, x) = static_cast<float>(x + y);
  return f;
}

TEST(ValidatorEdges, FieldsOfAnySizeAndValueGiveACleanResult) {
  const float big = std::numeric_limits<float>::max();
  for (cv::Size size : {cv::Size(1, 1), cv::Size(16, 16), cv::Size(80, 60), cv::Size(1, 500)}) {
    const cv::Mat fields[] = {cv::Mat::zeros(size, CV_32F), cv::Mat(size, CV_32F, cv::Scalar(3.f)),
                              cv::Mat(size, CV_32F, cv::Scalar(big)), Ramp(size),
                              Ramp(size) * 1e30};
    const cv::Mat masks[] = {cv::Mat::zeros(size, CV_8U), cv::Mat(size, CV_8U, cv::Scalar(255)),
                             cv::Mat(size, CV_8U, cv::Scalar(1))};
    for (int median : {1, 5, 31}) {
      ValidatorOptions o;
      o.median_kernel = median;
      const Validator v(o);
      for (size_t fi = 0; fi < std::size(fields); ++fi)
        for (size_t mi = 0; mi < std::size(masks); ++mi) {
          const std::string what = std::to_string(size.width) + "x" + std::to_string(size.height) +
                                   " field " + std::to_string(fi) + " mask " + std::to_string(mi) +
                                   " median " + std::to_string(median);
          ExpectClean(v.Validate(fields[fi], ObstacleMaskInput{masks[mi], 0.0, 0}), size, what);
        }
      ExpectClean(v.Validate(fields[0], std::nullopt), size, "no mask");
    }
  }
}

TEST(ValidatorEdges, AgesAndOptionsAtTheEndsOfTheirRangesGiveACleanResult) {
  const double inf = std::numeric_limits<double>::infinity();
  const cv::Size size(80, 60);
  const cv::Mat field = Ramp(size);
  cv::Mat mask = cv::Mat::zeros(size, CV_8U);
  mask(cv::Rect(40, 30, 40, 30)).setTo(1);
  for (double fraction : {0.0, 0.999999})
    for (double compromised : {1e-12, 0.999999})
      for (double max_age : {-1e300, 0.0, 1e300}) {
        ValidatorOptions o;
        o.trail_fraction_of_max = fraction, o.compromised_fraction = compromised;
        o.max_mask_age_ms = max_age;
        o.max_mask_age_frames = 1 << 30, o.min_component_pixels = 1 << 30;
        const Validator v(o);
        for (double age : {-1.0, 0.0, 1e300, inf})
          for (int frames : {-1, 0, 1 << 30}) {
            const std::string what = "fraction " + std::to_string(fraction) + " compromised " +
                                     std::to_string(compromised) + " max age " +
                                     std::to_string(max_age) + " age " + std::to_string(age);
            ExpectClean(v.Validate(field, ObstacleMaskInput{mask, age, frames}), size, what);
            const double c = v.Confidence(0.5, age, frames);
            EXPECT_TRUE(std::isfinite(c) && c >= 0 && c <= 1) << what << ": " << c;
          }
      }
}

TEST(ValidatorEdges, OptionsOutsideTheirRangesAreRefusedByName) {
  ValidatorOptions o;
  o.max_mask_age_ms = std::numeric_limits<double>::infinity();
  try {
    Validator v(o);
    ADD_FAILURE() << "an infinite max_mask_age_ms was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_mask_age_ms"), std::string::npos) << e.what();
  }
  o = ValidatorOptions();
  o.trail_fraction_of_max = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Validator{o}, std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::validator
