// trail_wedge on controlled images: span statistics against direct computation, the contrast
// measure, the wedge score (true wedge beats shifted ones; obstacles inside it cost exactly the
// documented factor), the tracker finding and following a synthetic trail, and the region.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <random>

#include "trailscope/trail_wedge/feature_image.h"
#include "trailscope/trail_wedge/wedge.h"
#include "trailscope/trail_wedge/wedge_score.h"
#include "trailscope/trail_wedge/wedge_tracker.h"

namespace trailscope::trail_wedge {
namespace {

// A 640x480 scene: textured green ground, a smooth brown trail as the wedge `w` (given in
// 160x120 working pixels), optional dark trunks.
cv::Mat Scene(const Wedge& w, uint64_t seed, const cv::Vec3d& trail_bgr = {90, 120, 150}) {
  cv::Mat img(480, 640, CV_8UC3);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 1);
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      const double wv = (v + 0.5) / 4 - 0.5, wu = (u + 0.5) / 4 - 0.5;
      const bool trail = wv >= w.apex_v && wu >= w.LeftAt(wv, 120) && wu <= w.RightAt(wv, 120);
      cv::Vec3d c = trail ? trail_bgr + cv::Vec3d(1, 1, 1) * 4 * n(rng)
                          : cv::Vec3d(40, 140, 70) + cv::Vec3d(1, 1.5, 1) * 25 * n(rng);
      if (v < 100) c = cv::Vec3d(200, 190, 180);  // sky
      img.at<cv::Vec3b>(v, u) =
          cv::Vec3b(cv::saturate_cast<uchar>(c[0]), cv::saturate_cast<uchar>(c[1]),
                    cv::saturate_cast<uchar>(c[2]));
    }
  return img;
}

Wedge MakeWedge(double apex_u, double apex_v, double left, double right) {
  Wedge w;
  w.apex_u = apex_u, w.apex_v = apex_v, w.bottom_left = left, w.bottom_right = right;
  return w;
}

// Fraction of the region's pixels inside the trail wedge.
double InsideFraction(const cv::Mat& region, const Wedge& truth) {
  const cv::Mat t = RasteriseRegion(truth, {160, 120}, RegionOptions{1.0, 0.0}, region.size());
  cv::Mat dil;
  cv::dilate(t, dil, cv::getStructuringElement(cv::MORPH_ELLIPSE, {9, 9}));
  const int n = cv::countNonZero(region);
  return n ? cv::countNonZero(region & dil) / static_cast<double>(n) : 0.0;
}

TEST(FeatureImage, SpanStatisticsMatchDirectComputation) {
  cv::Mat img(120, 160, CV_8UC3);
  cv::randu(img, 0, 255);
  cv::Mat obstacles = cv::Mat::zeros(60, 80, CV_8U);
  obstacles(cv::Rect(10, 10, 20, 20)) = 255;
  FeatureOptions o;
  o.obstacle_median = 1;
  FeatureImage f;
  f.Compute(img, obstacles, o);
  ASSERT_EQ(f.width(), 160);
  ASSERT_TRUE(f.has_obstacles());
  // Row 30 (obstacle rows 20..59 at working size), columns 15..70: obstacles at 20..59.
  SpanStats s;
  f.AddSpan(30, 15, 70, &s);
  EXPECT_EQ(s.pixels, 55);
  EXPECT_EQ(s.obstacles, 40);
  EXPECT_EQ(s.used, 15);  // exclude_obstacles: only the 15 ground pixels
  double sum = 0, sq = 0;
  for (int u = 15; u < 70; ++u) {
    if (u >= 20 && u < 60) continue;
    const double x = f.channel(kLightness).at<float>(30, u);
    sum += x, sq += x * x;
  }
  EXPECT_NEAR(s.Mean(kLightness), sum / 15, 1e-6);
  EXPECT_NEAR(s.Variance(kLightness), sq / 15 - (sum / 15) * (sum / 15), 1e-6);
  // Clipping: a span beyond the image adds only its in-image part; rows outside add nothing.
  SpanStats c;
  f.AddSpan(5, -10, 5, &c);
  f.AddSpan(-1, 0, 10, &c);
  f.AddSpan(120, 0, 10, &c);
  EXPECT_EQ(c.pixels, 5);
}

