// All outputs of one `trailscope run` folder, read at once, plus the per-frame columns the
// metrics take (tracking states for the loss count, `compromised` flags for the validator).
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "trailscope/records/run_records.h"
#include "trailscope/records/tum_trajectory.h"

namespace trailscope::eval {

struct RunOutputs {
  std::string dir;
  std::vector<records::FrameRecord> frames;                       // frames.jsonl (required)
  std::optional<std::vector<records::KeyframeRecord>> keyframes;  // keyframes.jsonl, when present
  std::optional<records::SummaryRecord> summary;                  // summary.json, when present
  std::optional<records::Trajectory> trajectory;                  // trajectory.txt, when present
  bool has_masks = false;                                         // a masks/ folder exists
};

// Reads <dir>/frames.jsonl (a missing one is a ReadError) and whichever of the other files exist;
// a malformed file is a ReadError naming it and the line.
RunOutputs ReadRunOutputs(const std::string& dir);

// The hypothesis region H of a frame for the trail-success rule: the frame's
// masks/<seq>_trail.png, or an empty cv::Mat ("no hypothesis", a miss) when the frame has no
// `trail` or `trail.valid` is false (conventions.md: valid = a hypothesis exists and its peak is
// above min_peak — a region below that is not a hypothesis). A valid frame whose mask file is
// missing is a ReadError (run with --save-masks).
cv::Mat ReadHypothesisMask(const std::string& run_dir, const records::FrameRecord& frame);

// frames[i].tracking, for CountTrackingLoss.
std::vector<std::optional<TrackingState>> TrackingStates(
    const std::vector<records::FrameRecord>& frames);
// frames[i].validation->status == "compromised" (false without a validation), for the validator.
std::vector<bool> CompromisedFlags(const std::vector<records::FrameRecord>& frames);

}  // namespace trailscope::eval
