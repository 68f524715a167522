// CSV (RFC 4180) of a report table: a header line with the (flattened, see report_table.h)
// column names, then one line per row, "\n" line ends. Fields containing a comma, a double quote,
// a line break or leading/trailing spaces are quoted, with quotes doubled. Numbers are written
// exactly (shortest round-trip), empty cells and NaN as an empty field.
#pragma once

#include <iosfwd>
#include <string>

#include "trailscope/eval/report_table.h"

namespace trailscope::eval {

void WriteCsvTable(std::ostream& out, const Table& table);
// Throws std::runtime_error naming the file when it cannot be written.
void WriteCsvTableFile(const std::string& path, const Table& table);

// One CSV field, quoted when needed.
std::string CsvField(const std::string& text);

}  // namespace trailscope::eval
