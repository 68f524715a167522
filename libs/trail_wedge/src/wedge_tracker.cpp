#include "trailscope/trail_wedge/wedge_tracker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace trailscope::trail_wedge {
namespace {
// The highest apex searched, as a fraction of the height above the image's top row (negative):
// the lower bound of every apex limit, the horizon's included.
constexpr double kHighestApex = -0.3;
}  // namespace

bool TrackerOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (initial_samples < 1) return fail("initial_samples must be >= 1");
  if (initial_refined < 1) return fail("initial_refined must be >= 1");
  if (local_samples < 0 || global_samples < 0) return fail("local/global samples must be >= 0");
  if (switch_margin < 1) return fail("switch_margin must be >= 1");
  if (local_spread_u <= 0 || local_spread_v <= 0) return fail("local spreads must be > 0");
  if (refine_levels < 0 || refine_levels > 10) return fail("refine_levels must be in 0..10");
  if (memory_rate < 0 || memory_rate > 1) return fail("memory_rate must be in [0, 1]");
  if (memory_min_similarity < 0 || memory_min_similarity > 1)
    return fail("memory_min_similarity must be in [0, 1]");
  if (min_score < 0) return fail("min_score must be >= 0");
  if (centre_outside < 0 || centre_outside > 2) return fail("centre_outside must be in [0, 2]");
  if (max_apex < 0 || max_apex > 0.9) return fail("max_apex must be in [0, 0.9]");
  if (!(apex_below_horizon >= 0 && apex_below_horizon <= 1))
    return fail("apex_below_horizon must be in [0, 1]");
  return true;
}

bool WedgeDetectorOptions::IsValid(std::string* why) const {
  return features.IsValid(why) && score.IsValid(why) && tracker.IsValid(why) && region.IsValid(why);
}

WedgeTracker::WedgeTracker(const WedgeDetectorOptions& options, uint64_t seed)
    : options_(options), rng_(seed) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument("trail_wedge: " + why);
}

void WedgeTracker::Reset(uint64_t seed) {
  rng_.seed(seed);
  memory_ = AppearanceMemory();
  tracking_ = false;
}

double WedgeTracker::Score(const FeatureImage& f, const Wedge& w, WedgeScore* out) {
  ++evaluations_;
  WedgeScore s = ScoreWedge(f, w, options_.score, &memory_);
  if (out) *out = s;
  return s.total;
}

double WedgeTracker::Evidence(const FeatureImage& f, const Wedge& w) {
  ++evaluations_;
  return ScoreWedge(f, w, options_.score, nullptr).total;
}

// The search space: apex anywhere across the image and from a third of the height above it to
// 80% down; the bottom edge's centre up to half a width outside the image, its width from a tenth
// to twice the image width (a near trail fills the bottom row and more).
Wedge WedgeTracker::Clamp(const Wedge& w, int width, int height) const {
  Wedge c = w;
  c.apex_u = std::clamp(c.apex_u, -0.25 * width, 1.25 * width);
  c.apex_v = std::clamp(c.apex_v, kHighestApex * height, apex_limit_);
  const double outside = options_.tracker.centre_outside * width;
  double centre = std::clamp(c.BottomCentre(), -outside, width + outside);
  double bw = std::clamp(c.BottomWidth(), 0.1 * width, 2.0 * width);
  c.bottom_left = centre - 0.5 * bw, c.bottom_right = centre + 0.5 * bw;
  return c;
}

Wedge WedgeTracker::RandomWedge(int width, int height) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Wedge w;
  w.apex_u = width * (-0.1 + 1.2 * unit(rng_));
  w.apex_v = -0.2 * height + (apex_limit_ + 0.2 * height) * unit(rng_);
  const double outside = options_.tracker.centre_outside;
  const double centre = width * (-outside + (1 + 2 * outside) * unit(rng_));
  const double bw = width * (0.15 + 1.35 * unit(rng_));
  w.bottom_left = centre - 0.5 * bw, w.bottom_right = centre + 0.5 * bw;
  return Clamp(w, width, height);
}

WedgeTracker::Candidate WedgeTracker::Refine(const FeatureImage& f, Candidate c) {
  const int width = f.width(), height = f.height();
  // Steps of the four parameters: apex u, apex v, bottom centre, bottom width.
  double step[4] = {0.04 * width, 0.04 * height, 0.06 * width, 0.08 * width};
  auto apply = [&](const Wedge& w, int k, double d) {
    Wedge n = w;
    const double centre = w.BottomCentre(), bw = w.BottomWidth();
    switch (k) {
      case 0:
        n.apex_u += d;
        break;
      case 1:
        n.apex_v += d;
        break;
      case 2:
        n.bottom_left = centre + d - 0.5 * bw, n.bottom_right = centre + d + 0.5 * bw;
        break;
      default:
        n.bottom_left = centre - 0.5 * (bw + d), n.bottom_right = centre + 0.5 * (bw + d);
    }
    return Clamp(n, width, height);
  };
  for (int level = 0; level <= options_.tracker.refine_levels; ++level) {
    for (int pass = 0; pass < 3; ++pass) {
      bool improved = false;
      for (int k = 0; k < 4; ++k)
        for (double sign : {1.0, -1.0}) {
          const Wedge n = apply(c.wedge, k, sign * step[k]);
          const double s = Score(f, n);
          if (s > c.score) c.wedge = n, c.score = s, improved = true;
        }
      if (!improved) break;
    }
    for (double& s : step) s *= 0.5;
  }
  return c;
}

