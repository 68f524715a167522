#include "trailscope/records/json_syntax.h"

#include <gtest/gtest.h>

namespace trailscope::records {
namespace {

TEST(JsonSyntaxTest, AcceptsValidJson) {
  for (const char* ok :
       {R"({})", R"([])", R"({"a":1,"b":[true,false,null],"c":{"d":"e"}})", R"(  -0.5e-3 )",
        R"("\"\\\/\b\f\n\r\t\u00e9")", R"({"n":[-1,0,1e400,2E+2,3.25]})", "\t{\n\"a\" : 1\r\n}\n",
        R"(0)", R"("é")"}) {
    JsonSyntaxError e;
    EXPECT_TRUE(CheckJsonSyntax(ok, &e)) << ok << ": " << e.message;
  }
}

TEST(JsonSyntaxTest, RejectsWhatYamlCppWouldMisread) {
  struct Case {
    const char* text;
    int column;
    const char* message;
  };
  const Case cases[] = {
      {R"({"a":1 "b":2})", 8, "expected ',' or '}' in an object"},
      {R"({"a":})", 6, "unexpected character '}', expected a value"},
      {R"({"a": 1} x)", 10, "unexpected text after the JSON value"},
      {R"({"a":1,"a":2})", 8, "duplicate key \"a\""},
      {"{\"a\":\"x\ty\"}", 8, "control character in a string"},
      {R"({"a":01})", 7, "leading zero in a number"},
      {R"({"a":.5})", 6, "unexpected character '.', expected a value"},
      {R"({"a":1.})", 8, "expected a digit"},
      {R"({"a":"\x"})", 8, "invalid escape in a string"},
      {R"({"a":"\u12g4"})", 8, "invalid \\u escape"},
      {R"({"a":tru})", 6, "invalid literal"},
      {R"({"a":NaN})", 6, "unexpected character 'N', expected a value"},
      {R"({a:1})", 2, "expected a quoted key"},
      {R"([1,2,])", 6, "unexpected character ']', expected a value"},
      {R"({"a":"open)", 11, "unterminated string"},
      {"", 1, "unexpected end of input, expected a value"},
  };
  for (const Case& c : cases) {
    JsonSyntaxError e;
    EXPECT_FALSE(CheckJsonSyntax(c.text, &e)) << c.text;
    EXPECT_EQ(e.line, 1) << c.text;
    EXPECT_EQ(e.column, c.column) << c.text;
    EXPECT_EQ(e.message, c.message) << c.text;
  }
}

TEST(JsonSyntaxTest, ReportsLineOfMultiLineText) {
  JsonSyntaxError e;
  EXPECT_FALSE(CheckJsonSyntax("{\n  \"a\": 1,\n  \"b\": ?\n}", &e));
  EXPECT_EQ(e.line, 3);
  EXPECT_EQ(e.column, 8);
}

TEST(JsonSyntaxTest, DepthLimitAndDuplicateOption) {
  std::string deep(100, '[');
  deep += std::string(100, ']');
  JsonSyntaxError e;
  EXPECT_FALSE(CheckJsonSyntax(deep, &e));
  JsonSyntaxOptions o;
  o.max_depth = 200;
  EXPECT_TRUE(CheckJsonSyntax(deep, &e, o));
  o.reject_duplicate_keys = false;
  EXPECT_TRUE(CheckJsonSyntax(R"({"a":1,"a":2})", nullptr, o));
}

}  // namespace
}  // namespace trailscope::records
