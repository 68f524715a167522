// frames.jsonl: one JSON object a line (docs/conventions.md, "Run outputs"), read and written.
//
// Reading is strict: each line must be valid JSON (CheckJsonSyntax) holding an object with the
// required keys of the right types; blank lines are skipped; unknown keys are ignored (newer
// writers may add some). Every problem throws ReadError naming the file and the line, e.g.
// "run/frames.jsonl:7: 'trail.bbox' must be an array of 4 numbers".
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "trailscope/records/json_writer.h"
#include "trailscope/records/run_records.h"

namespace trailscope::records {

std::vector<FrameRecord> ReadFramesJsonl(const std::string& path);
// `name` stands in for the file name in error messages.
std::vector<FrameRecord> ParseFramesJsonl(std::istream& in, const std::string& name);

// Writes one record as one compact line (with the trailing '\n'), members in docs/conventions.md
// order, absent optionals as null; doubles shortest round-trip. Timings are written with
// `timing_decimals` digits (−1 = shortest).
void WriteFrameRecord(std::ostream& out, const FrameRecord& record, int timing_decimals = 3);

// Writes a pose record as a JSON value ({t, q, s} or null) — shared with keyframes.jsonl.
void WritePoseValue(JsonWriter& writer, const std::optional<Sim3>& pose);

}  // namespace trailscope::records
