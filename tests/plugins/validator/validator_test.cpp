#include "trailscope/validator/validator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "../detector_swarm/test_scenes.h"
#include "trailscope/validator/appearance_check.h"

namespace trailscope::validator {
namespace {

// 80x60 field: background 0.1, a trail rectangle of activity 1.0.
cv::Mat Field(const cv::Rect& trail) {
  cv::Mat f(60, 80, CV_32F, cv::Scalar(0.1f));
  f(trail).setTo(1.0f);
  return f;
}

ObstacleMaskInput Mask(const std::vector<cv::Rect>& rects, double age_ms = 0.0,
                       int age_frames = 0) {
  ObstacleMaskInput in;
  in.mask = cv::Mat::zeros(60, 80, CV_8U);
  for (const cv::Rect& r : rects) in.mask(r).setTo(1);
  in.age_ms = age_ms;
  in.age_frames = age_frames;
  return in;
}

ValidatorOptions NoMedian() {
  ValidatorOptions o;
  o.median_kernel = 1;
  return o;
}

// The trail region the obstacle test and the node's appearance check both use.
TEST(ValidatorTest, TrailRegionIsAboveNuOfTheMaximum) {
  const Validator v(ValidatorOptions{});  // nu 0.5
  cv::Mat field = cv::Mat::zeros(6, 8, CV_32F);
  field.at<float>(1, 1) = 1.0f, field.at<float>(1, 2) = 0.6f, field.at<float>(1, 3) = 0.5f;
  const cv::Mat r = v.TrailRegion(field);
  ASSERT_EQ(r.type(), CV_8UC1);
  EXPECT_EQ(cv::countNonZero(r), 2);  // 1.0 and 0.6; 0.5 is not above 0.5
  EXPECT_EQ(r.at<uint8_t>(1, 2), 255);
  EXPECT_EQ(cv::countNonZero(v.TrailRegion(cv::Mat::zeros(6, 8, CV_32F))), 0);
  field.setTo(0);
  field.at<float>(0, 0) = std::numeric_limits<float>::infinity();
  EXPECT_EQ(cv::countNonZero(v.TrailRegion(field)), 0);  // no finite maximum: no region
}

TEST(ValidatorTest, NoMaskIsNo3d) {
  const Validator v(ValidatorOptions{});
  const ValidationResult r = v.Validate(Field({30, 20, 20, 40}), std::nullopt);
  EXPECT_EQ(r.status, ValidationStatus::kNo3d);
  EXPECT_EQ(r.confidence, 0.0);
  EXPECT_STREQ(ToString(r.status), "no_3d");
}

TEST(ValidatorTest, StaleMaskIsNo3d) {
  ValidatorOptions o;
  o.max_mask_age_frames = 30;
  const Validator v(o);
  EXPECT_EQ(v.Validate(Field({30, 20, 20, 40}), Mask({{0, 0, 5, 5}}, 2500.0)).status,
            ValidationStatus::kNo3d);
  EXPECT_EQ(v.Validate(Field({30, 20, 20, 40}), Mask({{0, 0, 5, 5}}, 100.0, 31)).status,
            ValidationStatus::kNo3d);
  EXPECT_EQ(v.Validate(Field({30, 20, 20, 40}), Mask({{0, 0, 5, 5}}, 2000.0, 30)).status,
            ValidationStatus::kOk);
}

TEST(ValidatorTest, SmallOverlapIsOkWithExactRectangle) {
  const Validator v(NoMedian());
  // Trail 20x40 = 800 px; obstacle overlaps it on cols 45..49, rows 30..45: 5x16 = 80 px.
  const ValidationResult r = v.Validate(Field({30, 20, 20, 40}), Mask({{45, 30, 16, 16}}));
  EXPECT_EQ(r.status, ValidationStatus::kOk);
  EXPECT_EQ(r.trail_pixels, 800);
  EXPECT_EQ(r.obstacle_pixels, 256);
  EXPECT_EQ(r.conflict_pixels, 80);
  EXPECT_DOUBLE_EQ(r.conflict_fraction, 0.1);
  ASSERT_EQ(r.conflict_rects.size(), 1u);
  EXPECT_EQ(r.conflict_rects[0], cv::Rect(45, 30, 5, 16));
  EXPECT_NEAR(r.confidence, std::pow(0.5, 0.1 / 0.2), 1e-12);
}

TEST(ValidatorTest, LargeOverlapIsCompromisedWithOneRectanglePerComponent) {
  const Validator v(NoMedian());
  // Two obstacles inside the trail: 10x10 + 8x12 = 196 px of 800 → 0.245 > 0.2.
  const ValidationResult r =
      v.Validate(Field({30, 20, 20, 40}), Mask({{32, 22, 10, 10}, {40, 40, 8, 12}, {0, 0, 6, 6}}));
  EXPECT_EQ(r.status, ValidationStatus::kCompromised);
  EXPECT_EQ(r.conflict_pixels, 196);
  EXPECT_DOUBLE_EQ(r.conflict_fraction, 196.0 / 800.0);
  ASSERT_EQ(r.conflict_rects.size(), 2u);
  EXPECT_EQ(r.conflict_rects[0], cv::Rect(32, 22, 10, 10));
  EXPECT_EQ(r.conflict_rects[1], cv::Rect(40, 40, 8, 12));
  EXPECT_LT(r.confidence, 0.5);
}

TEST(ValidatorTest, ThresholdIsRelativeToFieldMaximum) {
  const Validator v(NoMedian());
  // Scaling the field changes nothing; a pixel at exactly ν·max is not trail (strict >).
  cv::Mat f = Field({30, 20, 20, 40}) * 37.0;
  f.at<float>(0, 0) = 0.5f * 37.0f;
  const ValidationResult r = v.Validate(f, Mask({{45, 30, 16, 16}}));
  EXPECT_EQ(r.trail_pixels, 800);
  EXPECT_DOUBLE_EQ(r.conflict_fraction, 0.1);
}

TEST(ValidatorTest, MedianRemovesSpecks) {
  const Validator v(ValidatorOptions{});  // 5x5 median
  cv::Mat f = Field({30, 20, 20, 40});
  f.at<float>(5, 5) = 1.0f;                    // a trail speck, far from the trail
  ObstacleMaskInput m = Mask({{5, 3, 1, 4}});  // an obstacle line through the speck
  for (int i = 0; i < 40; i += 3) m.mask.at<uint8_t>(20 + i, 31 + (i % 17)) = 1;  // obstacle specks
  const ValidationResult r = v.Validate(f, m);
  EXPECT_EQ(r.obstacle_pixels, 0);
  EXPECT_EQ(r.conflict_pixels, 0);
  EXPECT_TRUE(r.conflict_rects.empty());
  EXPECT_EQ(r.status, ValidationStatus::kOk);
  EXPECT_DOUBLE_EQ(r.confidence, 1.0);
  // A solid obstacle survives the median (only its 4 corners round off by 3 pixels each).
  const ValidationResult solid = v.Validate(Field({30, 20, 20, 40}), Mask({{34, 24, 10, 10}}));
  EXPECT_EQ(solid.conflict_pixels, 100 - 4 * 3);
  EXPECT_EQ(solid.conflict_rects.size(), 1u);
}

TEST(ValidatorTest, EmptyFieldHasNoTrailRegion) {
  const Validator v(ValidatorOptions{});
  const ValidationResult r = v.Validate(cv::Mat::zeros(60, 80, CV_32F), Mask({{0, 0, 80, 60}}));
  EXPECT_EQ(r.trail_pixels, 0);
  EXPECT_EQ(r.conflict_fraction, 0.0);
  EXPECT_EQ(r.status, ValidationStatus::kOk);
  EXPECT_NE(r.reason.find("empty trail region"), std::string::npos);
}

TEST(ValidatorTest, ConfidenceFallsSmoothlyWithConflictAndAge) {
  const Validator v(ValidatorOptions{});
  EXPECT_DOUBLE_EQ(v.Confidence(0.0, 0.0, 0), 1.0);
  EXPECT_NEAR(v.Confidence(0.2, 0.0, 0), 0.5, 1e-12);     // 0.5 at the compromised threshold
  EXPECT_NEAR(v.Confidence(0.0, 1000.0, 0), 0.5, 1e-12);  // half-way to staleness
  EXPECT_NEAR(v.Confidence(0.0, 2000.0, 0), 0.0, 1e-12);  // continuous with no_3d's 0
  double previous = 2.0;
  for (double c = 0.0; c <= 1.0; c += 0.01) {
    const double conf = v.Confidence(c, 300.0, 0);
    EXPECT_LT(conf, previous);
    // Smooth: no jump larger than the analytic slope allows.
    if (previous <= 1.0) {
      EXPECT_LT(previous - conf, 0.04);
    }
    previous = conf;
  }
  previous = 2.0;
  for (double age = 0.0; age < 2000.0; age += 20.0) {
    const double conf = v.Confidence(0.1, age, 0);
    if (age > 0.0) {
      EXPECT_LT(conf, previous);
    }
    if (previous <= 1.0) {
      EXPECT_LT(previous - conf, 0.02);
    }
    previous = conf;
  }
  // The validated confidence is the same formula.
  const Validator nm(NoMedian());
  const ValidationResult r = nm.Validate(Field({30, 20, 20, 40}), Mask({{45, 30, 16, 16}}, 500.0));
  EXPECT_DOUBLE_EQ(r.confidence, nm.Confidence(0.1, 500.0, 0));
  EXPECT_LT(r.confidence,
            nm.Validate(Field({30, 20, 20, 40}), Mask({{45, 30, 16, 16}}, 100.0)).confidence);
}

TEST(ValidatorTest, RejectsMalformedInput) {
  const Validator v(ValidatorOptions{});
  EXPECT_THROW(v.Validate(cv::Mat::zeros(60, 80, CV_8U), std::nullopt), std::invalid_argument);
  ObstacleMaskInput wrong;
  wrong.mask = cv::Mat::zeros(30, 40, CV_8U);
  EXPECT_THROW(v.Validate(Field({30, 20, 20, 40}), wrong), std::invalid_argument);
  ValidatorOptions bad;
  bad.median_kernel = 4;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_THROW(Validator{bad}, std::invalid_argument);
}

TEST(ValidatorTest, ObstacleFractionOfARegionIsExact) {
  const Validator v(NoMedian());
  const ValidationResult r = v.Validate(Field({30, 0, 20, 60}), Mask({{40, 0, 20, 60}}));
  cv::Mat region = cv::Mat::zeros(60, 80, CV_8U);
  region.colRange(30, 50).setTo(255);
  EXPECT_DOUBLE_EQ(Validator::ObstacleFraction(r, region), 0.5);  // columns 40-49 of 30-49
  region.colRange(0, 40).setTo(255);
  EXPECT_DOUBLE_EQ(Validator::ObstacleFraction(r, region), 0.2);  // 10 of 50 columns
  EXPECT_DOUBLE_EQ(Validator::ObstacleFraction(r, cv::Mat::zeros(60, 80, CV_8U)), 0.0);
  EXPECT_DOUBLE_EQ(Validator::ObstacleFraction(ValidationResult{}, region), 0.0);  // no mask
  EXPECT_THROW(Validator::ObstacleFraction(r, cv::Mat::zeros(30, 40, CV_8U)),
               std::invalid_argument);
}

TEST(AppearanceCheck, AHypothesisScoringAboveTheChecksOwnPickIsNoDisagreement) {
  // The check's search is made too small to find the trail (one random wedge, no refinement),
  // and any wedge it finds counts as a trail; the hypothesis is the trail. Without the hypothesis
  // offered the check's wedge lies elsewhere and it disagrees; offered, the trail's wedge scores
  // higher and it agrees.
  cv::Mat ribbon, cells;
  const cv::Mat frame = detector_swarm::testing::TrailScene(cv::Size(640, 480), 5, &ribbon, 0.0);
  cv::resize(ribbon, cells, cv::Size(80, 60), 0, 0, cv::INTER_AREA);
  cells = cells > 127;
  AppearanceCheckOptions o;
  o.wedge.tracker.initial_samples = 1, o.wedge.tracker.initial_refined = 1;
  o.wedge.tracker.refine_levels = 0, o.wedge.tracker.min_score = 0;  // any wedge is a trail
  AppearanceCheckOptions alone = o;
  alone.consider_hypothesis = false;
  constexpr uint64_t kSeed = 1;
  AppearanceCheck with(o, kSeed), without(alone, kSeed);
  const AppearanceVerdict a = without.Judge(frame, cells, cv::Mat());
  const AppearanceVerdict b = with.Judge(frame, cells, cv::Mat());
  ASSERT_TRUE(a.judged);
  ASSERT_TRUE(b.judged);
  EXPECT_TRUE(a.disagrees) << a.agreement;
  EXPECT_FALSE(b.disagrees) << b.agreement;
  EXPECT_GE(b.agreement, 0.9);
}

}  // namespace
}  // namespace trailscope::validator
