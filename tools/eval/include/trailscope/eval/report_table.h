// A report table: named columns and rows of typed cells, written as CSV, JSON or markdown by
// csv_table_writer.h, json_table_writer.h and markdown_table_writer.h.
//
// Cells are text, integers, numbers (double) or mean ± std pairs, or empty. CSV and JSON keep every
// number exactly (shortest round-trip text); markdown rounds to the cell's display decimals.
// A column that holds a mean ± std cell in any row is written to CSV and JSON as two columns,
// `<name>_mean` and `<name>_std`. Empty cells and NaN numbers are an empty CSV field, JSON null and
// "n/a" in markdown.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace trailscope::eval {

class TableCell {
 public:
  enum class Kind { kEmpty, kText, kInteger, kNumber, kMeanStd };

  TableCell() = default;  // empty
  static TableCell Text(std::string text);
  static TableCell Integer(int64_t value);
  // `decimals`: digits shown in markdown (CSV/JSON keep the full value).
  static TableCell Number(double value, int decimals = 3);
  static TableCell MeanStd(double mean, double std, int decimals = 3);

  Kind kind() const { return kind_; }
  const std::string& text() const { return text_; }
  int64_t integer() const { return integer_; }
  double number() const { return number_; }  // the number, or the mean
  double std() const { return std_; }
  int decimals() const { return decimals_; }

 private:
  Kind kind_ = Kind::kEmpty;
  std::string text_;
  int64_t integer_ = 0;
  double number_ = 0.0;
  double std_ = 0.0;
  int decimals_ = 3;
};

struct Table {
  std::string title;                 // markdown heading / JSON "title"; may be empty
  std::vector<std::string> columns;  // names, unique
  std::vector<std::vector<TableCell>> rows;

  // Appends a row; throws std::invalid_argument when its length differs from columns.size().
  void AddRow(std::vector<TableCell> row);
};

// A flat view of a table for CSV and JSON: mean ± std columns split in two, every value typed.
struct FlatTable {
  struct Value {
    enum class Kind { kNull, kText, kInteger, kNumber } kind = Kind::kNull;
    std::string text;
    int64_t integer = 0;
    double number = 0.0;  // finite (a NaN number becomes kNull)
  };
  std::vector<std::string> columns;
  std::vector<std::vector<Value>> rows;
};
// Throws std::invalid_argument for duplicate column names or ragged rows.
FlatTable Flatten(const Table& table);

// The exact text of a flat value: shortest round-trip for numbers, "" for null.
std::string FlatValueText(const FlatTable::Value& value);

}  // namespace trailscope::eval
