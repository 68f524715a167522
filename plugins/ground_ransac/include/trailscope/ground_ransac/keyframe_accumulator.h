// The accumulated cloud of the last n keyframes (paper eq. A_i = P_{i−n} ∪ … ∪ P_i; conventions.md:
// the latest revision of each keyframe, a new revision replaces the old one).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "trailscope/ground_ransac/geometry.h"

namespace trailscope::ground_ransac {

struct AccumulatorOptions {
  // Keyframes whose clouds form the union (algorithms.md: n = 10, the paper's "ten point clouds").
  int keyframes_in_union = 10;
  // Keyframes remembered (algorithms.md: ring buffer of 15). The extra slots keep slightly older
  // keyframes so that a late revision of one of them (LSD-SLAM re-optimises its graph) is not lost
  // and so the union can fall back on them if newer keyframes arrive with no usable depth.
  int ring_capacity = 15;

  bool IsValid(std::string* error) const;
};

enum class InsertOutcome {
  kAdded,                 // a new keyframe id
  kReplaced,              // same id, revision >= the stored one: points and pose replaced
  kIgnoredOlderRevision,  // same id, revision < the stored one
  kIgnoredEvicted,        // id older than every keyframe in a full ring
};
const char* ToString(InsertOutcome outcome);

class KeyframeAccumulator {
 public:
  struct Entry {
    int64_t id = 0;
    int revision = 0;
    Similarity3 T_world_cam;
    std::vector<Eigen::Vector3f> points_cam;  // in the keyframe's own camera frame
  };

  explicit KeyframeAccumulator(const AccumulatorOptions& options);  // throws on invalid options

  InsertOutcome Insert(int64_t id, int revision, const Similarity3& T_world_cam,
                       std::vector<Eigen::Vector3f> points_cam);

  // The union of the `keyframes_in_union` newest keyframes (by id) moved into the camera frame
  // given by T_world_cam: X = T_world_cam⁻¹ · T_world_cam(i) · X_i. `ids_used` (optional) receives
  // the ids that contributed, oldest first.
  std::vector<Eigen::Vector3f> UnionInCamera(const Similarity3& T_world_cam,
                                             std::vector<int64_t>* ids_used = nullptr) const;
  // The same into `out` (cleared; its capacity is reused from one keyframe to the next).
  void UnionInCamera(const Similarity3& T_world_cam, std::vector<Eigen::Vector3f>* out,
                     std::vector<int64_t>* ids_used = nullptr) const;

  // Entries sorted by increasing id.
  const std::deque<Entry>& entries() const { return entries_; }
  const Entry* Find(int64_t id) const;
  void Clear() { entries_.clear(); }

 private:
  AccumulatorOptions options_;
  std::deque<Entry> entries_;
};

}  // namespace trailscope::ground_ransac
