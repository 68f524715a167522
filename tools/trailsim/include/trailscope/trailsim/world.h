// A procedural forest-trail world: terrain height field, trail field, objects and textures, all
// generated once from ScenarioParams and a seed (same seed -> bit-identical world).
// World frame: z up (metres), x = the trail's initial direction, origin at the trail's start.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <vector>

#include "trailscope/trailsim/scenario_params.h"
#include "trailscope/trailsim/texture.h"

namespace trailscope::trailsim {

// A regular grid over the world's x-y rectangle, bilinearly interpolated (clamped at the border).
struct ScalarGrid {
  float x0 = 0, y0 = 0, cell = 1;
  float inv_cell = 1;  // 1 / cell
  int nx = 0, ny = 0;
  std::vector<float> v;  // row-major, v[iy * nx + ix]
  float outside = 0;     // value outside the grid

  float at(float x, float y) const {
    const float fx = (x - x0) * inv_cell, fy = (y - y0) * inv_cell;
    if (!(fx >= 0 && fy >= 0 && fx < nx - 1 && fy < ny - 1)) return outside;
    const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
    const float ax = fx - ix, ay = fy - iy;
    const float* p = &v[static_cast<size_t>(iy) * nx + ix];
    return (1 - ay) * ((1 - ax) * p[0] + ax * p[1]) + ay * ((1 - ax) * p[nx] + ax * p[nx + 1]);
  }
  // Value and its gradient (piecewise constant within a cell: exact for the bilinear surface).
  float at_grad(float x, float y, float* gx, float* gy) const {
    const float fx = (x - x0) * inv_cell, fy = (y - y0) * inv_cell;
    if (!(fx >= 0 && fy >= 0 && fx < nx - 1 && fy < ny - 1)) {
      *gx = *gy = 0;
      return outside;
    }
    const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
    const float ax = fx - ix, ay = fy - iy;
    const float* p = &v[static_cast<size_t>(iy) * nx + ix];
    const float a = p[0], b = p[1], c = p[nx], d = p[nx + 1];
    *gx = ((1 - ay) * (b - a) + ay * (d - c)) * inv_cell;
    *gy = ((1 - ax) * (c - a) + ax * (d - b)) * inv_cell;
    return (1 - ay) * ((1 - ax) * a + ax * b) + ay * ((1 - ax) * c + ax * d);
  }
};

// The trail's centre line, sampled by arc length.
struct TrailPath {
  std::vector<Eigen::Vector2d> points;  // every `ds` metres
  std::vector<double> heading;          // tangent direction (rad, from +x towards +y)
  std::vector<double> half_width;       // local half width
  double ds = 0.2;
  double length() const { return ds * (points.size() > 0 ? points.size() - 1 : 0); }
  // Position, heading and half width at arc length s (clamped, linear interpolation).
  void at(double s, Eigen::Vector2d* p, double* heading, double* half_width = nullptr) const;
  // The point of the centre line nearest to xy among arc lengths [s_lo, s_hi] (clamped to the
  // path): its arc length, distance and the local half width there. Exact on the polyline.
  void Nearest(const Eigen::Vector2d& xy, double s_lo, double s_hi, double* s, double* distance,
               double* half_width = nullptr) const;
};

enum class Material : uint8_t { kBark, kSalientBark, kFoliage, kSalientFoliage, kRock, kBranch };

// A scene object: a finite cylinder (trunks, fallen branches; capped) or an axis-aligned ellipsoid
// (foliage lobes, bushes, rocks).
struct SceneObject {
  enum class Shape : uint8_t { kCylinder, kEllipsoid } shape = Shape::kEllipsoid;
  Material material = Material::kBark;
  Eigen::Vector3f p;                 // cylinder: base centre; ellipsoid: centre
  Eigen::Vector3f axis;              // cylinder: unit axis; ellipsoid: radii (x, y, z)
  float length = 0;                  // cylinder length
  float radius = 0;                  // cylinder radius
  float tint[3] = {1, 1, 1};         // per-object colour multiplier (variety)
  float tex_offset = 0;              // per-object texture offset (variety)
  Eigen::Vector3f box_min, box_max;  // world AABB
};

struct World {
  ScenarioParams params;
  uint64_t seed = 0;
  // How far the flight goes from its start (FlightParams::start_arc_m) along the main trail: the
  // trail and forest extend this far plus the rendering range beyond it.
  double travel_m = 0;
  TrailPath trail;                  // the main trail (the flight follows it)
  std::vector<TrailPath> branches;  // side branches (fork)
  // Terrain: z = slope_gx * x + slope_gy * y + undulation(x, y).
  double slope_gx = 0, slope_gy = 0;
  ScalarGrid undulation;   // bilinear height field of the undulation
  ScalarGrid trail_edge;   // signed distance to the nearest trail edge (< 0 on the trail)
  ScalarGrid edge_noise;   // world-fixed noise that makes the trail edges irregular
  ScalarGrid trail_field;  // trail_edge + edge_noise_m * edge_noise (< 0: trail mask)
  ScalarGrid sun;          // direct-light factor in [canopy_sun, 1] (sunlight patches)
  ScalarGrid tint;         // low-frequency brightness variation of the ground in [0.8, 1.2]
  // What the ground's colour is multiplied by: tint times the ambient occlusion of the objects
  // standing on it (darker around bushes, rocks and trunks, so they sit on the ground).
  ScalarGrid ground_shade;
  std::vector<SceneObject> objects;
  Texture ground_cover;   // the ground off the trail: grass, or leaf litter (TerrainParams::cover)
  Texture trail_surface;  // the trail: gravel, or packed earth (TrailParams::surface)
  Texture bark, salient_bark, foliage, salient_foliage, rock;
  Eigen::Vector3f sun_dir;  // unit, towards the sun

