#include "trailscope/detector_swarm/map_ops.h"

#include <gtest/gtest.h>

#include <cmath>

namespace trailscope::detector_swarm {
namespace {

TEST(MapOpsTest, StretchMapsMinAndMaxToTheRange) {
  cv::Mat m = (cv::Mat_<float>(1, 3) << 2.0f, 4.0f, 6.0f);
  cv::Mat s;
  StretchTo(m, 0.0f, 255.0f, &s);
  EXPECT_FLOAT_EQ(s.at<float>(0), 0.0f);
  EXPECT_FLOAT_EQ(s.at<float>(1), 127.5f);
  EXPECT_FLOAT_EQ(s.at<float>(2), 255.0f);
  cv::Mat flat(2, 2, CV_32F, cv::Scalar(3.0f)), u8;
  StretchTo8U(flat, &u8);
  EXPECT_EQ(cv::countNonZero(u8), 0);
}

// The trail-biased mean weights row r by sqrt(r/height): hand-computed on a 4-row map.
TEST(MapOpsTest, BottomWeightedMeanMatchesHandComputation) {
  cv::Mat m = (cv::Mat_<float>(4, 1) << 10.0f, 20.0f, 30.0f, 40.0f);
  const double w[4] = {0.0, std::sqrt(0.25), std::sqrt(0.5), std::sqrt(0.75)};
  const double expected = (w[1] * 20 + w[2] * 30 + w[3] * 40) / (w[1] + w[2] + w[3]);
  EXPECT_NEAR(BottomWeightedMean(m), expected, 1e-9);
}

// Rows near the bottom count more in the trail-biased mean: the same blob weighs more in m near
// the bottom than near the top (with the weight sqrt(row/height) the top row counts nothing), so
// N(·)'s gain ((255 − m)/255)² depends on where the activity is, as algorithms.md specifies.
TEST(MapOpsTest, TrailBiasedNormaliserWeighsBottomRowsMore) {
  cv::Mat top = cv::Mat::zeros(60, 80, CV_32F), bottom = top.clone();
  top(cv::Rect(30, 2, 20, 8)).setTo(255.0f);
  bottom(cv::Rect(30, 50, 20, 8)).setTo(255.0f);
  const double m_top = BottomWeightedMean(top), m_bottom = BottomWeightedMean(bottom);
  EXPECT_GT(m_bottom, 2.0 * m_top);
  // Exact gains, from the means.
  const double g_top = std::pow((255.0 - m_top) / 255.0, 2.0);
  const double g_bottom = std::pow((255.0 - m_bottom) / 255.0, 2.0);
  EXPECT_NEAR(NormaliserGain(top, Normaliser::kTrailBiased, 2.0), g_top, 1e-12);
  EXPECT_NEAR(NormaliserGain(bottom, Normaliser::kTrailBiased, 2.0), g_bottom, 1e-12);
  // Any exponent p gives ((255 − m)/255)^p.
  EXPECT_NEAR(NormaliserGain(bottom, Normaliser::kTrailBiased, 8.0),
              std::pow((255.0 - m_bottom) / 255.0, 8.0), 1e-12);
  // A blob in the bottom row region moves m by sqrt(row/h)-weighted area: check against the sum.
  double wsum = 0, acc = 0;
  for (int r = 0; r < 60; ++r) {
    const double w = std::sqrt(r / 60.0);
    wsum += 80 * w;
    if (r >= 50 && r < 58) acc += w * 20 * 255.0;
  }
  EXPECT_NEAR(m_bottom, acc / wsum, 1e-9);
}

// The one-pass affine normalisation equals stretch-then-gain for both normalisers.
TEST(MapOpsTest, AffineNormalisationEqualsStretchThenGain) {
  cv::Mat m(60, 80, CV_32F);
  cv::randu(m, -3.0, 7.0);
  for (Normaliser n : {Normaliser::kTrailBiased, Normaliser::kItti}) {
    for (double p : {2.0, 8.0}) {
      cv::Mat stretched, direct, fast;
      StretchTo(m, 0.0f, 255.0f, &stretched);
      direct = stretched * NormaliserGain(stretched, n, p);
      NormaliseMap(m, n, p, &fast);
      EXPECT_LT(cv::norm(direct, fast, cv::NORM_INF), 1e-3);
    }
  }
}

// Issue 4's failure, reduced: a trail band covering 40% of the bottom half and the grass beside it
// (the rest of the bottom half: the off / GR polarity) are summed after N(·), as the conspicuity
// maps combine a feature's two polarities. With the papers' p = 2 the band is only 1.47x the grass,
// so the sum says little about where the trail is; with p = 8 (the default) it is 4.7x. The ratio
// is exactly the two gains' ratio.
TEST(MapOpsTest, LargerExponentFavoursTheSparserPolarity) {
  cv::Mat band = cv::Mat::zeros(60, 80, CV_32F);
  band(cv::Rect(24, 30, 32, 30)).setTo(255.0f);
  cv::Mat rest = cv::Mat::zeros(60, 80, CV_32F);
  rest(cv::Rect(0, 30, 80, 30)).setTo(255.0f);
  rest -= band;
  auto inside_over_outside = [&](double p) {
    cv::Mat sum = cv::Mat::zeros(band.size(), CV_32F);
    AccumulateNormalised(band, Normaliser::kTrailBiased, p, &sum);
    AccumulateNormalised(rest, Normaliser::kTrailBiased, p, &sum);
    const double in = cv::mean(sum, band > 0)[0], out = cv::mean(sum, rest > 0)[0];
    const double expected = NormaliserGain(band, Normaliser::kTrailBiased, p) /
                            NormaliserGain(rest, Normaliser::kTrailBiased, p);
    EXPECT_NEAR(in / out, expected, 1e-4 * expected);
    return in / out;
  };
  const double r2 = inside_over_outside(2.0), r8 = inside_over_outside(8.0);
  EXPECT_NEAR(r2, 1.473, 0.01);
  EXPECT_NEAR(r8, 4.713, 0.03);
}

// Itti's N: one peak keeps its gain 1, two equal peaks are suppressed to 0.
TEST(MapOpsTest, IttiNormaliserPromotesSinglePeaks) {
  cv::Mat one = cv::Mat::zeros(30, 40, CV_32F), two = one.clone();
  one.at<float>(10, 10) = 100.0f;
  two.at<float>(10, 10) = 100.0f;
  two.at<float>(20, 30) = 100.0f;
  cv::Mat s1, s2;
  StretchTo(one, 0, 255, &s1);
  StretchTo(two, 0, 255, &s2);
  EXPECT_NEAR(NormaliserGain(s1, Normaliser::kItti, 2.0), 1.0, 1e-12);
  EXPECT_NEAR(NormaliserGain(s2, Normaliser::kItti, 2.0), 0.0, 1e-12);
}

}  // namespace
}  // namespace trailscope::detector_swarm
