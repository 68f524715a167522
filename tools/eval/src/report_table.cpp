#include "trailscope/eval/report_table.h"

#include <cmath>
#include <set>
#include <stdexcept>

#include "trailscope/records/number_format.h"

namespace trailscope::eval {

TableCell TableCell::Text(std::string text) {
  TableCell c;
  c.kind_ = Kind::kText;
  c.text_ = std::move(text);
  return c;
}

TableCell TableCell::Integer(int64_t value) {
  TableCell c;
  c.kind_ = Kind::kInteger;
  c.integer_ = value;
  return c;
}

TableCell TableCell::Number(double value, int decimals) {
  if (decimals < 0 || decimals > 17) throw std::invalid_argument("TableCell: decimals 0..17");
  TableCell c;
  c.kind_ = Kind::kNumber;
  c.number_ = value;
  c.decimals_ = decimals;
  return c;
}

TableCell TableCell::MeanStd(double mean, double std, int decimals) {
  TableCell c = Number(mean, decimals);
  c.kind_ = Kind::kMeanStd;
  c.std_ = std;
  return c;
}

void Table::AddRow(std::vector<TableCell> row) {
  if (row.size() != columns.size()) {
    throw std::invalid_argument("Table::AddRow: row has " + std::to_string(row.size()) +
                                " cells, the table " + std::to_string(columns.size()) + " columns");
  }
  rows.push_back(std::move(row));
}

namespace {

using Value = FlatTable::Value;

Value NumberValue(double v) {
  Value out;
  if (!std::isfinite(v)) return out;  // null
  out.kind = Value::Kind::kNumber;
  out.number = v;
  return out;
}

}  // namespace

std::string FlatValueText(const FlatTable::Value& value) {
  switch (value.kind) {
    case Value::Kind::kNull:
      return "";
    case Value::Kind::kText:
      return value.text;
    case Value::Kind::kInteger:
      return std::to_string(value.integer);
    case Value::Kind::kNumber:
      return records::FormatShortest(value.number);
  }
  return "";
}

FlatTable Flatten(const Table& table) {
  std::set<std::string> seen;
  for (const std::string& c : table.columns) {
    if (!seen.insert(c).second) throw std::invalid_argument("Table: duplicate column " + c);
  }
  std::vector<bool> split(table.columns.size(), false);
  for (const auto& row : table.rows) {
    if (row.size() != table.columns.size()) {
      throw std::invalid_argument("Table: a row's length differs from the column count");
    }
    for (size_t i = 0; i < row.size(); ++i) {
      if (row[i].kind() == TableCell::Kind::kMeanStd) split[i] = true;
    }
  }
  FlatTable flat;
  for (size_t i = 0; i < table.columns.size(); ++i) {
    if (split[i]) {
      flat.columns.push_back(table.columns[i] + "_mean");
      flat.columns.push_back(table.columns[i] + "_std");
    } else {
      flat.columns.push_back(table.columns[i]);
    }
  }
  for (const auto& row : table.rows) {
    std::vector<Value> values;
    for (size_t i = 0; i < row.size(); ++i) {
      const TableCell& c = row[i];
      Value v;
      switch (c.kind()) {
        case TableCell::Kind::kEmpty:
          break;
        case TableCell::Kind::kText:
          v.kind = Value::Kind::kText;
          v.text = c.text();
          break;
        case TableCell::Kind::kInteger:
          v.kind = Value::Kind::kInteger;
          v.integer = c.integer();
          break;
        case TableCell::Kind::kNumber:
        case TableCell::Kind::kMeanStd:
          v = NumberValue(c.number());
          break;
      }
      values.push_back(v);
      if (split[i]) {
        values.push_back(c.kind() == TableCell::Kind::kMeanStd ? NumberValue(c.std()) : Value());
      }
    }
    flat.rows.push_back(std::move(values));
  }
  return flat;
}

}  // namespace trailscope::eval