  // Smooth random signals of the flight and the exposure: channel c at time t is
  // sum_k amp[c][k] sin(2 pi freq[c][k] t + phase[c][k]), with sum_k amp = 1 (so |signal| <= 1).
  enum Signal { kLateral, kHeading, kHeight, kPitch, kRoll, kYawWobble, kExposure, kNumSignals };
  double wave_freq[kNumSignals][3] = {}, wave_phase[kNumSignals][3] = {},
         wave_amp[kNumSignals][3] = {};
  double signal(Signal c, double t_s) const;

  // Terrain height (and its gradient) at (x, y).
  float height(float x, float y) const {
    return static_cast<float>(slope_gx * x + slope_gy * y) + undulation.at(x, y);
  }
  float height_grad(float x, float y, float* gx, float* gy) const {
    const float u = undulation.at_grad(x, y, gx, gy);
    *gx += static_cast<float>(slope_gx);
    *gy += static_cast<float>(slope_gy);
    return static_cast<float>(slope_gx * x + slope_gy * y) + u;
  }
  // Trail coverage in [0, 1] at a ground point (>= 0.5: inside the trail mask).
  float trailness(float x, float y) const {
    const float e = trail_field.at(x, y);
    return std::clamp(0.5f - e * inv_two_softness, 0.f, 1.f);
  }
  float inv_two_softness = 10.f;  // 1 / (2 edge_softness_m)
};

// Builds the world for a scenario and seed; `frames` sets how far the trail and forest extend.
// Throws std::invalid_argument when the parameters are not valid (IsValid's message).
World make_world(const ScenarioParams& params, uint64_t seed, int frames);
// The world for a flight of `travel_m` metres along the trail from its start, whatever the speed
// or frame rate (closed-loop flights). make_world(p, seed, frames) is exactly
// MakeWorldForLength(p, seed, p.flight.speed_mps * frames / p.flight.fps). Throws
// std::invalid_argument for bad parameters or travel_m outside [0, 100 km].
World MakeWorldForLength(const ScenarioParams& params, uint64_t seed, double travel_m);

// Distance from p to the nearest object surface (trunks, branches, bushes, rocks, crowns): exact
// for cylinders; for an ellipsoid the distance to the surface point on the line to its centre (an
// upper bound of the true distance, exact for spheres). 0 inside an object; +inf without objects.
double DistanceToObjects(const World& world, const Eigen::Vector3d& p);

}  // namespace trailscope::trailsim