// Appearance bins: edges at the frame's quantiles, so each channel's bins hold about equal
// counts; row counts and span counts add up to the used (non-obstacle) pixels of the counted
// (every kBinColumnStep-th) columns.
TEST(FeatureImage, AppearanceBinsAreEquallyFilledAndCountUsedPixels) {
  cv::Mat img(480, 640, CV_8UC3);
  cv::randu(img, 0, 255);
  cv::Mat obstacles = cv::Mat::zeros(120, 160, CV_8U);
  obstacles(cv::Rect(40, 20, 30, 50)) = 255;
  FeatureOptions o;
  o.obstacle_median = 1;
  o.appearance_bins = 4;
  FeatureImage f;
  f.Compute(img, obstacles, o);
  ASSERT_EQ(f.histogram_bins(), 64);
  ASSERT_EQ(FeatureImage::kBinColumnStep, 2);
  std::vector<float> all(64, 0.0f), odd(64, 0.0f);
  double used = 0;
  for (int v = 0; v < f.height(); ++v) {
    std::vector<float> span(64, 0.0f);
    const uint32_t* sums = f.RowBins(v, f.height());  // a step past the bottom: row v alone
    ASSERT_NE(sums, nullptr);
    const std::vector<float> row(sums, sums + 64);
    f.AddBins(v, -5, f.width() + 5, span.data());  // clipped to the row
    double n = 0;
    for (int b = 0; b < 64; ++b) n += row[b], all[b] += row[b];
    EXPECT_EQ(row, span) << "row " << v;
    EXPECT_EQ(n, v >= 20 && v < 70 ? 80 - 15 : 80) << "row " << v;  // even columns 40-68 masked
    if (v % 2 == 1)
      for (int b = 0; b < 64; ++b) odd[b] += row[b];
    used += n;
    std::vector<float> one(64, 0.0f);
    f.AddBins(v, 3, 4, one.data());  // column 3 is not counted
    EXPECT_EQ(std::accumulate(one.begin(), one.end(), 0.0f), 0.0f);
  }
  EXPECT_EQ(used, 120 * 80 - 50 * 15);
  const uint32_t* odd_rows = f.RowBins(1, 2);  // rows 1, 3, 5, ...
  EXPECT_EQ(std::vector<float>(odd_rows, odd_rows + 64), odd);
  EXPECT_EQ(f.RowBins(-3, 2), odd_rows);                    // -3 + 2k in the image: rows 1, 3, ...
  EXPECT_EQ(f.RowBins(5, 1000), f.RowBins(5, f.height()));  // past the bottom: row 5 alone
  EXPECT_EQ(f.RowBins(f.height(), 1), nullptr);
  for (int c = 0, stride = 1; c < 3; ++c, stride *= 4)
    for (int k = 0; k < 4; ++k) {
      double in_bin = 0;
      for (int b = 0; b < 64; ++b)
        if ((b / stride) % 4 == k) in_bin += all[b];
      EXPECT_NEAR(in_bin / used, 0.25, 0.03) << "channel " << c << " bin " << k;
    }
  o.appearance_bins = 0;
  f.Compute(img, obstacles, o);
  EXPECT_EQ(f.histogram_bins(), 0);
  EXPECT_EQ(f.RowBins(0, 1), nullptr);
}

TEST(FeatureImage, RefusesWrongTypesAndOptions) {
  FeatureImage f;
  EXPECT_THROW(f.Compute(cv::Mat(10, 10, CV_8UC1), {}, {}), std::invalid_argument);
  FeatureOptions bad;
  bad.obstacle_median = 4;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("obstacle_median"), std::string::npos);
  bad = {};
  bad.appearance_bins = 1;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("appearance_bins"), std::string::npos);
  ScoreOptions score;
  score.rarity_exponent = -1;
  EXPECT_FALSE(score.IsValid(&why));
  EXPECT_NE(why.find("rarity_exponent"), std::string::npos);
  score = {};
  score.rarity_row_step = 0;
  EXPECT_FALSE(score.IsValid(&why));
  EXPECT_NE(why.find("rarity_row_step"), std::string::npos);
}

