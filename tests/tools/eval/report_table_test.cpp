#include "trailscope/eval/report_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace trailscope::eval {
namespace {

TEST(ReportTableTest, FlattenSplitsMeanStdColumnsAndKeepsTypes) {
  Table t;
  t.columns = {"sequence", "keyframes", "hit_rate"};
  t.AddRow({TableCell::Text("forest"), TableCell::Integer(21), TableCell::MeanStd(0.62, 0.05)});
  t.AddRow({TableCell::Text("photos"), TableCell(), TableCell::Number(0.5)});
  const FlatTable f = Flatten(t);
  EXPECT_EQ(f.columns,
            (std::vector<std::string>{"sequence", "keyframes", "hit_rate_mean", "hit_rate_std"}));
  ASSERT_EQ(f.rows.size(), 2u);
  EXPECT_EQ(f.rows[0][1].kind, FlatTable::Value::Kind::kInteger);
  EXPECT_EQ(f.rows[0][2].number, 0.62);
  EXPECT_EQ(f.rows[0][3].number, 0.05);
  EXPECT_EQ(f.rows[1][1].kind, FlatTable::Value::Kind::kNull);
  EXPECT_EQ(f.rows[1][2].number, 0.5);
  EXPECT_EQ(f.rows[1][3].kind, FlatTable::Value::Kind::kNull);  // a plain number has no std
  EXPECT_EQ(FlatValueText(f.rows[0][2]), "0.62");
}

TEST(ReportTableTest, NanBecomesNullAndBadShapesThrow) {
  Table t;
  t.columns = {"a"};
  t.AddRow({TableCell::Number(std::nan(""))});
  EXPECT_EQ(Flatten(t).rows[0][0].kind, FlatTable::Value::Kind::kNull);
  EXPECT_THROW(t.AddRow({}), std::invalid_argument);
  t.columns = {"a", "a"};
  t.rows.clear();
  EXPECT_THROW(Flatten(t), std::invalid_argument);
  EXPECT_THROW(TableCell::Number(1, 18), std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::eval
