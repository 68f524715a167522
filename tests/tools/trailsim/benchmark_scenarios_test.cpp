// Issue 14's benchmark scenarios hold what they were frozen for (README.md, "Scenarios"), checked
// on 160x120 renders of the measured flights (world seeds 1-5, 300 frames, frames 50-299), every
// 5th frame to keep the test short (README.md gives the 640x480 numbers on every frame):
// - wander: the fixed bottom-centre region, scored by eval's trail-success rule, hits on at most
//   half of the frames, while the trail stays in view on (nearly) every frame;
// - litter: on at least 95% of the frames the trail is no brighter than the ground around it, and
//   the brightest band of the lower half (detector_brightband's core) hits on at most 30%.
#include <gtest/gtest.h>

#include "benchmark_measures.h"
#include "trailscope/detector_brightband/bright_band.h"
#include "trailscope/eval/trail_success_evaluator.h"
#include "trailscope/trailsim/image_effects.h"
#include "trailscope/trailsim/scenario_params.h"

namespace sim = trailscope::trailsim;
namespace ev = trailscope::eval;

namespace {

constexpr int kFrames = 300, kFirstScored = 50, kStep = 5;
constexpr int kSeeds[] = {1, 2, 3, 4, 5};

}  // namespace

TEST(BenchmarkScenarios, WanderDefeatsTheFixedRegionButKeepsTheTrailInView) {
  const trailscope::PinholeCamera cam = sim::camera_for_size(160, 120);
  int hits = 0, positives = 0, negatives = 0;
  for (int seed : kSeeds) {
    const sim::World w = sim::make_world(sim::scenario_by_name("wander"), seed, kFrames);
    const sim::Renderer renderer(w, cam);
    ev::TrailSuccessEvaluator evaluator;
    for (int i = kFirstScored; i < kFrames; i += kStep)
      evaluator.Process(i, false, cv::Mat(), renderer.render(i).trail_mask);
    const ev::TrailSuccessSummary s = evaluator.Summarize(
        ev::TrailSuccessEvaluator::Source::kBaseline, ev::TrailSuccessEvaluator::FrameSet::kAll);
    std::printf("wander seed %d: fixed region %d / %d, %d frames without trail\n", seed, s.hits,
                s.positive_frames, s.negative_frames);
    hits += s.hits, positives += s.positive_frames, negatives += s.negative_frames;
  }
  EXPECT_LE(hits, positives / 2) << "the fixed region follows the trail on wander";
  EXPECT_LE(negatives, (positives + negatives) / 100) << "the trail leaves the view too often";
}

TEST(BenchmarkScenarios, LitterTrailIsNoBrighterThanTheGroundAroundIt) {
  const trailscope::PinholeCamera cam = sim::camera_for_size(160, 120);
  int frames = 0, not_brighter = 0;
  ev::TrailSuccessEvaluator band_hits;
  for (int seed : kSeeds) {
    const sim::World w = sim::make_world(sim::scenario_by_name("litter"), seed, kFrames);
    const sim::Renderer renderer(w, cam);
    for (int i = kFirstScored; i < kFrames; i += kStep) {
      const sim::RenderedFrame f = renderer.render(i);
      cv::Mat bgr = f.bgr.clone();
      sim::apply_image_effects(renderer, f, &bgr);
      const auto luma = sim::testing::CompareTrailLuma(w, cam, f, bgr);
      ASSERT_TRUE(luma.defined) << "seed " << seed << " frame " << i;
      ++frames;
      not_brighter += luma.trail_not_brighter() ? 1 : 0;
      cv::Mat grey;
      cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
      namespace bb = trailscope::detector_brightband;
      band_hits.Process(i, false, bb::BandMask(grey.size(), bb::FindBrightestBand(grey).band),
                        f.trail_mask);
    }
  }
  const ev::TrailSuccessSummary band = band_hits.Summarize(
      ev::TrailSuccessEvaluator::Source::kHypothesis, ev::TrailSuccessEvaluator::FrameSet::kAll);
  std::printf("litter: trail no brighter on %d of %d frames; brightest band hits %d of %d\n",
              not_brighter, frames, band.hits, band.positive_frames);
  EXPECT_GE(not_brighter, 0.95 * frames);
  EXPECT_LE(band.hits, 0.3 * band.positive_frames) << "a brightness guess finds litter's trail";
}
