// The named scenarios (frozen: do not tune them for a detector; README.md records these values) and
// the YAML record of a parameter set.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "trailscope/trailsim/scenario_params.h"

namespace trailscope::trailsim {

namespace {

bool fail(std::string* error, const std::string& msg) {
  if (error) *error = msg;
  return false;
}

}  // namespace

bool ScenarioParams::IsValid(std::string* error) const {
  if (!(trail.width_m >= 0.3 && trail.width_m <= 5.0))
    return fail(error, "trail.width_m must be in [0.3, 5]");
  if (trail.width_variation_m < 0 || trail.width_variation_m >= trail.width_m / 2)
    return fail(error, "trail.width_variation_m must be in [0, width_m / 2)");
  if (trail.curvature_max_per_m < 0 || trail.curvature_max_per_m > 0.2)
    return fail(error, "trail.curvature_max_per_m must be in [0, 0.2]");
  if (trail.curvature_wavelength_m <= 1)
    return fail(error, "trail.curvature_wavelength_m must be > 1");
  if (trail.contrast < 0 || trail.contrast > 1)
    return fail(error, "trail.contrast must be in [0, 1]");
  if (trail.edge_softness_m <= 0) return fail(error, "trail.edge_softness_m must be > 0");
  if (trail.fork && (trail.fork_length_m <= 0 || trail.fork_width_m <= 0.2))
    return fail(error, "trail.fork_length_m must be > 0 and fork_width_m > 0.2");
  if (std::abs(terrain.slope_deg) > 30)
    return fail(error, "terrain.slope_deg must be in [-30, 30]");
  if (terrain.undulation_amplitude_m < 0 || terrain.undulation_amplitude_m > 2)
    return fail(error, "terrain.undulation_amplitude_m must be in [0, 2]");
  if (terrain.undulation_wavelength_m < 2)
    return fail(error, "terrain.undulation_wavelength_m >= 2");
  if (terrain.grass_texture_m <= 0.1) return fail(error, "terrain.grass_texture_m must be > 0.1");
  const auto& v = vegetation;
  if (v.tree_density_per_m2 < 0 || v.bush_density_per_m2 < 0 || v.rock_density_per_m2 < 0 ||
      v.trail_bushes_per_m < 0 || v.trail_rocks_per_m < 0 || v.trail_branches_per_m < 0 ||
      v.salient_trees_per_m < 0 || v.salient_bushes_per_m < 0 || v.foliage_fraction < 0 ||
      v.foliage_fraction > 1)
    return fail(error, "vegetation densities must be >= 0 (foliage_fraction in [0, 1])");
  if (v.tree_density_per_m2 > 1 || v.bush_density_per_m2 > 1)
    return fail(error, "vegetation densities per m2 must be <= 1");
  if (!(v.trunk_radius_min_m > 0 && v.trunk_radius_max_m >= v.trunk_radius_min_m))
    return fail(error, "0 < trunk_radius_min_m <= trunk_radius_max_m required");
  const auto& l = lighting;
  if (l.max_range_m <= 5 || l.max_range_m > 65)
    return fail(error, "lighting.max_range_m must be in (5, 65] (16-bit millimetre depth)");
  if (l.fog_distance_m <= 0) return fail(error, "lighting.fog_distance_m must be > 0");
  if (l.ambient < 0 || l.sun_intensity < 0 || l.canopy_sun < 0 || l.exposure <= 0)
    return fail(error, "lighting intensities must be >= 0 and exposure > 0");
  if (l.sun_patch_fraction < 0 || l.sun_patch_fraction > 1)
    return fail(error, "lighting.sun_patch_fraction must be in [0, 1]");
  if (l.sun_elevation_deg <= 0 || l.sun_elevation_deg > 90)
    return fail(error, "lighting.sun_elevation_deg must be in (0, 90]");
  const auto& f = flight;
  if (f.fps <= 0 || f.speed_mps < 0) return fail(error, "flight.fps must be > 0, speed_mps >= 0");
  if (f.height_m - f.height_variation_m < 0.5)
    return fail(error, "flight height minus its variation must be >= 0.5 m");
  if (f.pitch_deg < -30 || f.pitch_deg > 80) return fail(error, "flight.pitch_deg in [-30, 80]");
  if (f.wander_period_s <= 0 || f.wobble_period_s <= 0)
    return fail(error, "flight periods must be > 0");
  if (f.lateral_offset_max_m < 0 || f.heading_offset_max_deg < 0 || f.heading_offset_max_deg > 60)
    return fail(error, "flight offsets must be >= 0 (heading <= 60 deg)");
  if (!(f.wander_gain >= 0 && f.wander_gain <= 10))
    return fail(error, "flight.wander_gain must be in [0, 10]");
  if (!(f.heading_towards_trail >= 0 && f.heading_towards_trail <= 1))
    return fail(error, "flight.heading_towards_trail must be in [0, 1]");
  const auto& e = effects;
  if (e.noise_sigma < 0 || e.motion_blur < 0 || e.motion_blur > 1 || e.exposure_variation < 0 ||
      e.exposure_variation >= 1 || e.exposure_period_s <= 0)
    return fail(error, "effects: noise >= 0, motion_blur in [0, 1], exposure_variation in [0, 1)");
  if (e.jpeg_quality < 0 || e.jpeg_quality > 100)
    return fail(error, "effects.jpeg_quality must be in [0, 100] (0 = off)");
  if (obstacle_height_m <= 0) return fail(error, "obstacle_height_m must be > 0");
  return true;
}

std::vector<std::string> scenario_names() {
  return {"straight", "curved", "fork", "distractors", "slope", "dark", "wander", "litter"};
}

ScenarioParams scenario_by_name(const std::string& name) {
  ScenarioParams p;
  p.name = name;
  if (name == "straight") {
    p.trail.curvature_max_per_m = 0.0;
  } else if (name == "curved") {
    p.trail.curvature_max_per_m = 0.07;  // radius down to ~14 m
    p.trail.curvature_wavelength_m = 24.0;
  } else if (name == "fork") {
    p.trail.curvature_max_per_m = 0.03;
    p.trail.fork = true;
  } else if (name == "distractors") {
    // The paper's failure cases: things near the trail more salient than the trail itself.
    p.trail.curvature_max_per_m = 0.04;
    p.trail.contrast = 0.55;
    p.vegetation.salient_trees_per_m = 0.35;
    p.vegetation.salient_bushes_per_m = 0.45;
    p.vegetation.trail_bushes_per_m = 0.5;
    p.lighting.sun_patch_fraction = 0.4;
    p.lighting.sun_intensity = 1.2;
    p.lighting.canopy_sun = 0.1;
    p.lighting.sun_patch_scale_m = 2.0;
  } else if (name == "slope") {
    p.trail.curvature_max_per_m = 0.04;
    p.terrain.slope_deg = 9.0;
    p.terrain.slope_azimuth_deg = 20.0;
    p.terrain.undulation_amplitude_m = 0.25;
    p.terrain.undulation_wavelength_m = 10.0;
  } else if (name == "dark") {
    p.trail.curvature_max_per_m = 0.04;
    p.lighting.ambient = 0.16;
    p.lighting.sun_intensity = 0.2;
    p.lighting.canopy_sun = 0.05;
    p.lighting.sun_patch_fraction = 0.15;
    p.lighting.exposure = 1.0;
    p.effects.exposure_variation = 0.35;
    p.effects.noise_sigma = 2.0;
  } else if (name == "wander") {
    // Issue 14: the drone wanders far off the centre line and turns well away from the trail
    // direction, so the trail often leaves the image centre (a fixed region cannot follow it).
    // The wander is quicker than the default and pushed away from zero so that a 300-frame flight
    // spends most of its time off-centre; a quarter of the heading turns back towards the trail so
    // that it stays in view (README.md has the measurements behind these values).
    p.trail.curvature_max_per_m = 0.05;
    p.flight.heading_offset_max_deg = 40.0;
    p.flight.lateral_offset_max_m = 2.5;
    p.flight.wander_period_s = 8.0;
    p.flight.wander_gain = 2.5;
    p.flight.heading_towards_trail = 0.25;
  } else if (name == "litter") {
    // Issue 14: a packed-earth trail through the leaf litter of a deciduous forest: no brighter
    // than the ground around it (trodden, damp earth a little darker than dry leaves), told apart
    // by texture (smooth earth against a rough mosaic of leaves) and geometry.
    p.trail.curvature_max_per_m = 0.04;
    p.trail.surface = TrailSurface::kPackedEarth;
    p.trail.earth = Rgb{0.205f, 0.14f, 0.084f};
    p.terrain.cover = GroundCover::kLeafLitter;
  } else {
    std::string all;
    for (const auto& n : scenario_names()) all += (all.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown scenario '" + name + "' (known: " + all + ")");
  }
  return p;
}

namespace {

YAML::Node rgb_node(const Rgb& c) {
  YAML::Node n(YAML::NodeType::Sequence);
  n.push_back(c.r);
  n.push_back(c.g);
  n.push_back(c.b);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

}  // namespace

std::string scenario_to_yaml(const ScenarioParams& p, int indent) {
  YAML::Node root;
  root["name"] = p.name;
  root["obstacle_height_m"] = p.obstacle_height_m;
  auto t = root["trail"];
  t["width_m"] = p.trail.width_m;
  t["width_variation_m"] = p.trail.width_variation_m;
  t["curvature_max_per_m"] = p.trail.curvature_max_per_m;
  t["curvature_wavelength_m"] = p.trail.curvature_wavelength_m;
  t["edge_noise_m"] = p.trail.edge_noise_m;
  t["edge_softness_m"] = p.trail.edge_softness_m;
  t["contrast"] = p.trail.contrast;
  t["earth_rgb"] = rgb_node(p.trail.earth);
  t["surface"] = p.trail.surface == TrailSurface::kGravel ? "gravel" : "packed_earth";
  t["fork"] = p.trail.fork;
  t["fork_ahead_m"] = p.trail.fork_ahead_m;
  t["fork_angle_deg"] = p.trail.fork_angle_deg;
  t["fork_width_m"] = p.trail.fork_width_m;
  t["fork_length_m"] = p.trail.fork_length_m;
  auto g = root["terrain"];
  g["slope_deg"] = p.terrain.slope_deg;
  g["slope_azimuth_deg"] = p.terrain.slope_azimuth_deg;
  g["undulation_amplitude_m"] = p.terrain.undulation_amplitude_m;
  g["undulation_wavelength_m"] = p.terrain.undulation_wavelength_m;
  g["grass_texture_m"] = p.terrain.grass_texture_m;
  g["cover"] = p.terrain.cover == GroundCover::kGrass ? "grass" : "leaf_litter";
  auto v = root["vegetation"];
  v["tree_density_per_m2"] = p.vegetation.tree_density_per_m2;
  v["tree_clearance_m"] = p.vegetation.tree_clearance_m;
  v["trunk_radius_min_m"] = p.vegetation.trunk_radius_min_m;
  v["trunk_radius_max_m"] = p.vegetation.trunk_radius_max_m;
  v["foliage_fraction"] = p.vegetation.foliage_fraction;
  v["bush_density_per_m2"] = p.vegetation.bush_density_per_m2;
  v["trail_bushes_per_m"] = p.vegetation.trail_bushes_per_m;
  v["trail_rocks_per_m"] = p.vegetation.trail_rocks_per_m;
  v["trail_branches_per_m"] = p.vegetation.trail_branches_per_m;
  v["rock_density_per_m2"] = p.vegetation.rock_density_per_m2;
  v["salient_trees_per_m"] = p.vegetation.salient_trees_per_m;
  v["salient_bushes_per_m"] = p.vegetation.salient_bushes_per_m;
  auto l = root["lighting"];
  l["sun_elevation_deg"] = p.lighting.sun_elevation_deg;
  l["sun_azimuth_deg"] = p.lighting.sun_azimuth_deg;
  l["sun_intensity"] = p.lighting.sun_intensity;
  l["canopy_sun"] = p.lighting.canopy_sun;
  l["ambient"] = p.lighting.ambient;
  l["sun_patch_fraction"] = p.lighting.sun_patch_fraction;
  l["sun_patch_scale_m"] = p.lighting.sun_patch_scale_m;
  l["fog_distance_m"] = p.lighting.fog_distance_m;
  l["max_range_m"] = p.lighting.max_range_m;
  l["exposure"] = p.lighting.exposure;
  auto f = root["flight"];
  f["fps"] = p.flight.fps;
  f["speed_mps"] = p.flight.speed_mps;
  f["start_arc_m"] = p.flight.start_arc_m;
  f["height_m"] = p.flight.height_m;
  f["height_variation_m"] = p.flight.height_variation_m;
  f["pitch_deg"] = p.flight.pitch_deg;
  f["pitch_wobble_deg"] = p.flight.pitch_wobble_deg;
  f["roll_wobble_deg"] = p.flight.roll_wobble_deg;
  f["heading_offset_max_deg"] = p.flight.heading_offset_max_deg;
  f["lateral_offset_max_m"] = p.flight.lateral_offset_max_m;
  f["wander_period_s"] = p.flight.wander_period_s;
  f["wobble_period_s"] = p.flight.wobble_period_s;
  f["wander_gain"] = p.flight.wander_gain;
  f["heading_towards_trail"] = p.flight.heading_towards_trail;
  auto e = root["effects"];
  e["noise_sigma"] = p.effects.noise_sigma;
  e["motion_blur"] = p.effects.motion_blur;
  e["exposure_variation"] = p.effects.exposure_variation;
  e["exposure_period_s"] = p.effects.exposure_period_s;
  e["jpeg_quality"] = p.effects.jpeg_quality;
  YAML::Emitter out;
  out.SetIndent(2);
  out << root;
  std::string text = out.c_str();
  if (indent <= 0) return text + "\n";
  std::istringstream in(text);
  std::string line, result, pad(static_cast<size_t>(indent), ' ');
  while (std::getline(in, line)) result += pad + line + "\n";
  return result;
}

}  // namespace trailscope::trailsim
