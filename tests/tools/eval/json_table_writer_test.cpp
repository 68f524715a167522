#include "trailscope/eval/json_table_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "trailscope/records/json_syntax.h"

namespace trailscope::eval {
namespace {

TEST(JsonTableWriterTest, RowsAreObjectsWithExactValues) {
  Table t;
  t.title = "Trail success";
  t.columns = {"sequence", "frames", "hit_rate"};
  t.AddRow({TableCell::Text("forest \"A\""), TableCell::Integer(600),
            TableCell::MeanStd(1.0 / 3.0, 0.25)});
  t.AddRow({TableCell::Text("b"), TableCell(), TableCell::Number(std::nan(""))});
  std::ostringstream out;
  records::JsonWriter w(out);
  WriteJsonTable(w, t);
  EXPECT_EQ(out.str(),
            R"({"title":"Trail success","columns":["sequence","frames","hit_rate_mean",)"
            R"("hit_rate_std"],"rows":[{"sequence":"forest \"A\"","frames":600,)"
            R"("hit_rate_mean":0.3333333333333333,"hit_rate_std":0.25},)"
            R"({"sequence":"b","frames":null,"hit_rate_mean":null,"hit_rate_std":null}]})");
}

TEST(JsonTableWriterTest, FileIsValidJson) {
  Table t;
  t.columns = {"x"};
  t.AddRow({TableCell::Number(0.1)});
  const auto path = std::filesystem::temp_directory_path() /
                    ("trailscope_eval_table_" + std::to_string(::getpid()) + ".json");
  WriteJsonTableFile(path.string(), t);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_TRUE(records::CheckJsonSyntax(text.str(), nullptr));
  const YAML::Node n = YAML::Load(text.str());
  EXPECT_EQ(n["rows"][0]["x"].as<double>(), 0.1);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace trailscope::eval
