#include "trailscope/eval/tracking_loss.h"

#include <algorithm>

namespace trailscope::eval {

TrackingLossSummary CountTrackingLoss(const std::vector<std::optional<TrackingState>>& states) {
  TrackingLossSummary s;
  bool in_loss = false;
  int run = 0;
  for (const auto& state : states) {
    ++s.frames;
    if (!state) {
      ++s.unknown_frames;  // does not end or start a run
      continue;
    }
    if (*state == TrackingState::kLost) {
      ++s.lost_frames;
      if (!in_loss) ++s.loss_events;
      in_loss = true;
      s.longest_loss_frames = std::max(s.longest_loss_frames, ++run);
      continue;
    }
    in_loss = false;
    run = 0;
    if (*state == TrackingState::kOk)
      ++s.ok_frames;
    else
      ++s.initializing_frames;
  }
  return s;
}

}  // namespace trailscope::eval
