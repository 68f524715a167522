#include "trailscope/eval/trail_success_summary.h"

#include <gtest/gtest.h>

#include <cmath>

namespace trailscope::eval {
namespace {

TrailFrameScore Frame(bool hit, bool elongated, bool aligned) {
  TrailFrameScore f;
  f.hit = hit;
  f.hypothesis_empty = false;
  f.elongated = elongated;
  f.aligned = aligned;
  return f;
}

TEST(TrailSuccessSummaryTest, NegativeFramesAreExcludedFromRates) {
  std::vector<TrailFrameScore> frames = {Frame(true, true, true), Frame(true, false, false),
                                         Frame(false, true, false), Frame(false, true, true)};
  TrailFrameScore empty;  // positive frame with no hypothesis
  frames.push_back(empty);
  TrailFrameScore negative_fp;
  negative_fp.negative = true;
  negative_fp.false_positive = true;
  negative_fp.hypothesis_empty = false;
  TrailFrameScore negative_ok;
  negative_ok.negative = true;
  frames.push_back(negative_fp);
  frames.push_back(negative_ok);

  const TrailSuccessSummary s = SummarizeTrailSuccess(frames);
  EXPECT_EQ(s.frames, 7);
  EXPECT_EQ(s.positive_frames, 5);
  EXPECT_EQ(s.hits, 2);
  EXPECT_DOUBLE_EQ(s.hit_rate, 2.0 / 5.0);  // not 2/7
  EXPECT_EQ(s.empty_hypotheses, 1);
  EXPECT_EQ(s.alignment_judged, 3);
  EXPECT_EQ(s.aligned, 2);
  EXPECT_DOUBLE_EQ(s.aligned_rate, 2.0 / 3.0);
  EXPECT_EQ(s.hits_aligned, 1);
  EXPECT_EQ(s.negative_frames, 2);
  EXPECT_EQ(s.false_positives, 1);
  EXPECT_DOUBLE_EQ(s.false_positive_rate, 0.5);
}

TEST(TrailSuccessSummaryTest, EmptyDenominatorsGiveNaN) {
  TrailFrameScore negative;
  negative.negative = true;
  const TrailSuccessSummary s = SummarizeTrailSuccess({negative});
  EXPECT_TRUE(std::isnan(s.hit_rate));
  EXPECT_TRUE(std::isnan(s.aligned_rate));
  EXPECT_DOUBLE_EQ(s.false_positive_rate, 0.0);
  EXPECT_TRUE(std::isnan(SummarizeTrailSuccess({}).false_positive_rate));
}

}  // namespace
}  // namespace trailscope::eval
