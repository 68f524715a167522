#include "trailscope/ground_ransac/revision_schedule.h"

#include <stdexcept>

namespace trailscope::ground_ransac {

bool RevisionScheduleOptions::IsValid(std::string* why) const {
  if (segment_every_revisions >= 1) return true;
  if (why != nullptr)
    *why = "segment_every_revisions must be >= 1 (got " + std::to_string(segment_every_revisions) +
           ")";
  return false;
}

RevisionSchedule::RevisionSchedule(const RevisionScheduleOptions& options) : options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument("RevisionScheduleOptions: " + why);
}

bool RevisionSchedule::NeedsSegmentation(const KeyframeRevision& k) const {
  const auto last = segmented_revision_.find(k.id);
  return last == segmented_revision_.end() || k.final ||
         k.revision - last->second >= options_.segment_every_revisions;
}

std::optional<int64_t> RevisionSchedule::NewestNeedingSegmentation(
    const std::vector<KeyframeRevision>& keyframes) const {
  std::optional<int64_t> newest;
  for (const KeyframeRevision& k : keyframes)
    if (NeedsSegmentation(k)) newest = k.id;
  return newest;
}

void RevisionSchedule::MarkSegmented(const KeyframeRevision& k, int64_t seq, int64_t t_ns) {
  segmented_revision_[k.id] = k.revision;
  frames_[k.id] = {seq, t_ns};
}

std::optional<std::pair<int64_t, int64_t>> RevisionSchedule::KeyframeFrame(int64_t id) const {
  const auto it = frames_.find(id);
  if (it == frames_.end()) return std::nullopt;
  return it->second;
}

}  // namespace trailscope::ground_ransac
