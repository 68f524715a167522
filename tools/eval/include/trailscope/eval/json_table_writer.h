// JSON of a report table: {"title": ..., "columns": [...], "rows": [{column: value, ...}, ...]}
// with the flattened columns of report_table.h; numbers exact, empty cells and NaN as null.
#pragma once

#include <iosfwd>
#include <string>

#include "trailscope/eval/report_table.h"
#include "trailscope/records/json_writer.h"

namespace trailscope::eval {

// Writes the table as one JSON value into `writer` (e.g. as a member of a larger report object).
void WriteJsonTable(records::JsonWriter& writer, const Table& table);
// A whole file, pretty-printed (indent 2). Throws std::runtime_error when it cannot be written.
void WriteJsonTableFile(const std::string& path, const Table& table);

}  // namespace trailscope::eval