TEST(Contrast, ZeroForIdenticalSetsAndGrowsWithSeparation) {
  auto stats = [](double mean, double sd) {
    SpanStats s;
    s.used = s.pixels = 100;
    for (int c = 0; c < kNumChannels; ++c)
      s.sum[c] = 100 * mean, s.sum_sq[c] = 100 * (sd * sd + mean * mean);
    return s;
  };
  ScoreOptions o;
  EXPECT_NEAR(Contrast(stats(50, 3), stats(50, 3), o), 0.0, 1e-9);
  // 4·D_B for equal spreads is Δμ²/(2σ²) per channel, 4 channels weighted 1.
  EXPECT_NEAR(Contrast(stats(50, 3), stats(56, 3), o), 4 * 36.0 / 18.0, 1e-9);
  // Bhattacharyya also separates equal means with different spreads; Fisher does not.
  EXPECT_GT(Contrast(stats(50, 1), stats(50, 6), o), 1.0);
  o.measure = ContrastMeasure::kFisher;
  EXPECT_NEAR(Contrast(stats(50, 1), stats(50, 6), o), 0.0, 1e-9);
}

TEST(ScoreWedge, TheTrueWedgeBeatsShiftedWidenedAndComplementWedges) {
  const Wedge truth = MakeWedge(80, 30, 50, 110);
  const cv::Mat img = Scene(truth, 1);
  FeatureImage f;
  f.Compute(img, {}, {});
  const ScoreOptions o;
  const double s = ScoreWedge(f, truth, o, nullptr).total;
  EXPECT_GT(s, 0.5);
  for (const Wedge& other :
       {MakeWedge(60, 30, 20, 80), MakeWedge(100, 30, 80, 140), MakeWedge(80, 30, 30, 130),
        MakeWedge(80, 30, 60, 100), MakeWedge(140, 30, 110, 170)})
    EXPECT_LT(ScoreWedge(f, other, o, nullptr).total, s)
        << other.apex_u << " " << other.bottom_left << " " << other.bottom_right;
}

// A strip of grass between the trail and something else (grey rock on the left of the image) has
// unlike verges; the trail between two grass verges has like ones. The contrast score is
// multiplied by 1 + weight · likeness.
TEST(ScoreWedge, LikeVergesFavourTheTrailOverAStripBesideIt) {
  const Wedge trail = MakeWedge(110, 30, 85, 135);
  cv::Mat img = Scene(trail, 3);
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0, 1);
  for (int v = 100; v < img.rows; ++v)
    for (int u = 0; u < 120; ++u)  // working columns 0-29: rock
      img.at<cv::Vec3b>(v, u) = cv::Vec3b::all(cv::saturate_cast<uchar>(160 + 8 * n(rng)));
  FeatureImage f;
  f.Compute(img, {}, {});
  const Wedge strip = MakeWedge(55, 30, 36, 80);
  ScoreOptions with, without;
  without.verge_similarity_weight = 0;
  const WedgeScore t = ScoreWedge(f, trail, with, nullptr);
  const WedgeScore g = ScoreWedge(f, strip, with, nullptr);
  std::printf("verges: trail %.3f strip %.3f\n", t.verge_similarity, g.verge_similarity);
  EXPECT_GT(t.verge_similarity, 0.6);
  EXPECT_LT(g.verge_similarity, t.verge_similarity - 0.3);
  EXPECT_NEAR(t.total,
              ScoreWedge(f, trail, without, nullptr).total *
                  (1 + with.verge_similarity_weight * t.verge_similarity),
              1e-9);
  EXPECT_NEAR(g.total,
              ScoreWedge(f, strip, without, nullptr).total *
                  (1 + with.verge_similarity_weight * g.verge_similarity),
              1e-9);
  // One side seen: the stated constant.
  const WedgeScore edge = ScoreWedge(f, MakeWedge(150, 30, 140, 200), with, nullptr);
  ASSERT_NE(edge.left_seen, edge.right_seen);
  EXPECT_EQ(edge.verge_similarity, with.one_sided_verge_similarity);
}

