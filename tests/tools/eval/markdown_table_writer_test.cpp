#include "trailscope/eval/markdown_table_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace trailscope::eval {
namespace {

TEST(MarkdownTableWriterTest, Table2Layout) {
  Table t;
  t.title = "Trail success (keyframes)";
  t.columns = {"sequence", "keyframes", "original %", "3-D aided %"};
  t.AddRow({TableCell::Text("forest_a"), TableCell::Integer(21), TableCell::MeanStd(61.9, 4.25, 1),
            TableCell::MeanStd(80.95, 2.0, 1)});
  t.AddRow({TableCell::Text("a|b"), TableCell::Integer(5), TableCell(),
            TableCell::Number(std::nan(""), 1)});
  std::ostringstream out;
  WriteMarkdownTable(out, t);
  EXPECT_EQ(out.str(),
            "### Trail success (keyframes)\n\n"
            "| sequence | keyframes | original % | 3-D aided % |\n"
            "| -------- | --------: | ---------: | ----------: |\n"
            "| forest_a |        21 | 61.9 ± 4.2 |  81.0 ± 2.0 |\n"  // 4.25 → 4.2: half to even
            "| a\\|b     |         5 |        n/a |         n/a |\n");
}

}  // namespace
}  // namespace trailscope::eval
