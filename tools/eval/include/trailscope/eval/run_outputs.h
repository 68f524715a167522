// All outputs of one `trailscope run` folder, read at once, plus the per-frame columns the
// metrics take (tracking states for the loss count, `compromised` flags for the validator).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "trailscope/eval/run_records.h"
#include "trailscope/eval/tum_trajectory.h"

namespace trailscope::eval {

struct RunOutputs {
  std::string dir;
  std::vector<FrameRecord> frames;                       // frames.jsonl (required)
  std::optional<std::vector<KeyframeRecord>> keyframes;  // keyframes.jsonl, when present
  std::optional<SummaryRecord> summary;                  // summary.json, when present
  std::optional<Trajectory> trajectory;                  // trajectory.txt, when present
  bool has_masks = false;                                // a masks/ folder exists
};

// Reads <dir>/frames.jsonl (a missing one is a ReadError) and whichever of the other files exist;
// a malformed file is a ReadError naming it and the line.
RunOutputs ReadRunOutputs(const std::string& dir);

// frames[i].tracking, for CountTrackingLoss.
std::vector<std::optional<TrackingState>> TrackingStates(const std::vector<FrameRecord>& frames);
// frames[i].validation->status == "compromised" (false without a validation), for the validator.
std::vector<bool> CompromisedFlags(const std::vector<FrameRecord>& frames);

}  // namespace trailscope::eval
