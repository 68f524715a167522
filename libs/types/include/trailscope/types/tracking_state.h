// Whether a depth source knows the camera's pose at a frame. The SDK's CameraPose carries it, the
// depth sources' cores return it, frames.jsonl writes its name ("tracking", docs/conventions.md).
#pragma once

#include <optional>
#include <string_view>

namespace trailscope {

enum class TrackingState { kOk, kLost, kInitializing };

// "ok", "lost", "initializing": the names frames.jsonl uses.
inline const char* ToString(TrackingState state) {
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

// The inverse of ToString; any other text gives std::nullopt.
inline std::optional<TrackingState> ParseTrackingState(std::string_view text) {
  if (text == "ok") return TrackingState::kOk;
  if (text == "lost") return TrackingState::kLost;
  if (text == "initializing") return TrackingState::kInitializing;
  return std::nullopt;
}

}  // namespace trailscope
