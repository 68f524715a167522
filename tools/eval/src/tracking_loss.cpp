#include "trailscope/eval/tracking_loss.h"

#include <algorithm>

namespace trailscope::eval {

std::optional<TrackingState> ParseTrackingState(const std::string& text) {
  if (text == "ok") return TrackingState::kOk;
  if (text == "lost") return TrackingState::kLost;
  if (text == "initializing") return TrackingState::kInitializing;
  return std::nullopt;
}

const char* TrackingStateName(TrackingState state) {
  switch (state) {
    case TrackingState::kOk:
      return "ok";
    case TrackingState::kLost:
      return "lost";
    case TrackingState::kInitializing:
      return "initializing";
  }
  return "?";
}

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