// A strip of grass between the trail and a birch trunk differs from both of its flanks, but it
// looks like the grass everywhere else in its rows; the trail's look is found nowhere else. The
// score is multiplied by rarity^rarity_exponent.
TEST(ScoreWedge, RarityFavoursTheTrailOverAStripOfCommonGrass) {
  const Wedge trail = MakeWedge(80, 30, 50, 110);
  cv::Mat img = Scene(trail, 5);
  std::mt19937 rng(6);
  std::normal_distribution<double> n(0, 1);
  for (int v = 100; v < img.rows; ++v)
    for (int u = 500; u < 580; ++u)  // working columns 125-144: a white trunk
      img.at<cv::Vec3b>(v, u) = cv::Vec3b::all(cv::saturate_cast<uchar>(230 + 6 * n(rng)));
  FeatureImage f;
  f.Compute(img, {}, {});
  const Wedge strip = MakeWedge(118, 30, 113, 124);
  ScoreOptions with, without;
  with.rarity_exponent = 1.0;
  without.rarity_exponent = 0.0;
  const WedgeScore t = ScoreWedge(f, trail, with, nullptr);
  const WedgeScore g = ScoreWedge(f, strip, with, nullptr);
  std::printf("rarity: trail %.3f strip %.3f\n", t.rarity, g.rarity);
  EXPECT_GT(t.rarity, 0.8);
  EXPECT_LT(g.rarity, 0.3);
  EXPECT_GT(t.total, g.total);
  EXPECT_NEAR(t.total, ScoreWedge(f, trail, without, nullptr).total * t.rarity, 1e-9);
  EXPECT_NEAR(g.total, ScoreWedge(f, strip, without, nullptr).total * g.rarity, 1e-9);
  EXPECT_EQ(ScoreWedge(f, trail, without, nullptr).rarity, 0.0);  // not computed
}

TEST(ScoreWedge, ObstaclesInsideCostTheDocumentedFactor) {
  const Wedge truth = MakeWedge(80, 30, 50, 110);
  const cv::Mat img = Scene(truth, 2);
  FeatureOptions fo;
  fo.obstacle_median = 1;
  fo.exclude_obstacles = false;  // same statistics with and without the mask
  FeatureImage plain, masked;
  plain.Compute(img, {}, fo);
  cv::Mat mask = cv::Mat::zeros(120, 160, CV_8U);
  mask(cv::Rect(70, 90, 20, 30)) = 255;  // inside the wedge's near part
  masked.Compute(img, mask, fo);
  ScoreOptions o;
  o.row_step = 1;
  const WedgeScore a = ScoreWedge(plain, truth, o, nullptr);
  const WedgeScore b = ScoreWedge(masked, truth, o, nullptr);
  ASSERT_GT(b.obstacle_excess, 0.05);
  EXPECT_NEAR(b.obstacle_excess, b.interior.obstacles / b.interior.pixels, 1e-12);
  EXPECT_NEAR(b.total, a.total * std::pow(1 - b.obstacle_excess, 3.0), 1e-9);
  o.obstacle_exponent = 0;
  EXPECT_NEAR(ScoreWedge(masked, truth, o, nullptr).total, a.total, 1e-9);
}

