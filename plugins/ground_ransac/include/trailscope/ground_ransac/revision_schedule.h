// Which keyframe revisions ground_ransac segments, and when each keyframe was taken.
//
// A depth source revises its keyframes (depth_lsd: every depth update and every pose-graph move),
// far more often than the ground changes. Segmenting every revision would cost a full pass
// (voxel grid, outliers, normals, RANSAC, classification, mask) each time; refreshing the points in
// the accumulator is cheap. So a keyframe is segmented when it is new, when it is final, or when
// it has been revised `segment_every_revisions` times since it was last segmented; otherwise only
// its points are refreshed. Under a realtime clock at most one keyframe is segmented a call: the
// newest that needs it (a call that segmented every keyframe queued behind a slow depth source
// took seconds, and its masks came out late).
//
// The schedule also remembers each segmented keyframe's frame (seq, time), so that a mask
// re-projected from it into a later frame can say which frame its data came from.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace trailscope::ground_ransac {

struct RevisionScheduleOptions {
  int segment_every_revisions = 5;  // >= 1; new and final keyframes are always segmented

  bool IsValid(std::string* why) const;
};

// One keyframe revision as the schedule sees it.
struct KeyframeRevision {
  int64_t id = 0;
  int revision = 0;
  bool final = false;
};

class RevisionSchedule {
 public:
  // Throws std::invalid_argument when the options are not valid.
  explicit RevisionSchedule(const RevisionScheduleOptions& options);

  // True when this revision should be segmented (new, final, or revised enough since last time).
  bool NeedsSegmentation(const KeyframeRevision& k) const;

  // Of `keyframes` (in increasing id), the id of the one a realtime call segments: the newest
  // that needs segmentation; nullopt when none does.
  std::optional<int64_t> NewestNeedingSegmentation(
      const std::vector<KeyframeRevision>& keyframes) const;

  // Records that revision k was segmented; the keyframe was taken at frame (seq, t_ns).
  void MarkSegmented(const KeyframeRevision& k, int64_t seq, int64_t t_ns);

  // The frame (seq, t_ns) of a segmented keyframe; nullopt for one never segmented.
  std::optional<std::pair<int64_t, int64_t>> KeyframeFrame(int64_t id) const;

 private:
  RevisionScheduleOptions options_;
  std::map<int64_t, int> segmented_revision_;              // id -> revision last segmented
  std::map<int64_t, std::pair<int64_t, int64_t>> frames_;  // id -> (seq, t_ns)
};

}  // namespace trailscope::ground_ransac
