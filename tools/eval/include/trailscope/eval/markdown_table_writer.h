// Markdown (GitHub pipe table) of a report table, for report.md: an optional "### title" line, a
// header row, an alignment row (numbers right-aligned, text left), one row per table row.
// Numbers show their cell's decimals, mean ± std cells as "0.620 ± 0.050", empty cells and NaN
// as "n/a"; '|' in text is escaped and line breaks become spaces. Columns are padded to a common
// width so the raw file reads as a table too.
#pragma once

#include <iosfwd>

#include "trailscope/eval/report_table.h"

namespace trailscope::eval {

void WriteMarkdownTable(std::ostream& out, const Table& table);

}  // namespace trailscope::eval