TEST(WedgeTracker, FindsTheTrailAndFollowsItAsItMoves) {
  WedgeDetectorOptions o;
  WedgeTracker tracker(o, 7);
  FeatureImage f;
  for (int k = 0; k < 12; ++k) {
    const double shift = 2.0 * k;  // the trail drifts right by 2 working px a frame
    const Wedge truth = MakeWedge(70 + shift, 30, 40 + shift, 100 + shift);
    const cv::Mat img = Scene(truth, 10 + k);
    f.Compute(img, {}, o.features);
    const WedgeResult r = tracker.Track(f);
    ASSERT_TRUE(r.valid) << "frame " << k << ": " << r.reason;
    EXPECT_EQ(r.searched_globally, k == 0) << "frame " << k;
    const cv::Mat region = RasteriseRegion(r.wedge, {160, 120}, o.region, img.size());
    EXPECT_GE(InsideFraction(region, truth), 0.95) << "frame " << k;
    EXPECT_NEAR(r.wedge.BottomCentre(), truth.BottomCentre(), 12) << "frame " << k;
  }
  EXPECT_TRUE(tracker.memory().valid);
}

TEST(WedgeTracker, SameSeedSameWedgesAndNoTrailIsNotValid) {
  const Wedge truth = MakeWedge(80, 30, 50, 110);
  const cv::Mat img = Scene(truth, 3);
  WedgeDetectorOptions o;
  FeatureImage f;
  f.Compute(img, {}, o.features);
  WedgeTracker a(o, 5), b(o, 5);
  const WedgeResult ra = a.Track(f), rb = b.Track(f);
  EXPECT_EQ(ra.wedge.apex_u, rb.wedge.apex_u);
  EXPECT_EQ(ra.wedge.bottom_left, rb.wedge.bottom_left);
  EXPECT_EQ(ra.score.total, rb.score.total);
  // A uniform grey frame has no contrast anywhere: no trail.
  f.Compute(cv::Mat(480, 640, CV_8UC3, cv::Scalar(120, 120, 120)), {}, o.features);
  WedgeTracker c(o, 5);
  const WedgeResult rc = c.Track(f);
  EXPECT_FALSE(rc.valid);
  EXPECT_FALSE(rc.reason.empty());
}

TEST(WedgeTracker, AGroundPlaneHorizonBoundsTheApex) {
  // Bare ground that ends low in the image (apex at row 60 of 120), as a patch of grass between a
  // trail edge and a bush does: without a horizon the tracker fits it; with the ground plane's
  // horizon at input row 80 (working row 20) the apex stays within apex_below_horizon of the
  // ground's height below it: 20 + 0.35 * (120 - 20) = 55.
  const Wedge patch = MakeWedge(80, 60, 50, 110);
  WedgeDetectorOptions o;
  ASSERT_DOUBLE_EQ(o.tracker.apex_below_horizon, 0.35);
  FeatureImage f;
  WedgeTracker free(o, 3), bounded(o, 3);
  for (int k = 0; k < 5; ++k) {
    f.Compute(Scene(patch, 20 + k), {}, o.features);
    const WedgeResult a = free.Track(f), b = bounded.Track(f, 80.0);
    ASSERT_TRUE(a.valid && b.valid) << "frame " << k;
    EXPECT_NEAR(a.wedge.apex_v, patch.apex_v, 6) << "frame " << k;
    EXPECT_LE(b.wedge.apex_v, 55.0 + 1e-9) << "frame " << k;
  }
  // A horizon below the bottom row is no ground ahead: max_apex alone, as without one.
  WedgeTracker low(o, 3), none(o, 3);
  f.Compute(Scene(patch, 30), {}, o.features);
  EXPECT_EQ(low.Track(f, 500.0).wedge.apex_v, none.Track(f).wedge.apex_v);
}

TEST(Region, LiesInsideTheWedgeAndMeasuresItsAxis) {
  const Wedge w = MakeWedge(80, 20, 40, 120);
  const cv::Mat r = RasteriseRegion(w, {160, 120}, {}, {640, 480});
  ASSERT_GT(cv::countNonZero(r), 1000);
  EXPECT_GE(InsideFraction(r, w), 0.999);
  // Nothing above apex + top·height (top 0.3: v = 20 + 0.3·100 = 50 working, 202 image px).
  EXPECT_EQ(cv::countNonZero(r.rowRange(0, 200)), 0);
  const RegionGeometry g = MeasureRegion(r);
  EXPECT_NEAR(g.centroid.x, 4 * (80 + 0.5) - 0.5, 1.0);  // working u = 80 in image pixels
  EXPECT_NEAR(g.direction_rad, 0.0, 1e-6);
  // A wedge leaning right (apex right of its base) points towards +u: a positive angle.
  const RegionGeometry lean =
      MeasureRegion(RasteriseRegion(MakeWedge(140, 0, 0, 60), {160, 120}, {}, {640, 480}));
  EXPECT_GT(lean.direction_rad, 0.2);
  EXPECT_EQ(MeasureRegion(cv::Mat::zeros(10, 10, CV_8U)).area_px, 0);
}

