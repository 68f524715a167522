// Complete runs for --resume (run_completeness.h).
#include "trailscope/eval/run_completeness.h"

#include <filesystem>

#include "trailscope/records/frames_jsonl.h"
#include "trailscope/records/summary_json.h"

namespace trailscope::eval {

namespace fs = std::filesystem;

std::string WhyRunIncomplete(const std::string& run_dir, int frames) {
  const fs::path dir(run_dir);
  if (!fs::is_directory(dir)) return "no run folder";
  if (!fs::exists(dir / "summary.json")) return "no summary.json";
  try {
    const records::SummaryRecord summary =
        records::ReadSummaryJson((dir / "summary.json").string());
    if (!summary.ok) return "summary.json says ok: false";
    if (!fs::exists(dir / "frames.jsonl")) return "no frames.jsonl";
    const size_t n = records::ReadFramesJsonl((dir / "frames.jsonl").string()).size();
    if (n < static_cast<size_t>(frames))
      return "frames.jsonl has " + std::to_string(n) + " of " + std::to_string(frames) + " frames";
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace trailscope::eval
