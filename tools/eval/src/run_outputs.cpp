#include "trailscope/eval/run_outputs.h"

#include <filesystem>

#include "trailscope/eval/run_masks.h"
#include "trailscope/records/frames_jsonl.h"
#include "trailscope/records/keyframes_jsonl.h"
#include "trailscope/records/summary_json.h"

namespace trailscope::eval {

RunOutputs ReadRunOutputs(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path root(dir);
  RunOutputs run;
  run.dir = dir;
  run.frames = records::ReadFramesJsonl((root / "frames.jsonl").string());
  if (fs::exists(root / "keyframes.jsonl")) {
    run.keyframes = records::ReadKeyframesJsonl((root / "keyframes.jsonl").string());
  }
  if (fs::exists(root / "summary.json")) {
    run.summary = records::ReadSummaryJson((root / "summary.json").string());
  }
  if (fs::exists(root / "trajectory.txt")) {
    run.trajectory = records::ReadTumTrajectory((root / "trajectory.txt").string());
  }
  run.has_masks = fs::is_directory(root / "masks");
  return run;
}

cv::Mat ReadHypothesisMask(const std::string& run_dir, const records::FrameRecord& frame) {
  if (!frame.trail || !frame.trail->valid) return cv::Mat();
  return ReadMask(TrailMaskPath(run_dir, frame.seq));
}

std::vector<std::optional<TrackingState>> TrackingStates(
    const std::vector<records::FrameRecord>& frames) {
  std::vector<std::optional<TrackingState>> states;
  states.reserve(frames.size());
  for (const records::FrameRecord& f : frames) states.push_back(f.tracking);
  return states;
}

std::vector<bool> CompromisedFlags(const std::vector<records::FrameRecord>& frames) {
  std::vector<bool> flags;
  flags.reserve(frames.size());
  for (const records::FrameRecord& f : frames) {
    flags.push_back(f.validation.has_value() &&
                    f.validation->status == ValidationStatus::kCompromised);
  }
  return flags;
}

}  // namespace trailscope::eval
