#include "trailscope/eval/csv_table_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "trailscope/records/number_format.h"

namespace trailscope::eval {
namespace {

TEST(CsvTableWriterTest, QuotesAndExactNumbers) {
  Table t;
  t.columns = {"config", "hits", "rate"};
  t.AddRow({TableCell::Text("paper, depth_lsd"), TableCell::Integer(17),
            TableCell::MeanStd(2.0 / 3.0, 0.1, 2)});
  t.AddRow({TableCell::Text("say \"hi\""), TableCell(), TableCell::Number(1e-9)});
  std::ostringstream out;
  WriteCsvTable(out, t);
  EXPECT_EQ(out.str(),
            "config,hits,rate_mean,rate_std\n"
            "\"paper, depth_lsd\",17,0.6666666666666666,0.1\n"
            "\"say \"\"hi\"\"\",,1e-09,\n");
}

TEST(CsvTableWriterTest, FileHoldsTheNumbersGiven) {
  const std::vector<double> values = {0.1, 1.0 / 7.0, -2.5e-7, 123456.789};
  Table t;
  t.columns = {"i", "value"};
  for (size_t i = 0; i < values.size(); ++i) {
    t.AddRow({TableCell::Integer(static_cast<int64_t>(i)), TableCell::Number(values[i], 1)});
  }
  const auto path = std::filesystem::temp_directory_path() /
                    ("trailscope_eval_table_" + std::to_string(::getpid()) + ".csv");
  WriteCsvTableFile(path.string(), t);
  std::ifstream in(path);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "i,value");
  for (size_t i = 0; i < values.size(); ++i) {
    ASSERT_TRUE(std::getline(in, line));
    const size_t comma = line.find(',');
    EXPECT_EQ(line.substr(0, comma), std::to_string(i));
    double back = 0;
    ASSERT_TRUE(records::ParseDouble(line.substr(comma + 1), &back)) << line;
    EXPECT_EQ(back, values[i]);  // exact, despite the 1 display decimal
  }
  EXPECT_FALSE(std::getline(in, line));
  std::filesystem::remove(path);
  EXPECT_THROW(WriteCsvTableFile("/nonexistent/dir/t.csv", t), std::runtime_error);
}

TEST(CsvTableWriterTest, FieldQuoting) {
  EXPECT_EQ(CsvField("plain"), "plain");
  EXPECT_EQ(CsvField("a\nb"), "\"a\nb\"");
  EXPECT_EQ(CsvField(" padded"), "\" padded\"");
  EXPECT_EQ(CsvField(""), "");
}

}  // namespace
}  // namespace trailscope::eval
