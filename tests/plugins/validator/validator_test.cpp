#include "trailscope/validator/validator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>

#include "../detector_swarm/test_scenes.h"
#include "trailscope/validator/appearance_check.h"
#include "trailscope/validator/verdict.h"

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

// A 640x480 frame: textured grass, a smooth sandy trail as the wedge from (apex_u, apex_v) to the
// bottom columns [left, right] (640x480 pixels; may reach outside), and with `trunk` a smooth
// dark-brown vertical band (a trunk without depth) at columns 400-460 from row 80 down.
cv::Mat GroundScene(double apex_u, double apex_v, double left, double right, bool trunk,
                    uint64_t seed) {
  cv::Mat img(480, 640, CV_8UC3);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 1);
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      const double t = (v - apex_v) / (479.0 - apex_v);
      const bool on_trail =
          t >= 0 && u >= apex_u + t * (left - apex_u) && u <= apex_u + t * (right - apex_u);
      cv::Vec3d c = on_trail ? cv::Vec3d(90, 120, 150) + cv::Vec3d(1, 1, 1) * 4 * n(rng)
                             : cv::Vec3d(40, 140, 70) + cv::Vec3d(1, 1.5, 1) * 25 * n(rng);
      if (trunk && u >= 400 && u < 460 && v >= 80)
        c = cv::Vec3d(35, 45, 60) + cv::Vec3d(1, 1, 1) * 3 * n(rng);
      if (v < 60) c = cv::Vec3d(200, 190, 180);  // sky
      img.at<cv::Vec3b>(v, u) =
          cv::Vec3b(cv::saturate_cast<uchar>(c[0]), cv::saturate_cast<uchar>(c[1]),
                    cv::saturate_cast<uchar>(c[2]));
    }
  return img;
}

// The same wedge as GroundScene's trail, at the detector grid (80x60), 255 inside.
cv::Mat TrailCells(double apex_u, double apex_v, double left, double right) {
  cv::Mat cells = cv::Mat::zeros(60, 80, CV_8U);
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x) {
      const double u = 8 * x + 4, v = 8 * y + 4, t = (v - apex_v) / (479.0 - apex_v);
      if (t >= 0 && u >= apex_u + t * (left - apex_u) && u <= apex_u + t * (right - apex_u))
        cells.at<uchar>(y, x) = 255;
    }
  return cells;
}

TEST(AppearanceCheck, ACheckThatLostTheTrailDoesNotJudge) {
  // The check follows a trail in the middle of the image; then the trail leaves the image at the
  // left (a sliver at the border, which the hypothesis covers) and a trunk without depth stands on
  // the right. A check that jumps to the trunk has a wedge unlike the trail it remembers: with
  // min_memory_similarity it has lost the trail and does not judge; without, it disagrees with a
  // correct hypothesis.
  AppearanceCheckOptions gated, ungated;
  ungated.min_memory_similarity = 0;
  AppearanceCheck a(gated, 3), b(ungated, 3);
  for (int k = 0; k < 8; ++k) {
    const cv::Mat frame = GroundScene(320, 120, 120, 520, false, 20 + k);
    const cv::Mat cells = TrailCells(320, 120, 120, 520);
    const AppearanceVerdict va = a.Judge(frame, cells, cv::Mat());
    const AppearanceVerdict vb = b.Judge(frame, cells, cv::Mat());
    ASSERT_TRUE(va.judged && vb.judged) << "frame " << k;
    EXPECT_FALSE(va.disagrees || vb.disagrees) << "frame " << k;
  }
  int ungated_disagreements = 0, gated_disagreements = 0, gated_lost = 0;
  for (int k = 0; k < 6; ++k) {
    const cv::Mat frame = GroundScene(-40, 120, -700, 40, true, 40 + k);
    const cv::Mat cells = TrailCells(-40, 120, -700, 40);
    const AppearanceVerdict va = a.Judge(frame, cells, cv::Mat());
    const AppearanceVerdict vb = b.Judge(frame, cells, cv::Mat());
    gated_disagreements += va.disagrees, gated_lost += va.lost;
    ungated_disagreements += vb.disagrees;
    if (va.lost) {
      EXPECT_FALSE(va.judged) << "frame " << k;
    }
  }
  EXPECT_EQ(gated_disagreements, 0);
  EXPECT_GE(gated_lost, 1);
  EXPECT_GE(ungated_disagreements, 3);  // the scene does make the ungated check cry wolf
}

TEST(AppearanceCheck, RefusesAMemorySimilarityOutsideZeroToOne) {
  AppearanceCheckOptions o;
  o.min_memory_similarity = 1.5;
  EXPECT_THROW(AppearanceCheck(o, 1), std::invalid_argument);
  o.min_memory_similarity = -0.1;
  EXPECT_THROW(AppearanceCheck(o, 1), std::invalid_argument);
}

// CombineVerdicts: exact outcomes of each rule.
TEST(CombineVerdicts, EachRuleGivesItsDocumentedStatusAndConfidence) {
  const Validator core{ValidatorOptions{}};
  ValidationResult obstacle;
  obstacle.status = ValidationStatus::kOk, obstacle.confidence = 0.8;
  AppearanceVerdict agree, disagree, unjudged;
  agree.judged = true, agree.agreement = 0.9;
  disagree.judged = true, disagree.disagrees = true, disagree.agreement = 0.3;
  const VerdictOptions relative, absolute{false};
  // No check, or a check that did not judge: the obstacle test's verdict.
  Verdict v = CombineVerdicts(core, obstacle, nullptr, nullptr, relative);
  EXPECT_EQ(v.status, ValidationStatus::kOk);
  EXPECT_DOUBLE_EQ(v.confidence, 0.8);
  v = CombineVerdicts(core, obstacle, nullptr, &unjudged, relative);
  EXPECT_EQ(v.status, ValidationStatus::kOk);
  // Off the trail: compromised, confidence the smaller of the two.
  v = CombineVerdicts(core, obstacle, nullptr, &disagree, relative);
  EXPECT_EQ(v.status, ValidationStatus::kCompromised);
  EXPECT_DOUBLE_EQ(v.confidence, 0.3);
  // No mask, the check agrees: ok with the agreement as confidence.
  ValidationResult no3d;
  v = CombineVerdicts(core, no3d, nullptr, &agree, relative);
  EXPECT_EQ(v.status, ValidationStatus::kOk);
  EXPECT_DOUBLE_EQ(v.confidence, 0.9);
  // On the trail with conflict 0.3 where the check's own region has 0.25 on obstacles: the excess
  // 0.05 is under the 0.2 limit with relative obstacles, and the paper's rule keeps compromised.
  const ObstacleMaskInput mask = Mask({cv::Rect(0, 0, 20, 60)});
  ValidationResult conflict = core.Validate(Field(cv::Rect(0, 0, 80, 60)), mask);
  ASSERT_NEAR(conflict.conflict_fraction, 0.25, 0.02);
  conflict.status = ValidationStatus::kCompromised, conflict.conflict_fraction = 0.3;
  agree.region = cv::Mat(60, 80, CV_8U, cv::Scalar(255));  // obstacle fraction 0.25
  v = CombineVerdicts(core, conflict, &mask, &agree, relative);
  EXPECT_EQ(v.status, ValidationStatus::kOk);
  EXPECT_DOUBLE_EQ(
      v.confidence,
      core.Confidence(0.3 - Validator::ObstacleFraction(conflict, agree.region), 0, 0));
  v = CombineVerdicts(core, conflict, &mask, &agree, absolute);
  EXPECT_EQ(v.status, ValidationStatus::kCompromised);
}

}  // namespace
}  // namespace trailscope::validator
