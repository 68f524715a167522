#include "trailscope/trailsim/scenario_params.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <stdexcept>

namespace sim = trailscope::trailsim;

TEST(ScenarioParams, EveryNamedScenarioIsValid) {
  ASSERT_EQ(sim::scenario_names().size(), 8u);
  for (const auto& name : sim::scenario_names()) {
    const auto p = sim::scenario_by_name(name);
    std::string err;
    EXPECT_TRUE(p.IsValid(&err)) << name << ": " << err;
    EXPECT_EQ(p.name, name);
  }
}

TEST(ScenarioParams, UnknownNameThrowsAndListsTheKnownOnes) {
  try {
    sim::scenario_by_name("jungle");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("distractors"), std::string::npos);
  }
}

TEST(ScenarioParams, InvalidValuesAreRejectedWithAMessage) {
  sim::ScenarioParams p;
  std::string err;
  p.trail.width_m = 0.1;
  EXPECT_FALSE(p.IsValid(&err));
  EXPECT_NE(err.find("width"), std::string::npos);
  p = sim::ScenarioParams{};
  p.lighting.max_range_m = 80;  // beyond 16-bit millimetres
  EXPECT_FALSE(p.IsValid(&err));
  p = sim::ScenarioParams{};
  p.effects.jpeg_quality = 101;
  EXPECT_FALSE(p.IsValid(&err));
  EXPECT_TRUE(sim::ScenarioParams{}.IsValid(&err));
}

TEST(ScenarioParams, ScenariosDifferWhereTheirNamesSay) {
  EXPECT_EQ(sim::scenario_by_name("straight").trail.curvature_max_per_m, 0.0);
  EXPECT_GT(sim::scenario_by_name("curved").trail.curvature_max_per_m, 0.05);
  EXPECT_TRUE(sim::scenario_by_name("fork").trail.fork);
  EXPECT_GT(sim::scenario_by_name("distractors").vegetation.salient_trees_per_m, 0.0);
  EXPECT_GT(sim::scenario_by_name("slope").terrain.slope_deg, 5.0);
  EXPECT_LT(sim::scenario_by_name("dark").lighting.ambient, 0.3);
  EXPECT_GT(sim::scenario_by_name("dark").effects.exposure_variation, 0.0);
}

TEST(ScenarioParams, WanderAndLitterHaveIssue14sValues) {
  const auto w = sim::scenario_by_name("wander");
  EXPECT_EQ(w.flight.heading_offset_max_deg, 40.0);
  EXPECT_EQ(w.flight.lateral_offset_max_m, 2.5);
  EXPECT_EQ(w.trail.curvature_max_per_m, 0.05);
  EXPECT_GT(w.flight.wander_gain, 0.0);
  const auto l = sim::scenario_by_name("litter");
  EXPECT_EQ(l.terrain.cover, sim::GroundCover::kLeafLitter);
  EXPECT_EQ(l.trail.surface, sim::TrailSurface::kPackedEarth);
  // The original scenarios keep the original textures and the plain wander.
  for (const char* name : {"straight", "curved", "fork", "distractors", "slope", "dark"}) {
    const auto p = sim::scenario_by_name(name);
    EXPECT_EQ(p.terrain.cover, sim::GroundCover::kGrass) << name;
    EXPECT_EQ(p.trail.surface, sim::TrailSurface::kGravel) << name;
    EXPECT_EQ(p.flight.wander_gain, 0.0) << name;
    EXPECT_EQ(p.flight.heading_towards_trail, 0.0) << name;
  }
}

TEST(ScenarioParams, NewFlightParametersAreRangeChecked) {
  sim::ScenarioParams p;
  std::string err;
  p.flight.wander_gain = -1;
  EXPECT_FALSE(p.IsValid(&err));
  EXPECT_NE(err.find("wander_gain"), std::string::npos);
  p = sim::ScenarioParams{};
  p.flight.heading_towards_trail = 1.5;
  EXPECT_FALSE(p.IsValid(&err));
  EXPECT_NE(err.find("heading_towards_trail"), std::string::npos);
}

TEST(ScenarioParams, YamlRecordIsValidYamlWithEveryGroup) {
  const auto p = sim::scenario_by_name("slope");
  const YAML::Node n = YAML::Load(sim::scenario_to_yaml(p));
  EXPECT_EQ(n["name"].as<std::string>(), "slope");
  EXPECT_DOUBLE_EQ(n["terrain"]["slope_deg"].as<double>(), p.terrain.slope_deg);
  EXPECT_EQ(n["terrain"]["cover"].as<std::string>(), "grass");
  EXPECT_EQ(n["trail"]["surface"].as<std::string>(), "gravel");
  const YAML::Node l = YAML::Load(sim::scenario_to_yaml(sim::scenario_by_name("litter")));
  EXPECT_EQ(l["terrain"]["cover"].as<std::string>(), "leaf_litter");
  EXPECT_EQ(l["trail"]["surface"].as<std::string>(), "packed_earth");
  const YAML::Node w = YAML::Load(sim::scenario_to_yaml(sim::scenario_by_name("wander")));
  EXPECT_DOUBLE_EQ(w["flight"]["wander_gain"].as<double>(), 2.5);
  for (const char* g : {"trail", "terrain", "vegetation", "lighting", "flight", "effects"})
    EXPECT_TRUE(n[g].IsMap()) << g;
}
