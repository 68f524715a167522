#include "trailscope/eval/json_table_writer.h"

#include <fstream>
#include <stdexcept>

namespace trailscope::eval {

void WriteJsonTable(records::JsonWriter& w, const Table& table) {
  const FlatTable flat = Flatten(table);
  w.BeginObject();
  w.Key("title").String(table.title);
  w.Key("columns").BeginArray();
  for (const std::string& c : flat.columns) w.String(c);
  w.EndArray();
  w.Key("rows").BeginArray();
  for (const auto& row : flat.rows) {
    w.BeginObject();
    for (size_t i = 0; i < row.size(); ++i) {
      w.Key(flat.columns[i]);
      const FlatTable::Value& v = row[i];
      switch (v.kind) {
        case FlatTable::Value::Kind::kNull:
          w.Null();
          break;
        case FlatTable::Value::Kind::kText:
          w.String(v.text);
          break;
        case FlatTable::Value::Kind::kInteger:
          w.Int(v.integer);
          break;
        case FlatTable::Value::Kind::kNumber:
          w.Double(v.number);
          break;
      }
    }
    w.EndObject();
  }
  w.EndArray();
  w.EndObject();
}

void WriteJsonTableFile(const std::string& path, const Table& table) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  records::JsonWriterOptions options;
  options.indent = 2;
  records::JsonWriter w(out, options);
  WriteJsonTable(w, table);
  out << '\n';
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace trailscope::eval
