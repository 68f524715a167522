#include "trailscope/eval/csv_table_writer.h"

#include <fstream>
#include <ostream>
#include <stdexcept>

namespace trailscope::eval {

std::string CsvField(const std::string& text) {
  const bool quote = text.find_first_of(",\"\r\n") != std::string::npos ||
                     (!text.empty() && (text.front() == ' ' || text.back() == ' '));
  if (!quote) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

void WriteCsvTable(std::ostream& out, const Table& table) {
  const FlatTable flat = Flatten(table);
  for (size_t i = 0; i < flat.columns.size(); ++i) {
    out << (i ? "," : "") << CsvField(flat.columns[i]);
  }
  out << '\n';
  for (const auto& row : flat.rows) {
    for (size_t i = 0; i < row.size(); ++i)
      out << (i ? "," : "") << CsvField(FlatValueText(row[i]));
    out << '\n';
  }
}

void WriteCsvTableFile(const std::string& path, const Table& table) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  WriteCsvTable(out, table);
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace trailscope::eval
