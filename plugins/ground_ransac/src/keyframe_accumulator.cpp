#include "trailscope/ground_ransac/keyframe_accumulator.h"

#include <algorithm>
#include <stdexcept>

namespace trailscope::ground_ransac {

bool AccumulatorOptions::IsValid(std::string* error) const {
  if (keyframes_in_union < 1) {
    if (error) *error = "keyframes_in_union must be >= 1";
    return false;
  }
  if (ring_capacity < keyframes_in_union) {
    if (error) *error = "ring_capacity must be >= keyframes_in_union";
    return false;
  }
  return true;
}

const char* ToString(InsertOutcome outcome) {
  switch (outcome) {
    case InsertOutcome::kAdded:
      return "added";
    case InsertOutcome::kReplaced:
      return "replaced";
    case InsertOutcome::kIgnoredOlderRevision:
      return "ignored: older revision";
    case InsertOutcome::kIgnoredEvicted:
      return "ignored: keyframe already evicted";
  }
  return "unknown";
}

KeyframeAccumulator::KeyframeAccumulator(const AccumulatorOptions& options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("AccumulatorOptions: " + error);
}

const KeyframeAccumulator::Entry* KeyframeAccumulator::Find(int64_t id) const {
  auto it = std::lower_bound(entries_.begin(), entries_.end(), id,
                             [](const Entry& e, int64_t key) { return e.id < key; });
  return (it != entries_.end() && it->id == id) ? &*it : nullptr;
}

InsertOutcome KeyframeAccumulator::Insert(int64_t id, int revision, const Similarity3& T_world_cam,
                                          std::vector<Eigen::Vector3f> points_cam) {
  if (std::string why; !T_world_cam.IsValid(&why))
    throw std::invalid_argument("KeyframeAccumulator::Insert: " + why);
  auto it = std::lower_bound(entries_.begin(), entries_.end(), id,
                             [](const Entry& e, int64_t key) { return e.id < key; });
  if (it != entries_.end() && it->id == id) {
    if (revision < it->revision) return InsertOutcome::kIgnoredOlderRevision;
    it->revision = revision;
    it->T_world_cam = T_world_cam;
    it->points_cam = std::move(points_cam);
    return InsertOutcome::kReplaced;
  }
  if (static_cast<int>(entries_.size()) >= options_.ring_capacity && it == entries_.begin())
    return InsertOutcome::kIgnoredEvicted;
  entries_.insert(it, Entry{id, revision, T_world_cam, std::move(points_cam)});
  while (static_cast<int>(entries_.size()) > options_.ring_capacity) entries_.pop_front();
  return InsertOutcome::kAdded;
}

std::vector<Eigen::Vector3f> KeyframeAccumulator::UnionInCamera(
    const Similarity3& T_world_cam, std::vector<int64_t>* ids_used) const {
  std::vector<Eigen::Vector3f> out;
  UnionInCamera(T_world_cam, &out, ids_used);
  return out;
}

void KeyframeAccumulator::UnionInCamera(const Similarity3& T_world_cam,
                                        std::vector<Eigen::Vector3f>* out,
                                        std::vector<int64_t>* ids_used) const {
  if (std::string why; !T_world_cam.IsValid(&why))
    throw std::invalid_argument("KeyframeAccumulator::UnionInCamera: " + why);
  const Similarity3 T_cam_world = T_world_cam.Inverse();
  const size_t first = entries_.size() > static_cast<size_t>(options_.keyframes_in_union)
                           ? entries_.size() - options_.keyframes_in_union
                           : 0;
  size_t total = 0;
  for (size_t i = first; i < entries_.size(); ++i) total += entries_[i].points_cam.size();
  out->clear();
  out->reserve(total);
  if (ids_used) ids_used->clear();
  for (size_t i = first; i < entries_.size(); ++i) {
    const Entry& e = entries_[i];
    if (ids_used) ids_used->push_back(e.id);
    const Similarity3 T = T_cam_world * e.T_world_cam;
    const Eigen::Matrix3f sR = (T.scale * T.rotation).cast<float>();
    const Eigen::Vector3f t = T.translation.cast<float>();
    for (const Eigen::Vector3f& p : e.points_cam) out->push_back(sR * p + t);
  }
}

}  // namespace trailscope::ground_ransac
