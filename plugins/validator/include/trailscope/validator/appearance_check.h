// The validator's second opinion on the ground (issue 14): its own contrast-wedge tracker
// (trail_wedge) follows the trail in the frame, and a hypothesis that lies mostly outside that
// wedge is judged to be off the trail — a miss the obstacle test cannot see, because the wrong
// hypothesis sits on open grass. Framework-free.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "trailscope/trail_wedge/wedge_tracker.h"

namespace trailscope::validator {

struct AppearanceCheckOptions {
  trail_wedge::WedgeDetectorOptions wedge;  // the check's own tracker (trail_wedge defaults)
  // The hypothesis agrees when at least this fraction of its pixels lies inside the check's wedge.
  double min_agreement = 0.5;
  // The wedge is widened by this fraction of its width on each side before the comparison: the
  // two need not agree on the verges.
  double margin = 0.15;
  // The hypothesis, fitted with a wedge (trail_wedge::FitWedgeToRegion), is offered to the
  // check's tracker as a candidate each frame: when it scores higher than the tracker's own pick,
  // the tracker takes it, so a search that missed a better wedge is not read as the detector's
  // miss. false: the check's own search alone.
  bool consider_hypothesis = true;
  // The offered hypothesis is also taken when it scores higher than the check's pick without the
  // memory term (trail_wedge::TrackerOptions::candidate_without_memory): a check whose own
  // history locked onto a wrong surface then cannot out-vote a hypothesis with more evidence.
  // false: with the memory term only.
  bool offer_without_memory = true;
  // The check's verdict counts only when its wedge resembles the trail it has followed (the
  // tracker's memory similarity, wedge_score.h) at least this much: a check whose wedge looks
  // unlike the remembered trail has lost the trail (when it leaves the image, the search lands on
  // a trunk), and its disagreement says nothing about the hypothesis. 0: off.
  double min_memory_similarity = 0.5;
  // false: the check's memory learns only from wedges above min_memory_similarity
  // (trail_wedge::TrackerOptions::memory_min_similarity), so that a lost check does not learn the
  // wrong surface; but a check whose first pick was wrong can then never take the trail.
  bool memory_learns_when_lost = true;
  bool IsValid(std::string* why) const;
};

struct AppearanceVerdict {
  // The check found a trail of its own, has not lost it (AppearanceCheckOptions::
  // min_memory_similarity), and the hypothesis is not empty.
  bool judged = false;
  bool lost = false;         // the check's wedge is unlike the trail it remembers
  double agreement = 0;      // hypothesis pixels inside the widened wedge / hypothesis pixels
  bool disagrees = false;    // judged and agreement < min_agreement
  trail_wedge::Wedge wedge;  // the check's wedge, working pixels
  // Scores without the memory term (trail_wedge::WedgeResult::evidence): the check's wedge and,
  // when offered, the hypothesis's refined wedge (hypothesis_taken: it became the check's wedge).
  trail_wedge::WedgeScore score;  // the check's wedge's
  double evidence = 0, hypothesis_evidence = 0;
  bool hypothesis_offered = false, hypothesis_taken = false;
  // The check's own trail region, drawn as the detector draws its region (the wedge options'
  // RegionOptions) at the hypothesis's size; empty when not judged.
  cv::Mat region;
};

class AppearanceCheck {
 public:
  // Throws std::invalid_argument on invalid options.
  AppearanceCheck(const AppearanceCheckOptions& options, uint64_t seed);

  // `bgr`: the frame (CV_8UC3); `hypothesis`: CV_8U, any size, nonzero = the detector's trail
  // region; `obstacles`: CV_8U obstacle mask or empty; `horizon_row`: the ground plane's horizon
  // in the frame's rows, or NaN (WedgeTracker::Track). Call once per frame, in order.
  AppearanceVerdict Judge(const cv::Mat& bgr, const cv::Mat& hypothesis, const cv::Mat& obstacles,
                          double horizon_row = trail_wedge::WedgeTracker::kNoHorizon);

 private:
  AppearanceCheckOptions options_;
  trail_wedge::WedgeTracker tracker_;
  trail_wedge::FeatureImage features_;
};

}  // namespace trailscope::validator
