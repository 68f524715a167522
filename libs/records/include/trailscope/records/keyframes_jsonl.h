// keyframes.jsonl: one JSON object per keyframe revision (docs/conventions.md, "Run outputs").
// Same strictness and errors as frames_jsonl.h.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "trailscope/records/run_records.h"

namespace trailscope::records {

std::vector<KeyframeRecord> ReadKeyframesJsonl(const std::string& path);
std::vector<KeyframeRecord> ParseKeyframesJsonl(std::istream& in, const std::string& name);

// One compact line with the trailing '\n'.
void WriteKeyframeRecord(std::ostream& out, const KeyframeRecord& record);

}  // namespace trailscope::records
