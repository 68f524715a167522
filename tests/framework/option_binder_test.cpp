#include <gtest/gtest.h>
#include <trailscope/option_binder.h>

using namespace trailscope;

namespace {

enum class Mode { kA, kB };
struct Inner {
  double tau = 0.03;
};
struct Opts {
  Inner field;
  int agents = 20;
  bool clip = false;
  Mode mode = Mode::kB;
  // The core's own rule, in its own field names.
  bool IsValid(std::string* why) const {
    if (field.tau >= 0.9) return *why = "field.tau must be < 0.9", false;
    if (clip && agents > 100) return *why = "clip needs at most 100 agents", false;
    return true;
  }
};

OptionBinder<Opts> make() {
  OptionBinder<Opts> b;
  b.real(
      "tau", [](Opts& o) -> double& { return o.field.tau; }, 0.0, 1.0, "time constant");
  b.integer(
      "agents", [](Opts& o) -> int& { return o.agents; }, 1, 1000, "per map");
  b.flag(
      "clip", [](Opts& o) -> bool& { return o.clip; }, "clip the field");
  b.choice(
      "mode", [](Opts& o) -> Mode& { return o.mode; },
      std::vector<std::pair<std::string, Mode>>{{"a", Mode::kA}, {"b", Mode::kB}}, "mode");
  return b;
}

TEST(OptionBinder, DefaultsComeFromTheOptionsStruct) {
  NodeContract c;
  c.name = "x";
  make().declare(&c);
  ASSERT_EQ(c.params.size(), 4u);
  EXPECT_DOUBLE_EQ(std::get<double>(c.find_param("tau")->default_value), 0.03);
  EXPECT_EQ(std::get<int64_t>(c.find_param("agents")->default_value), 20);
  EXPECT_EQ(std::get<bool>(c.find_param("clip")->default_value), false);
  EXPECT_EQ(std::get<std::string>(c.find_param("mode")->default_value), "b");
  EXPECT_TRUE(c.check().empty()) << c.check();
}

TEST(OptionBinder, ApplyFillsEveryBoundField) {
  Params p;
  p.set("tau", 0.5);
  p.set("agents", int64_t{7});
  p.set("clip", true);
  p.set("mode", std::string("a"));
  const Opts o = make().apply(p);
  EXPECT_DOUBLE_EQ(o.field.tau, 0.5);
  EXPECT_EQ(o.agents, 7);
  EXPECT_TRUE(o.clip);
  EXPECT_EQ(o.mode, Mode::kA);
}

TEST(OptionBinder, AnInvalidValueIsRefusedNamingTheParameterAndItsValue) {
  const OptionBinder<Opts> b = make();
  Params p;
  p.set("tau", 0.95);
  p.set("agents", int64_t{7});
  p.set("clip", false);
  p.set("mode", std::string("a"));
  const Opts o = b.apply(p);
  std::string why;
  EXPECT_FALSE(b.IsValid(o, p, &why));
  EXPECT_EQ(why, "parameter 'tau' = 0.95: field.tau must be < 0.9");
}

TEST(OptionBinder, ARuleBetweenTwoParametersNamesBoth) {
  const OptionBinder<Opts> b = make();
  Params p;
  p.set("tau", 0.5);
  p.set("agents", int64_t{500});
  p.set("clip", true);
  p.set("mode", std::string("b"));
  std::string why;
  EXPECT_FALSE(b.IsValid(b.apply(p), p, &why));
  EXPECT_EQ(why, "parameters 'agents' = 500, 'clip' = true: clip needs at most 100 agents");
}

TEST(OptionBinder, ValidOptionsPassAndAMessageNotFromTheParametersIsLeftAsItIs) {
  const OptionBinder<Opts> b = make();
  Params p;
  p.set("tau", 0.5);
  p.set("agents", int64_t{500});
  p.set("clip", false);
  p.set("mode", std::string("b"));
  std::string why = "untouched";
  EXPECT_TRUE(b.IsValid(b.apply(p), p, &why));
  EXPECT_EQ(why, "untouched");
  // The node changed o after apply: no parameter is to blame.
  Opts o = b.apply(p);
  o.field.tau = 2;
  EXPECT_FALSE(b.IsValid(o, p, &why));
  EXPECT_EQ(why, "field.tau must be < 0.9");
}

}  // namespace