WedgeTracker::Candidate WedgeTracker::GlobalSearch(const FeatureImage& f, int samples,
                                                   int refined) {
  std::vector<Candidate> all(samples);
  for (auto& c : all) c.wedge = RandomWedge(f.width(), f.height()), c.score = Score(f, c.wedge);
  std::sort(all.begin(), all.end(),
            [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  // The best `refined` candidates that differ from each other (apex or bottom centre at least a
  // tenth of the width apart), so the refinement does not climb one hill several times.
  std::vector<Candidate> seeds;
  const double apart = 0.1 * f.width();
  for (const auto& c : all) {
    if (static_cast<int>(seeds.size()) >= refined) break;
    const bool distinct = std::none_of(seeds.begin(), seeds.end(), [&](const Candidate& s) {
      return std::abs(s.wedge.apex_u - c.wedge.apex_u) < apart &&
             std::abs(s.wedge.BottomCentre() - c.wedge.BottomCentre()) < apart &&
             std::abs(s.wedge.BottomWidth() - c.wedge.BottomWidth()) < apart;
    });
    if (distinct) seeds.push_back(c);
  }
  Candidate best;
  for (const auto& s : seeds) {
    const Candidate r = Refine(f, s);
    if (r.score > best.score) best = r;
  }
  return best;
}

WedgeResult WedgeTracker::Track(const FeatureImage& f, double horizon_row, const Wedge* candidate) {
  const TrackerOptions& o = options_.tracker;
  apex_limit_ = o.max_apex * f.height();
  if (o.apex_below_horizon > 0 && std::isfinite(horizon_row) && f.image_size().height > 0) {
    // The horizon in working rows; a horizon below the bottom row is no ground ahead: no limit
    // from it.
    const double horizon = horizon_row * f.height() / f.image_size().height;
    if (horizon < f.height())
      apex_limit_ = std::max(kHighestApex * f.height(),
                             horizon + o.apex_below_horizon * (f.height() - horizon));
  }
  evaluations_ = 0;
  WedgeResult result;
  Candidate best;
  if (!tracking_) {
    best = GlobalSearch(f, o.initial_samples, o.initial_refined);
    result.searched_globally = true;
  } else {
    // Around the last wedge.
    std::normal_distribution<double> gauss(0.0, 1.0);
    const double su = o.local_spread_u * f.width(), sv = o.local_spread_v * f.height();
    Candidate local{last_, Score(f, last_)};
    for (int i = 0; i < o.local_samples; ++i) {
      Wedge w = last_;
      w.apex_u += su * gauss(rng_);
      w.apex_v += sv * gauss(rng_);
      const double dc = 1.5 * su * gauss(rng_), dw = 1.5 * su * gauss(rng_);
      w.bottom_left += dc - 0.5 * dw, w.bottom_right += dc + 0.5 * dw;
      w = Clamp(w, f.width(), f.height());
      const double s = Score(f, w);
      if (s > local.score) local = {w, s};
    }
    local = Refine(f, local);
    best = local;
    if (o.global_samples > 0) {
      const Candidate global = GlobalSearch(f, o.global_samples, 1);
      if (global.score > o.switch_margin * local.score) {
        best = global;
        result.searched_globally = true;
      }
    }
  }
  if (candidate) {
    const Wedge c = Clamp(*candidate, f.width(), f.height());
    const Candidate offered = Refine(f, {c, Score(f, c)});
    const double offered_evidence = Evidence(f, offered.wedge);
    const double pick_evidence = Evidence(f, best.wedge);
    result.candidate_offered = true;
    result.candidate_score = offered.score, result.candidate_evidence = offered_evidence;
    result.candidate_taken = offered.score > best.score ||
                             (o.candidate_without_memory && offered_evidence > pick_evidence);
    if (result.candidate_taken) best = offered;
    result.evidence = result.candidate_taken ? offered_evidence : pick_evidence;
  }
  result.wedge = best.wedge;
  Score(f, best.wedge, &result.score);
  result.evaluations = evaluations_;
  result.valid = result.score.total >= o.min_score;
  if (!result.valid) {
    result.reason = "no wedge scores above min_score";
    tracking_ = false;
    return result;
  }
  tracking_ = true;
  last_ = best.wedge;
  if (!memory_.valid || result.score.memory_similarity >= o.memory_min_similarity)
    memory_.Blend(result.score.interior, o.memory_rate);
  return result;
}

}  // namespace trailscope::trail_wedge
