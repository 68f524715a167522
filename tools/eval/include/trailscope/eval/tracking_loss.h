// Tracking-loss count from the per-frame `tracking` states of frames.jsonl.
//
// A loss event is a run of consecutive `lost` frames (ignoring frames with no state in between):
// ok ok lost lost ok lost → 2 events, 3 lost frames. A sequence that starts lost counts its first
// run too (the source never got tracking). `initializing` frames are counted but are not losses.
#pragma once

#include <optional>
#include <vector>

#include "trailscope/types/tracking_state.h"

namespace trailscope::eval {

struct TrackingLossSummary {
  int frames = 0;  // all frames, with or without a state
  int ok_frames = 0;
  int lost_frames = 0;
  int initializing_frames = 0;
  int unknown_frames = 0;  // null state (no depth source)
  int loss_events = 0;     // runs of lost frames
  int longest_loss_frames = 0;
};

TrackingLossSummary CountTrackingLoss(const std::vector<std::optional<TrackingState>>& states);

}  // namespace trailscope::eval
