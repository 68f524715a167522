#include "trailscope/validator/appearance_check.h"

#include <stdexcept>

namespace trailscope::validator {

bool AppearanceCheckOptions::IsValid(std::string* why) const {
  if (min_agreement < 0 || min_agreement > 1) {
    if (why) *why = "appearance min_agreement must be in [0, 1]";
    return false;
  }
  if (!(min_memory_similarity >= 0 && min_memory_similarity <= 1)) {
    if (why) *why = "appearance min_memory_similarity must be in [0, 1]";
    return false;
  }
  if (margin < 0 || margin > 2) {
    if (why) *why = "appearance margin must be in [0, 2]";
    return false;
  }
  return wedge.IsValid(why);
}

namespace {
const AppearanceCheckOptions& Checked(const AppearanceCheckOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("appearance check: " + why);
  return o;
}

// The check's tracker: trail_wedge's options with the check's rules for offered candidates and
// the memory.
trail_wedge::WedgeDetectorOptions CheckTrackerOptions(const AppearanceCheckOptions& o) {
  trail_wedge::WedgeDetectorOptions w = o.wedge;
  w.tracker.candidate_without_memory = o.offer_without_memory;
  w.tracker.memory_min_similarity = o.memory_learns_when_lost ? 0.0 : o.min_memory_similarity;
  return w;
}
}  // namespace

AppearanceCheck::AppearanceCheck(const AppearanceCheckOptions& options, uint64_t seed)
    : options_(Checked(options)), tracker_(CheckTrackerOptions(options), seed) {}

AppearanceVerdict AppearanceCheck::Judge(const cv::Mat& bgr, const cv::Mat& hypothesis,
                                         const cv::Mat& obstacles, double horizon_row) {
  AppearanceVerdict v;
  features_.Compute(bgr, obstacles, options_.wedge.features);
  const cv::Mat inside_hypothesis = hypothesis.empty() ? cv::Mat() : (hypothesis != 0);
  trail_wedge::Wedge offered;
  const bool offer =
      options_.consider_hypothesis && !inside_hypothesis.empty() &&
      trail_wedge::FitWedgeToRegion(inside_hypothesis, {features_.width(), features_.height()},
                                    options_.wedge.region, &offered);
  const bool remembers = tracker_.memory().valid;
  const trail_wedge::WedgeResult r =
      tracker_.Track(features_, horizon_row, offer ? &offered : nullptr);
  v.wedge = r.wedge, v.score = r.score;
  v.evidence = r.evidence, v.hypothesis_evidence = r.candidate_evidence;
  v.hypothesis_offered = r.candidate_offered, v.hypothesis_taken = r.candidate_taken;
  const int pixels = inside_hypothesis.empty() ? 0 : cv::countNonZero(inside_hypothesis);
  v.lost = remembers && r.score.memory_similarity < options_.min_memory_similarity;
  if (!r.valid || pixels == 0 || v.lost) return v;
  trail_wedge::Wedge wide = r.wedge;
  const double m = options_.margin * r.wedge.BottomWidth();
  wide.bottom_left -= m, wide.bottom_right += m;
  const cv::Mat inside =
      trail_wedge::RasteriseRegion(wide, {features_.width(), features_.height()},
                                   trail_wedge::RegionOptions{1.0, 0.0}, hypothesis.size());
  v.region = trail_wedge::RasteriseRegion(r.wedge, {features_.width(), features_.height()},
                                          options_.wedge.region, hypothesis.size());
  v.judged = true;
  v.agreement = cv::countNonZero(inside & inside_hypothesis) / static_cast<double>(pixels);
  v.disagrees = v.agreement < options_.min_agreement;
  return v;
}

}  // namespace trailscope::validator
