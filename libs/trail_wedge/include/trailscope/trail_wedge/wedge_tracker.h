// Finds the trail wedge in each frame and follows it from frame to frame.
//
// First frame: a broad random search over apex and bottom edge, the best few distinct wedges
// refined by coordinate ascent, the best kept. Then each frame: wedges sampled around the last one
// (the trail moves little between frames) and a smaller global sample (so a wrong lock can be
// left), both refined; the global winner replaces the local one only when it scores
// switch_margin times better. The interior's appearance is remembered (a slow running mean), and
// resemblance to it is part of the score (wedge_score.h), which keeps the wedge on the same
// surface through distractors. All randomness from the seed: same frames, same seed, same wedges.
#pragma once

#include <cstdint>
#include <limits>
#include <opencv2/core.hpp>
#include <random>
#include <string>

#include "trailscope/trail_wedge/feature_image.h"
#include "trailscope/trail_wedge/wedge.h"
#include "trailscope/trail_wedge/wedge_score.h"

namespace trailscope::trail_wedge {

struct TrackerOptions {
  int initial_samples = 3000;  // random wedges on the first frame (and after a loss)
  int initial_refined = 6;     // the best distinct ones refined
  int local_samples = 120;     // per frame, around the last wedge
  int global_samples = 80;     // per frame, anywhere
  double switch_margin = 1.15;
  // Local sampling spread, as fractions of the working width (u) and height (v).
  double local_spread_u = 0.05, local_spread_v = 0.04;
  int refine_levels = 3;
  // The apex lies at most this fraction of the height down the image: a trail seen from a drone
  // flying along it reaches far ahead, and short wedges low in the image fit any patch of ground.
  double max_apex = 0.55;
  // The bottom edge's centre lies at most this fraction of the width outside the image: a wedge
  // mostly outside shows one flank only and can pass a verge off as a trail.
  double centre_outside = 0.1;  // coordinate ascent: step halvings
  double memory_rate = 0.05;    // AppearanceMemory blend per frame
  // Once the memory exists, it learns only from a pick whose similarity to it is at least this: a
  // pick unlike the remembered trail is the trail lost, and learning it would make the wrong
  // surface the trail. 0: every pick.
  double memory_min_similarity = 0;
  // With a ground plane (3-D), the apex lies at most this fraction of the ground's image height
  // (horizon to bottom row) below the horizon, instead of max_apex: the trail on the ground reaches
  // far ahead, so its wedge rises towards the horizon, and a short wedge low in the image is a
  // patch of grass between a trail edge and a bush. 0: max_apex alone, with or without a horizon.
  double apex_below_horizon = 0.35;
  // A wedge scoring below this is no trail (TrackResult::valid false); the search starts afresh
  // on the next frame.
  double min_score = 0.15;
  // A candidate offered to Track is also taken when it scores higher than this frame's pick
  // without the memory term: the memory is this tracker's own history, and a pick that wins only
  // by resembling it is one history against another, not better evidence.
  bool candidate_without_memory = false;
  bool IsValid(std::string* why) const;
};

struct WedgeDetectorOptions {
  FeatureOptions features;
  ScoreOptions score;
  TrackerOptions tracker;
  RegionOptions region;
  bool IsValid(std::string* why) const;
};

struct WedgeResult {
  bool valid = false;
  std::string reason;  // why not valid
  Wedge wedge;         // working pixels
  WedgeScore score;
  bool searched_globally = false;  // a full search was run (first frame, after a loss, a switch)
  int evaluations = 0;             // wedges scored this frame
  // When a candidate was offered, without the memory term: this frame's pick and the refined
  // candidate (candidate_taken: it became the pick). 0 otherwise.
  double evidence = 0;
  bool candidate_offered = false, candidate_taken = false;
  double candidate_score = 0, candidate_evidence = 0;
};

class WedgeTracker {
 public:
  // Throws std::invalid_argument on invalid options.
  WedgeTracker(const WedgeDetectorOptions& options, uint64_t seed);

  // `features` computed with options.features for this frame. `horizon_row`: the ground plane's
  // horizon in the input frame's rows (may lie outside it; NaN: no ground plane this frame).
  // `candidate` (may be null): a wedge from elsewhere, in working pixels (the validator offers
  // the detector's hypothesis); it is refined and replaces this frame's pick when it scores
  // higher (with or without the memory term: TrackerOptions::candidate_without_memory), so a
  // search that missed a better wedge does not keep the worse one.
  WedgeResult Track(const FeatureImage& features, double horizon_row = kNoHorizon,
                    const Wedge* candidate = nullptr);
  static constexpr double kNoHorizon = std::numeric_limits<double>::quiet_NaN();
  void Reset(uint64_t seed);

  const AppearanceMemory& memory() const { return memory_; }
  const WedgeDetectorOptions& options() const { return options_; }

 private:
  struct Candidate {
    Wedge wedge;
    double score = -1;
  };
  double Score(const FeatureImage& f, const Wedge& w, WedgeScore* out = nullptr);
  double Evidence(const FeatureImage& f, const Wedge& w);  // the score without the memory term
  Wedge Clamp(const Wedge& w, int width, int height) const;
  Wedge RandomWedge(int width, int height);
  Candidate Refine(const FeatureImage& f, Candidate c);
  Candidate GlobalSearch(const FeatureImage& f, int samples, int refined);

  WedgeDetectorOptions options_;
  std::mt19937_64 rng_;
  AppearanceMemory memory_;
  bool tracking_ = false;
  Wedge last_;
  double apex_limit_ = 0;  // this frame's lowest apex row, working pixels
  int evaluations_ = 0;
};

}  // namespace trailscope::trail_wedge