TEST(Region, AWedgeFittedToItsRegionIsTheWedge) {
  // Drawn at the validator's 80x60 grid with the default region, fitted back in working pixels:
  // the bottom edge within a cell or two (2 working px a cell); the apex, extrapolated from a
  // region that begins 30% of the way down, within 15 px (the fit seeds a refinement).
  const RegionOptions o;
  for (const Wedge& w :
       {MakeWedge(80, 20, 40, 120), MakeWedge(120, 10, 60, 170), MakeWedge(30, 40, -20, 50)}) {
    const cv::Mat r = RasteriseRegion(w, {160, 120}, o, {80, 60});
    Wedge fit;
    ASSERT_TRUE(FitWedgeToRegion(r, {160, 120}, o, &fit));
    EXPECT_NEAR(fit.apex_u, w.apex_u, 15) << w.apex_u;
    EXPECT_NEAR(fit.apex_v, w.apex_v, 15) << w.apex_u;
    EXPECT_NEAR(fit.BottomCentre(), w.BottomCentre(), 3) << w.apex_u;
    EXPECT_NEAR(fit.BottomWidth(), w.BottomWidth(), 0.1 * w.BottomWidth()) << w.apex_u;
  }
  // A blob that does not widen downwards: its top row's centre is the apex.
  cv::Mat blob = cv::Mat::zeros(60, 80, CV_8U);
  blob(cv::Rect(30, 20, 10, 10)).setTo(255);
  Wedge fit;
  ASSERT_TRUE(FitWedgeToRegion(blob, {160, 120}, o, &fit));
  EXPECT_NEAR(fit.apex_u, 2 * (34.5 + 0.5) - 0.5, 1e-9);
  EXPECT_NEAR(fit.apex_v, 2 * (20 + 0.5) - 0.5, 1e-9);
  EXPECT_FALSE(FitWedgeToRegion(cv::Mat::zeros(60, 80, CV_8U), {160, 120}, o, &fit));
}

TEST(WedgeTracker, AnOfferedCandidateThatScoresHigherIsTaken) {
  // A search too small to find the trail (one random wedge, no refinement, no global sample)
  // lands off it; offered the true wedge, nudged, the tracker takes it and refines it.
  const Wedge truth = MakeWedge(80, 30, 50, 110);
  const cv::Mat img = Scene(truth, 4);
  WedgeDetectorOptions o;
  o.tracker.initial_samples = 1, o.tracker.initial_refined = 1, o.tracker.refine_levels = 0;
  FeatureImage f;
  f.Compute(img, {}, o.features);
  WedgeTracker blind(o, 13), offered(o, 13);
  const WedgeResult a = blind.Track(f);
  const Wedge nudged = MakeWedge(84, 33, 46, 112);
  const WedgeResult b = offered.Track(f, WedgeTracker::kNoHorizon, &nudged);
  const cv::Mat region_a = RasteriseRegion(a.wedge, {160, 120}, o.region, img.size());
  const cv::Mat region_b = RasteriseRegion(b.wedge, {160, 120}, o.region, img.size());
  EXPECT_LT(InsideFraction(region_a, truth), 0.5);
  EXPECT_GE(InsideFraction(region_b, truth), 0.95);
  EXPECT_GT(b.score.total, a.score.total);
  // A candidate that scores lower than the tracker's own pick is not taken.
  WedgeTracker own(WedgeDetectorOptions{}, 13);
  const Wedge off = MakeWedge(20, 80, 0, 30);
  const WedgeResult c = own.Track(f, WedgeTracker::kNoHorizon, &off);
  EXPECT_GE(InsideFraction(RasteriseRegion(c.wedge, {160, 120}, o.region, img.size()), truth),
            0.95);
}

