#include "trailscope/eval/trail_success_summary.h"

#include "trailscope/eval/statistics.h"

namespace trailscope::eval {

TrailSuccessSummary SummarizeTrailSuccess(const std::vector<TrailFrameScore>& scores) {
  TrailSuccessSummary s;
  for (const TrailFrameScore& f : scores) {
    ++s.frames;
    if (f.negative) {
      ++s.negative_frames;
      if (f.false_positive) ++s.false_positives;
      continue;
    }
    ++s.positive_frames;
    if (f.hit) ++s.hits;
    if (f.hypothesis_empty) ++s.empty_hypotheses;
    if (f.elongated) ++s.alignment_judged;
    if (f.aligned) ++s.aligned;
    if (f.hit && f.aligned) ++s.hits_aligned;
  }
  s.hit_rate = RatioOrNaN(s.hits, s.positive_frames);
  s.aligned_rate = RatioOrNaN(s.aligned, s.alignment_judged);
  s.false_positive_rate = RatioOrNaN(s.false_positives, s.negative_frames);
  return s;
}

}  // namespace trailscope::eval
