#include "trailscope/eval/markdown_table_writer.h"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <stdexcept>

#include "trailscope/records/number_format.h"

namespace trailscope::eval {
namespace {

constexpr char kNotAvailable[] = "n/a";

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n' || c == '\r')
      out += ' ';
    else
      out += c;
  }
  return out;
}

std::string Number(double v, int decimals) {
  return std::isfinite(v) ? records::FormatFixed(v, decimals) : kNotAvailable;
}

std::string CellText(const TableCell& c) {
  switch (c.kind()) {
    case TableCell::Kind::kEmpty:
      return kNotAvailable;
    case TableCell::Kind::kText:
      return Escape(c.text());
    case TableCell::Kind::kInteger:
      return std::to_string(c.integer());
    case TableCell::Kind::kNumber:
      return Number(c.number(), c.decimals());
    case TableCell::Kind::kMeanStd:
      if (!std::isfinite(c.number())) return kNotAvailable;
      return Number(c.number(), c.decimals()) + " ± " + Number(c.std(), c.decimals());
  }
  return kNotAvailable;
}

bool IsNumeric(TableCell::Kind k) {
  return k == TableCell::Kind::kInteger || k == TableCell::Kind::kNumber ||
         k == TableCell::Kind::kMeanStd;
}

// Display width in code points (UTF-8 continuation bytes do not count), for padding.
size_t Width(const std::string& s) {
  return static_cast<size_t>(std::count_if(
      s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

std::string Pad(const std::string& s, size_t width, bool right) {
  const std::string fill(width > Width(s) ? width - Width(s) : 0, ' ');
  return right ? fill + s : s + fill;
}

}  // namespace

void WriteMarkdownTable(std::ostream& out, const Table& table) {
  const size_t n = table.columns.size();
  std::vector<std::vector<std::string>> cells;
  std::vector<bool> numeric(n, false);
  std::vector<size_t> width(n, 3);  // the alignment row needs at least "---"
  for (size_t i = 0; i < n; ++i) width[i] = std::max(width[i], Width(Escape(table.columns[i])));
  for (const auto& row : table.rows) {
    if (row.size() != n) throw std::invalid_argument("WriteMarkdownTable: ragged row");
    std::vector<std::string> texts;
    for (size_t i = 0; i < n; ++i) {
      texts.push_back(CellText(row[i]));
      width[i] = std::max(width[i], Width(texts.back()));
      if (IsNumeric(row[i].kind())) numeric[i] = true;
    }
    cells.push_back(std::move(texts));
  }
  if (!table.title.empty()) out << "### " << Escape(table.title) << "\n\n";
  out << '|';
  for (size_t i = 0; i < n; ++i)
    out << ' ' << Pad(Escape(table.columns[i]), width[i], false) << " |";
  out << "\n|";
  for (size_t i = 0; i < n; ++i) {
    out << ' ' << std::string(width[i] - 1, '-') << (numeric[i] ? ':' : '-') << " |";
  }
  out << '\n';
  for (const auto& row : cells) {
    out << '|';
    for (size_t i = 0; i < n; ++i) out << ' ' << Pad(row[i], width[i], numeric[i]) << " |";
    out << '\n';
  }
}

}  // namespace trailscope::eval
