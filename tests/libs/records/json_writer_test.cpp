#include "trailscope/records/json_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "json_document.h"
#include "trailscope/records/json_syntax.h"

namespace trailscope::records {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(JsonWriterTest, CompactObjectWithEverything) {
  std::ostringstream out;
  JsonWriter w(out);
  w.BeginObject();
  w.Key("i").Int(-42);
  w.Key("u").Uint(18446744073709551615ull);
  w.Key("d").Double(0.1);
  w.Key("fixed").Double(3.14159, 2);
  w.Key("nan").Double(kNaN);
  w.Key("inf").Double(-std::numeric_limits<double>::infinity(), 3);
  w.Key("neg0").Double(-0.0);
  w.Key("b").Bool(true);
  w.Key("n").Null();
  w.Key("s").String("a\"b\\c\n\t\x01é");
  w.Key("arr").BeginArray().Int(1).BeginArray().EndArray().BeginObject().EndObject().EndArray();
  w.EndObject();
  EXPECT_TRUE(w.Complete());
  EXPECT_EQ(out.str(),
            R"({"i":-42,"u":18446744073709551615,"d":0.1,"fixed":3.14,"nan":null,"inf":null,)"
            R"("neg0":0,"b":true,"n":null,"s":"a\"b\\c\n\t\u0001é","arr":[1,[],{}]})");
  EXPECT_TRUE(CheckJsonSyntax(out.str(), nullptr));
}

TEST(JsonWriterTest, DefaultFixedDecimalsAndIndent) {
  std::ostringstream out;
  JsonWriterOptions o;
  o.float_decimals = 3;
  o.indent = 2;
  JsonWriter w(out, o);
  w.BeginObject().Key("a").Double(1.0 / 3.0).Key("b").BeginArray().Double(2).EndArray();
  w.Key("c").BeginObject().EndObject().EndObject();
  EXPECT_EQ(out.str(), "{\n  \"a\": 0.333,\n  \"b\": [\n    2.000\n  ],\n  \"c\": {}\n}");
  EXPECT_TRUE(CheckJsonSyntax(out.str(), nullptr));
}

TEST(JsonWriterTest, MisuseThrows) {
  std::ostringstream out;
  {
    JsonWriter w(out);
    w.BeginObject();
    EXPECT_THROW(w.Int(1), std::invalid_argument);  // key due
    w.Key("a");
    EXPECT_THROW(w.Key("b"), std::invalid_argument);  // value due
    EXPECT_THROW(w.EndObject(), std::invalid_argument);
    w.Int(1);
    EXPECT_THROW(w.EndArray(), std::invalid_argument);
    w.EndObject();
    EXPECT_THROW(w.BeginObject(), std::invalid_argument);  // second top-level value
  }
  JsonWriter w(out);
  EXPECT_THROW(w.Key("top"), std::invalid_argument);
  EXPECT_THROW(w.Double(1, 18), std::invalid_argument);
  EXPECT_FALSE(w.Complete());
  EXPECT_THROW(JsonWriter(out, JsonWriterOptions{-2, 0}), std::invalid_argument);
}

TEST(JsonWriterTest, RoundTripThroughTheReader) {
  const double values[] = {0.1, -1.5e-300, 6.02214076e23, 1305031453.359684, -0.0, 1.0 / 3.0};
  std::ostringstream out;
  JsonWriter w(out);
  w.BeginObject();
  w.Key("values").BeginArray();
  for (double v : values) w.Double(v);
  w.Double(kNaN);
  w.EndArray();
  w.Key("text").String("quote \" backslash \\ newline \n tab \t ctrl \x1f unicode ü");
  w.Key("t_ns").Int(1305031453359684000);
  w.Key("nested").BeginObject().Key("deep").BeginObject().Key("ok").Bool(false).EndObject();
  w.EndObject().EndObject();

  const internal::JsonSource source{"test.json", 1};
  const internal::JsonObject o(internal::ParseJson(out.str(), source), source, "");
  double back[7];
  o.Numbers("values", back, 7);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(back[i], values[i]) << i;
  EXPECT_TRUE(std::isnan(back[6]));
  EXPECT_EQ(o.String("text"), "quote \" backslash \\ newline \n tab \t ctrl \x1f unicode ü");
  EXPECT_EQ(o.Int("t_ns"), 1305031453359684000);
  EXPECT_FALSE(o.Object("nested").Object("deep").Bool("ok"));
}

}  // namespace
}  // namespace trailscope::records
