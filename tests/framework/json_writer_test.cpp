#include <trailscope/json_writer.h>

#include <gtest/gtest.h>

#include <cmath>

using trailscope::JsonWriter;

TEST(JsonWriter, NestedObjectsArraysAndEscapes) {
  JsonWriter w;
  w.begin_object().key("a").value(int64_t{1}).key("b").array({1.5, -2e-7});
  w.key("s").value("q\"\\\n\x01").key("n").null().key("o").begin_object().key("t").value(true).end_object();
  w.end_object();
  EXPECT_EQ(w.str(), R"({"a":1,"b":[1.5,-2e-07],"s":"q\"\\\n\u0001","n":null,"o":{"t":true}})");
}

TEST(JsonWriter, NonFiniteNumbersBecomeNull) {
  JsonWriter w;
  w.array({NAN, INFINITY, 0.25});
  EXPECT_EQ(w.str(), "[null,null,0.25]");
}
