// Every number that shapes a trailsim world, its flight and its image effects. A named scenario is
// a frozen instance of these structs (scenarios.cpp); scenario.yaml in a sequence folder records
// them.
#pragma once

#include <string>
#include <vector>

namespace trailscope::trailsim {

// Linear RGB colour, components in [0, 1] before lighting.
struct Rgb {
  float r = 0.f, g = 0.f, b = 0.f;
};

// What the trail's surface is made of (its texture).
enum class TrailSurface {
  kGravel,       // bare earth with pebbles and stray grass (the original scenarios)
  kPackedEarth,  // smooth trodden earth with a few embedded stones and fallen leaves (`litter`)
};

// What covers the ground off the trail (its texture).
enum class GroundCover {
  kGrass,       // grass and moss with blades and specks (the original scenarios)
  kLeafLitter,  // a deciduous forest floor: a rough mosaic of fallen leaves and twigs (`litter`)
};

// The trail: a curved ribbon of bare earth / gravel, optionally with one side branch (a fork).
struct TrailParams {
  double width_m = 1.5;              // mean trail width (issue 3: 1-2 m)
  double width_variation_m = 0.2;    // smooth +- variation of the width along the trail
  double curvature_max_per_m = 0.0;  // peak curvature of the centre line (1/radius); 0 = straight
  double curvature_wavelength_m = 30.0;  // arc length over which the curvature changes sign
  double edge_noise_m = 0.12;      // irregularity of the trail edges (world-fixed noise amplitude)
  double edge_softness_m = 0.05;   // half-width of the blend between trail and grass colour
  double contrast = 1.0;           // 1 = default trail colour, 0 = the grass colour (not salient)
  Rgb earth{0.40f, 0.31f, 0.22f};  // bare-earth base colour of the trail
  TrailSurface surface = TrailSurface::kGravel;
  bool fork = false;             // add a side branch
  double fork_ahead_m = 9.0;     // branch point, arc length ahead of the flight's start
  double fork_angle_deg = 35.0;  // angle between the main trail and the branch at the fork
  double fork_width_m = 1.1;     // width of the branch
  double fork_length_m = 30.0;   // length of the branch
};

// Terrain: a plane with optional slope plus gentle undulation (a smooth height field).
struct TerrainParams {
  double slope_deg = 0.0;          // inclination of the mean plane
  double slope_azimuth_deg = 0.0;  // uphill direction, from world +x (the trail's start) to +y
  double undulation_amplitude_m = 0.03;   // peak height of the undulation (sum of 3 waves)
  double undulation_wavelength_m = 14.0;  // mean wavelength of the undulation
  double grass_texture_m = 3.2;           // world size of one tile of the ground textures
  GroundCover cover = GroundCover::kGrass;
};

// Trees, bushes, rocks, fallen branches.
struct VegetationParams {
  double tree_density_per_m2 = 0.05;  // trees in the forest away from the trail
  double tree_clearance_m = 0.9;      // minimum distance of a trunk from the trail edge
  double trunk_radius_min_m = 0.10;   // trunk radius range
  double trunk_radius_max_m = 0.32;
  double foliage_fraction = 0.55;      // fraction of trees with a low foliage crown in view
  double bush_density_per_m2 = 0.05;   // bushes in the forest
  double trail_bushes_per_m = 0.35;    // bushes right beside the trail, per metre of trail
  double trail_rocks_per_m = 0.25;     // rocks beside the trail
  double trail_branches_per_m = 0.15;  // fallen branches beside the trail
  double rock_density_per_m2 = 0.02;   // rocks in the forest
  // Distractors (the paper's failure cases): salient trunks and bushes close to the trail.
  double salient_trees_per_m = 0.0;   // bright/contrasting trunks 0.3-2 m from the edge
  double salient_bushes_per_m = 0.0;  // bright bushes at the trail edge
};

// Lighting and atmosphere.
struct LightingParams {
  double sun_elevation_deg = 50.0;  // sun direction
  double sun_azimuth_deg = 30.0;
  double sun_intensity = 0.75;       // direct light in sun patches
  double canopy_sun = 0.25;          // direct light that gets through the canopy outside patches
  double ambient = 0.55;             // sky light
  double sun_patch_fraction = 0.25;  // fraction of the ground in sunlight patches
  double sun_patch_scale_m = 3.0;    // typical size of a sunlight patch
  double fog_distance_m = 70.0;      // distance at which 63% of the colour is haze
  double max_range_m = 60.0;         // surfaces beyond this are not rendered (sky/haze); < 65.5 m
  double exposure = 1.0;             // base exposure gain
};

// The drone's flight: following the trail with wobble and wandering.
struct FlightParams {
  double fps = 50.0;                     // frame rate (times.txt: frame i at i / fps)
  double speed_mps = 1.0;                // speed along the trail
  double start_arc_m = 6.0;              // arc length of the trail where the flight starts
  double height_m = 2.5;                 // mean height above the terrain
  double height_variation_m = 0.3;       // smooth altitude changes, +-
  double pitch_deg = 24.0;               // mean camera pitch below the horizontal (nose down)
  double pitch_wobble_deg = 2.5;         // +- wobble
  double roll_wobble_deg = 3.0;          // +- wobble
  double heading_offset_max_deg = 20.0;  // +- yaw away from the trail direction (issue 3)
  double lateral_offset_max_m = 1.0;     // +- offset from the centre line (issue 3)
  double wander_period_s = 9.0;  // typical period of the wandering (offset, heading, height)
  double wobble_period_s = 1.6;  // typical period of the attitude wobble
  // Push of the lateral and heading wander away from zero: a wander signal s in [-1, 1] becomes
  // tanh(g s) / tanh(g) before it is scaled (smooth, still in [-1, 1], slope g / tanh(g) at 0), so
  // the drone spends more of the time far off the centre line and turned away from the trail
  // direction. 0 = the plain sum of sinusoids.
  double wander_gain = 0.0;
  // Share of the heading offset that turns the camera back towards the trail as the drone drifts
  // sideways: heading offset = max * ((1 - k) * heading wander - k * lateral wander), so at full
  // lateral offset the camera looks across the trail instead of away from it. 0 = independent.
  double heading_towards_trail = 0.0;
};

// Image effects applied after rendering (never to the ground truth).
struct EffectParams {
  double noise_sigma = 0.0;         // Gaussian sensor noise, grey levels (0-255)
  double motion_blur = 0.0;         // exposure time as a fraction of the frame interval; 0 = off
  double exposure_variation = 0.0;  // +- relative change of the exposure gain over time (auto exp.)
  double exposure_period_s = 4.0;   // typical period of the exposure changes
  int jpeg_quality = 0;             // 1-100: JPEG round trip at that quality; 0 = off
};

struct ScenarioParams {
  std::string name = "custom";
  TrailParams trail;
  TerrainParams terrain;
  VegetationParams vegetation;
  LightingParams lighting;
  FlightParams flight;
  EffectParams effects;
  double obstacle_height_m = 0.25;  // obstacle mask: surfaces more than this above the local ground

  bool IsValid(std::string* error) const;
};

// The named scenarios: straight, curved, fork, distractors, slope, dark, wander, litter.
std::vector<std::string> scenario_names();
// Frozen parameters of a named scenario; throws std::invalid_argument for an unknown name.
ScenarioParams scenario_by_name(const std::string& name);
// YAML text of all parameters (the body of scenario.yaml), indented by `indent` spaces.
std::string scenario_to_yaml(const ScenarioParams& p, int indent = 0);

}  // namespace trailscope::trailsim