TEST(WedgeTracker, AMemoryThatLearnsOnlyFromLikePicksKeepsTheTrailsLook) {
  // Four frames of a sandy trail, then six of a blue-grey one in the same place: a memory that
  // learns from every pick drifts towards the new look; with memory_min_similarity it keeps the
  // sandy look, since the new pick resembles it too little.
  const Wedge truth = MakeWedge(80, 30, 40, 120);
  WedgeDetectorOptions every, like;
  like.tracker.memory_min_similarity = 0.5;
  WedgeTracker a(every, 5), b(like, 5);
  FeatureImage f;
  for (int k = 0; k < 4; ++k) {
    f.Compute(Scene(truth, 30 + k), {}, every.features);
    a.Track(f), b.Track(f);
  }
  const AppearanceMemory before = b.memory();
  double last_similarity = 1;
  for (int k = 0; k < 6; ++k) {
    f.Compute(Scene(truth, 40 + k, {160, 110, 60}), {}, every.features);
    a.Track(f);
    last_similarity = b.Track(f).score.memory_similarity;
  }
  EXPECT_LT(last_similarity, 0.5);
  for (int c = 0; c < kNumChannels; ++c) EXPECT_DOUBLE_EQ(b.memory().mean[c], before.mean[c]);
  double moved = 0;
  for (int c = 0; c < kNumChannels; ++c) moved += std::abs(a.memory().mean[c] - before.mean[c]);
  EXPECT_GT(moved, 0.1);
  WedgeDetectorOptions bad;
  bad.tracker.memory_min_similarity = 1.2;
  EXPECT_THROW(WedgeTracker(bad, 1), std::invalid_argument);
}

TEST(WedgeTracker, WithoutTheMemoryTermACandidateWithMoreEvidenceIsTaken) {
  // A tracker that remembers a sandy trail sees a frame with two trails: the sandy one, narrow,
  // and a wide blue-grey one with more contrast evidence. With a heavy memory term it keeps the
  // sandy one; offered the blue-grey one, it takes it only when candidates are also compared
  // without the memory term.
  WedgeDetectorOptions o;
  o.score.memory_weight = 5;
  FeatureImage f;
  const Wedge sandy = MakeWedge(40, 30, 20, 60);
  auto run = [&](bool without_memory, const Wedge* offer) {
    WedgeDetectorOptions oo = o;
    oo.tracker.candidate_without_memory = without_memory;
    oo.tracker.global_samples = 0;  // only the local search and the offer
    WedgeTracker t(oo, 9);
    for (int k = 0; k < 3; ++k) {
      f.Compute(Scene(sandy, 50 + k), {}, oo.features);
      t.Track(f);
    }
    cv::Mat img = Scene(sandy, 60);
    const cv::Mat other = Scene(MakeWedge(120, 30, 85, 160), 61, {160, 110, 60});
    img.colRange(320, 640).setTo(0);
    other.colRange(320, 640).copyTo(img.colRange(320, 640));
    f.Compute(img, {}, oo.features);
    return t.Track(f, WedgeTracker::kNoHorizon, offer);
  };
  const Wedge blue = MakeWedge(120, 32, 88, 158);
  const WedgeResult with_memory = run(false, &blue), without = run(true, &blue);
  ASSERT_TRUE(with_memory.candidate_offered && without.candidate_offered);
  EXPECT_FALSE(with_memory.candidate_taken);
  EXPECT_LT(with_memory.wedge.BottomCentre(), 80);
  EXPECT_GT(without.candidate_evidence, with_memory.evidence);
  EXPECT_TRUE(without.candidate_taken);
  EXPECT_GT(without.wedge.BottomCentre(), 100);
}

}  // namespace
}  // namespace trailscope::trail_wedge
