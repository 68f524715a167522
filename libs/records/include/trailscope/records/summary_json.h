// summary.json (docs/conventions.md, "Run outputs"): frames, keyframes, dropped, wall_s and
// per-node timings {calls, mean_ms, p50_ms, p95_ms, max_ms}. The whole file is one JSON object (it
// may span lines); errors name the file and the line.
#pragma once

#include <iosfwd>
#include <string>

#include "trailscope/records/run_records.h"

namespace trailscope::records {

SummaryRecord ReadSummaryJson(const std::string& path);
SummaryRecord ParseSummaryJson(const std::string& text, const std::string& name);

// Pretty-printed (indent 2), nodes in id order, ms with 3 decimals.
void WriteSummaryJson(std::ostream& out, const SummaryRecord& summary);

}  // namespace trailscope::records
