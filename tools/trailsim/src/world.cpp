// make_world: trail, terrain, light fields, textures and objects from the scenario and the seed.
#include "trailscope/trailsim/world.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>

#include "procedural_textures.h"

namespace trailscope::trailsim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

double uni(std::mt19937_64& rng, double a, double b) {
  return std::uniform_real_distribution<double>(a, b)(rng);
}

// Smooth random signal in [-1, 1]: three sinusoids with wavelengths around `wavelength`.
struct Waves {
  double f[3], ph[3], a[3];
  void init(std::mt19937_64& rng, double wavelength) {
    double total = 0;
    for (int k = 0; k < 3; ++k) {
      f[k] = 1.0 / (wavelength * uni(rng, 0.6, 1.6));
      ph[k] = uni(rng, 0, 2 * kPi);
      a[k] = uni(rng, 0.5, 1.0);
      total += a[k];
    }
    for (double& x : a) x /= total;
  }
  double operator()(double s) const {
    double v = 0;
    for (int k = 0; k < 3; ++k) v += a[k] * std::sin(2 * kPi * f[k] * s + ph[k]);
    return v;
  }
};

float smoothstep(float e0, float e1, float x) {
  float t = std::clamp((x - e0) / (e1 - e0), 0.f, 1.f);
  return t * t * (3 - 2 * t);
}

ScalarGrid make_grid(float x0, float y0, float x1, float y1, float cell, float init) {
  ScalarGrid g;
  g.x0 = x0, g.y0 = y0, g.cell = cell, g.inv_cell = 1.f / cell;
  g.nx = static_cast<int>(std::ceil((x1 - x0) / cell)) + 2;
  g.ny = static_cast<int>(std::ceil((y1 - y0) / cell)) + 2;
  g.v.assign(static_cast<size_t>(g.nx) * g.ny, init);
  g.outside = init;
  return g;
}

// Smooth noise on a grid: random values every `feature` metres, cubic-interpolated, two octaves;
// about zero mean, |value| <~ 1.
void fill_noise(ScalarGrid* g, double feature, std::mt19937_64& rng) {
  cv::Mat acc = cv::Mat::zeros(g->ny, g->nx, CV_32F);
  double w = 1.0, total = 0;
  for (int o = 0; o < 2; ++o, feature /= 2.3, w *= 0.45) {
    const double cells_per = std::max(1.0, feature / g->cell);
    const int cx = static_cast<int>(std::ceil(g->nx / cells_per)) + 3;
    const int cy = static_cast<int>(std::ceil(g->ny / cells_per)) + 3;
    cv::Mat coarse(cy, cx, CV_32F);
    for (int y = 0; y < cy; ++y)
      for (int x = 0; x < cx; ++x) coarse.at<float>(y, x) = static_cast<float>(uni(rng, -1, 1));
    cv::Mat up;
    cv::resize(coarse, up, cv::Size(cvRound(cx * cells_per), cvRound(cy * cells_per)), 0, 0,
               cv::INTER_CUBIC);
    acc += up(cv::Rect(0, 0, g->nx, g->ny)) * w;
    total += w;
  }
  acc *= 1.6 / total;  // cubic-interpolated uniform noise has std ~0.35: spread it to ~ +-1
  for (int y = 0; y < g->ny; ++y)
    for (int x = 0; x < g->nx; ++x) g->v[static_cast<size_t>(y) * g->nx + x] = acc.at<float>(y, x);
  g->outside = 0;
}

TrailPath build_path(Eigen::Vector2d start, double heading0, double length, double ds,
                     double kappa_max, double kappa_wavelength, double half_width, double width_var,
                     std::mt19937_64& rng) {
  Waves kappa, width;
  kappa.init(rng, kappa_wavelength);
  width.init(rng, 12.0);
  TrailPath path;
  path.ds = ds;
  const int n = static_cast<int>(std::ceil(length / ds)) + 1;
  Eigen::Vector2d p = start;
  double h = heading0;
  for (int i = 0; i < n; ++i) {
    const double s = i * ds;
    path.points.push_back(p);
    path.heading.push_back(h);
    path.half_width.push_back(half_width + width_var * width(s));
    // Midpoint integration of the heading for a smooth centre line.
    const double hm = h + 0.5 * ds * kappa_max * kappa(s);
    p += ds * Eigen::Vector2d(std::cos(hm), std::sin(hm));
    h += ds * kappa_max * kappa(s + 0.5 * ds);
  }
  return path;
}

// Lowers trail_edge to the signed distance from each cell to `path`'s edge, within `band` metres.
void rasterise_path(const TrailPath& path, float band, ScalarGrid* g) {
  for (size_t i = 0; i + 1 < path.points.size(); ++i) {
    const Eigen::Vector2d a = path.points[i], b = path.points[i + 1];
    const double lo_x = std::min(a.x(), b.x()) - band, hi_x = std::max(a.x(), b.x()) + band;
    const double lo_y = std::min(a.y(), b.y()) - band, hi_y = std::max(a.y(), b.y()) + band;
    const int ix0 = std::max(0, static_cast<int>((lo_x - g->x0) / g->cell));
    const int ix1 = std::min(g->nx - 1, static_cast<int>((hi_x - g->x0) / g->cell) + 1);
    const int iy0 = std::max(0, static_cast<int>((lo_y - g->y0) / g->cell));
    const int iy1 = std::min(g->ny - 1, static_cast<int>((hi_y - g->y0) / g->cell) + 1);
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) {
        const Eigen::Vector2d q(g->x0 + ix * g->cell, g->y0 + iy * g->cell);
        const double u = std::clamp((q - a).dot(ab) / len2, 0.0, 1.0);
        const double dist = (q - (a + u * ab)).norm();
        const double hw = path.half_width[i] + u * (path.half_width[i + 1] - path.half_width[i]);
        float& v = g->v[static_cast<size_t>(iy) * g->nx + ix];
        v = std::min(v, static_cast<float>(dist - hw));
      }
  }
}

void set_box(SceneObject* o) {
  if (o->shape == SceneObject::Shape::kCylinder) {
    const Eigen::Vector3f e = o->p + o->axis * o->length;
    const Eigen::Vector3f r = Eigen::Vector3f::Constant(o->radius);
    o->box_min = o->p.cwiseMin(e) - r;
    o->box_max = o->p.cwiseMax(e) + r;
  } else {
    o->box_min = o->p - o->axis;
    o->box_max = o->p + o->axis;
  }
}

class Placer {
 public:
  Placer(World* w, std::mt19937_64* rng) : w_(*w), rng_(*rng) {}

  void tint(SceneObject* o, double spread) {
    const double b = uni(rng_, 1 - spread, 1 + spread);
    for (float& t : o->tint) t = static_cast<float>(b * uni(rng_, 0.92, 1.08));
    o->tex_offset = static_cast<float>(uni(rng_, 0, 100));
  }

  void tree(Eigen::Vector2d xy, bool salient) {
    const auto& v = w_.params.vegetation;
    SceneObject t;
    t.shape = SceneObject::Shape::kCylinder;
    t.material = salient ? Material::kSalientBark : Material::kBark;
    t.radius = static_cast<float>(salient ? uni(rng_, 0.12, 0.25)
                                          : uni(rng_, v.trunk_radius_min_m, v.trunk_radius_max_m));
    const float g = w_.height(static_cast<float>(xy.x()), static_cast<float>(xy.y()));
    t.p = Eigen::Vector3f(static_cast<float>(xy.x()), static_cast<float>(xy.y()), g - 0.4f);
    const double lean = uni(rng_, 0, 4) * kDeg, az = uni(rng_, 0, 2 * kPi);
    t.axis = Eigen::Vector3f(static_cast<float>(std::sin(lean) * std::cos(az)),
                             static_cast<float>(std::sin(lean) * std::sin(az)),
                             static_cast<float>(std::cos(lean)));
    t.length = static_cast<float>(uni(rng_, 9, 16));
    tint(&t, 0.2);
    set_box(&t);
    w_.objects.push_back(t);
    const float edge = w_.trail_edge.at(t.p.x(), t.p.y());
    if (!salient && uni(rng_, 0, 1) < v.foliage_fraction) {
      // Crown lobes; low crowns only away from the flight corridor.
      const double bottom = edge > 3.0 ? uni(rng_, 1.6, 5.0) : uni(rng_, 4.2, 6.5);
      const int lobes = 2 + static_cast<int>(uni(rng_, 0, 3));
      for (int k = 0; k < lobes; ++k) {
        SceneObject f;
        f.material = Material::kFoliage;
        const double rx = uni(rng_, 0.7, 1.6), rz = uni(rng_, 0.6, 1.3);
        const double hgt = bottom + rz + k * uni(rng_, 0.4, 1.0);
        const Eigen::Vector3f c = t.p + t.axis * static_cast<float>(hgt + 0.4);
        f.p = c + Eigen::Vector3f(static_cast<float>(uni(rng_, -0.6, 0.6)),
                                  static_cast<float>(uni(rng_, -0.6, 0.6)), 0.f);
        f.axis =
            Eigen::Vector3f(static_cast<float>(rx), static_cast<float>(rx * uni(rng_, 0.8, 1.2)),
                            static_cast<float>(rz));
        tint(&f, 0.25);
        set_box(&f);
        w_.objects.push_back(f);
      }
    }
  }

  void bush(Eigen::Vector2d xy, bool salient, double size) {
    const int lobes = 2 + static_cast<int>(uni(rng_, 0, 3));
    for (int k = 0; k < lobes; ++k) {
      SceneObject b;
      b.material = salient ? Material::kSalientFoliage : Material::kFoliage;
      const double rx = size * uni(rng_, 0.5, 1.0), ry = size * uni(rng_, 0.5, 1.0);
      const double rz = size * uni(rng_, 0.45, 0.9);
      const float x = static_cast<float>(xy.x() + uni(rng_, -0.5, 0.5) * size);
      const float y = static_cast<float>(xy.y() + uni(rng_, -0.5, 0.5) * size);
      b.p = Eigen::Vector3f(x, y, w_.height(x, y) + static_cast<float>(rz * uni(rng_, 0.3, 0.7)));
      b.axis =
          Eigen::Vector3f(static_cast<float>(rx), static_cast<float>(ry), static_cast<float>(rz));
      tint(&b, salient ? 0.1 : 0.25);
      set_box(&b);
      w_.objects.push_back(b);
    }
  }

  void rock(Eigen::Vector2d xy, double size) {
    SceneObject r;
    r.material = Material::kRock;
    const double rx = size * uni(rng_, 0.7, 1.3), ry = size * uni(rng_, 0.7, 1.3);
    const double rz = size * uni(rng_, 0.35, 0.8);
    const float x = static_cast<float>(xy.x()), y = static_cast<float>(xy.y());
    r.p = Eigen::Vector3f(x, y, w_.height(x, y) + static_cast<float>(rz * uni(rng_, -0.3, 0.3)));
    r.axis =
        Eigen::Vector3f(static_cast<float>(rx), static_cast<float>(ry), static_cast<float>(rz));
    tint(&r, 0.2);
    set_box(&r);
    w_.objects.push_back(r);
  }

  void branch(Eigen::Vector2d xy, double dir) {
    SceneObject b;
    b.shape = SceneObject::Shape::kCylinder;
    b.material = Material::kBranch;
    b.radius = static_cast<float>(uni(rng_, 0.03, 0.09));
    b.length = static_cast<float>(uni(rng_, 0.8, 2.8));
    const Eigen::Vector2d e = xy + b.length * Eigen::Vector2d(std::cos(dir), std::sin(dir));
    const float z0 =
        w_.height(static_cast<float>(xy.x()), static_cast<float>(xy.y())) + b.radius * 0.7f;
    const float z1 =
        w_.height(static_cast<float>(e.x()), static_cast<float>(e.y())) + b.radius * 0.7f;
    b.p = Eigen::Vector3f(static_cast<float>(xy.x()), static_cast<float>(xy.y()), z0);
    const Eigen::Vector3f end(static_cast<float>(e.x()), static_cast<float>(e.y()), z1);
    b.axis = (end - b.p).normalized();
    b.length = (end - b.p).norm();
    tint(&b, 0.25);
    set_box(&b);
    w_.objects.push_back(b);
  }

 private:
  World& w_;
  std::mt19937_64& rng_;
};

}  // namespace

void TrailPath::at(double s, Eigen::Vector2d* p, double* h, double* hw) const {
  const double f = std::clamp(s / ds, 0.0, static_cast<double>(points.size() - 1));
  const size_t i = std::min(static_cast<size_t>(f), points.size() - 2);
  const double a = f - static_cast<double>(i);
  *p = (1 - a) * points[i] + a * points[i + 1];
  *h = (1 - a) * heading[i] + a * heading[i + 1];
  if (hw) *hw = (1 - a) * half_width[i] + a * half_width[i + 1];
}

void TrailPath::Nearest(const Eigen::Vector2d& xy, double s_lo, double s_hi, double* s_out,
                        double* distance, double* hw_out) const {
  const int last = static_cast<int>(points.size()) - 1;
  const int i0 = std::clamp(static_cast<int>(std::floor(s_lo / ds)), 0, std::max(0, last - 1));
  const int i1 = std::clamp(static_cast<int>(std::ceil(s_hi / ds)), i0 + 1, std::max(1, last));
  double best = 1e300, best_s = i0 * ds, best_hw = half_width.empty() ? 0 : half_width[i0];
  for (int i = i0; i < i1 && i < last; ++i) {
    const Eigen::Vector2d a = points[i], ab = points[i + 1] - a;
    const double len2 = ab.squaredNorm();
    const double u = len2 > 0 ? std::clamp((xy - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d2 = (xy - (a + u * ab)).squaredNorm();
    if (d2 < best) {
      best = d2, best_s = (i + u) * ds;
      best_hw = (1 - u) * half_width[i] + u * half_width[i + 1];
    }
  }
  *s_out = best_s;
  *distance = std::sqrt(best);
  if (hw_out) *hw_out = best_hw;
}

double DistanceToObjects(const World& w, const Eigen::Vector3d& pd) {
  const Eigen::Vector3f p = pd.cast<float>();
  double best = std::numeric_limits<double>::infinity();
  for (const SceneObject& o : w.objects) {
    // The box bounds the object: a box farther than the best so far cannot hold a nearer surface.
    const Eigen::Vector3f out = (o.box_min - p).cwiseMax(p - o.box_max).cwiseMax(0.f);
    if (out.norm() >= best) continue;
    double d;
    if (o.shape == SceneObject::Shape::kCylinder) {
      const Eigen::Vector3f rel = p - o.p;
      const float h = rel.dot(o.axis);
      const float radial = (rel - h * o.axis).norm();
      const float dh = h < 0 ? -h : (h > o.length ? h - o.length : 0.f);
      const float dr = std::max(0.f, radial - o.radius);
      d = std::sqrt(static_cast<double>(dh) * dh + static_cast<double>(dr) * dr);
    } else {
      const Eigen::Vector3f rel = p - o.p;
      const float q = rel.cwiseProduct(o.axis.cwiseInverse()).norm();
      d = q <= 1.f ? 0.0 : rel.norm() * (1.0 - 1.0 / q);
    }
    best = std::min(best, d);
  }
  return best;
}

double World::signal(Signal c, double t_s) const {
  double v = 0;
  for (int k = 0; k < 3; ++k)
    v += wave_amp[c][k] * std::sin(2 * kPi * wave_freq[c][k] * t_s + wave_phase[c][k]);
  return v;
}

World make_world(const ScenarioParams& params, uint64_t seed, int frames) {
  std::string error;
  if (!params.IsValid(&error)) throw std::invalid_argument("make_world: " + error);
  if (frames < 1) throw std::invalid_argument("make_world: frames must be >= 1");
  return MakeWorldForLength(params, seed, params.flight.speed_mps * frames / params.flight.fps);
}

World MakeWorldForLength(const ScenarioParams& params, uint64_t seed, double travel) {
  std::string error;
  if (!params.IsValid(&error)) throw std::invalid_argument("make_world: " + error);
  if (!(travel >= 0 && travel <= 1e5))
    throw std::invalid_argument("make_world: travel must be in [0, 100 km]");
  World w;
  w.params = params;
  w.seed = seed;
  w.travel_m = travel;
  // Independent streams so that e.g. changing the vegetation does not move the trail.
  std::mt19937_64 rng_trail(seed * 0x9E3779B97F4A7C15ull + 1),
      rng_terrain(seed * 0x9E3779B97F4A7C15ull + 2), rng_tex(seed * 0x9E3779B97F4A7C15ull + 3),
      rng_obj(seed * 0x9E3779B97F4A7C15ull + 4), rng_flight(seed * 0x9E3779B97F4A7C15ull + 5),
      rng_floor(seed * 0x9E3779B97F4A7C15ull + 6);
  const auto& tp = params.trail;
  const auto& fp = params.flight;
  const double range = params.lighting.max_range_m;
  const double trail_len = fp.start_arc_m + travel + range + 10.0;
  w.trail = build_path({0, 0}, 0, trail_len, 0.2, tp.curvature_max_per_m, tp.curvature_wavelength_m,
                       tp.width_m / 2, tp.width_variation_m, rng_trail);
  if (tp.fork) {
    Eigen::Vector2d p;
    double h;
    w.trail.at(fp.start_arc_m + tp.fork_ahead_m, &p, &h);
    const double side = uni(rng_trail, 0, 1) < 0.5 ? -1 : 1;
    w.branches.push_back(build_path(p, h + side * tp.fork_angle_deg * kDeg, tp.fork_length_m, 0.2,
                                    0.03, 20.0, tp.fork_width_m / 2, 0.1, rng_trail));
  }
  // The world's rectangle: the trail from behind the flight's start to its far end, plus range.
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  auto grow = [&](const TrailPath& path, double s_from) {
    for (size_t i = 0; i < path.points.size(); ++i)
      if (i * path.ds >= s_from) lo = lo.cwiseMin(path.points[i]), hi = hi.cwiseMax(path.points[i]);
  };
  grow(w.trail, std::max(0.0, fp.start_arc_m - 5.0));
  for (const auto& b : w.branches) grow(b, 0);
  const double margin = range * 0.75;
  lo -= Eigen::Vector2d::Constant(margin);
  hi += Eigen::Vector2d::Constant(margin);
  const float x0 = static_cast<float>(lo.x()), y0 = static_cast<float>(lo.y());
  const float x1 = static_cast<float>(hi.x()), y1 = static_cast<float>(hi.y());

  // Terrain.
  const auto& tr = params.terrain;
  const double slope = std::tan(tr.slope_deg * kDeg);
  w.slope_gx = slope * std::cos(tr.slope_azimuth_deg * kDeg);
  w.slope_gy = slope * std::sin(tr.slope_azimuth_deg * kDeg);
  w.undulation = make_grid(x0, y0, x1, y1, 0.5f, 0.f);
  {
    Waves wx, wy;
    wx.init(rng_terrain, tr.undulation_wavelength_m);
    wy.init(rng_terrain, tr.undulation_wavelength_m);
    const double rot = uni(rng_terrain, 0, kPi);
    for (int iy = 0; iy < w.undulation.ny; ++iy)
      for (int ix = 0; ix < w.undulation.nx; ++ix) {
        const double x = x0 + ix * 0.5, y = y0 + iy * 0.5;
        const double a = x * std::cos(rot) + y * std::sin(rot),
                     b = -x * std::sin(rot) + y * std::cos(rot);
        w.undulation.v[static_cast<size_t>(iy) * w.undulation.nx + ix] =
            static_cast<float>(tr.undulation_amplitude_m * 0.5 * (wx(a) + wy(b)));
      }
  }
  // Trail field, edge noise, sunlight patches, ground tint.
  w.trail_edge = make_grid(x0, y0, x1, y1, 0.1f, 4.f);
  rasterise_path(w.trail, 4.f, &w.trail_edge);
  for (const auto& b : w.branches) rasterise_path(b, 4.f, &w.trail_edge);
  w.edge_noise = make_grid(x0, y0, x1, y1, 0.2f, 0.f);
  fill_noise(&w.edge_noise, 1.2, rng_terrain);
  w.trail_field = w.trail_edge;
  for (int iy = 0; iy < w.trail_field.ny; ++iy)
    for (int ix = 0; ix < w.trail_field.nx; ++ix)
      w.trail_field.v[static_cast<size_t>(iy) * w.trail_field.nx + ix] +=
          static_cast<float>(tp.edge_noise_m) *
          w.edge_noise.at(x0 + ix * w.trail_field.cell, y0 + iy * w.trail_field.cell);
  w.inv_two_softness = static_cast<float>(1.0 / (2.0 * tp.edge_softness_m));
  const auto& lp = params.lighting;
  w.sun = make_grid(x0, y0, x1, y1, 0.15f, 0.f);
  fill_noise(&w.sun, lp.sun_patch_scale_m, rng_terrain);
  {
    // Threshold at the (1 - fraction) quantile: that fraction of the ground is in a sun patch.
    std::vector<float> sorted(w.sun.v);
    const size_t q = std::min(sorted.size() - 1,
                              static_cast<size_t>((1.0 - lp.sun_patch_fraction) * sorted.size()));
    std::nth_element(sorted.begin(), sorted.begin() + q, sorted.end());
    const float thr = sorted[q];
    for (float& v : w.sun.v)
      v = lp.sun_patch_fraction <= 0 ? 0.f : smoothstep(thr - 0.04f, thr + 0.04f, v);
    w.sun.outside = 0;
  }
  w.tint = make_grid(x0, y0, x1, y1, 0.5f, 0.f);
  fill_noise(&w.tint, 2.5, rng_terrain);
  for (float& v : w.tint.v) v = 1.f + 0.18f * std::clamp(v, -1.f, 1.f);
  w.tint.outside = 1.f;
  const double el = lp.sun_elevation_deg * kDeg, az = lp.sun_azimuth_deg * kDeg;
  w.sun_dir = Eigen::Vector3f(static_cast<float>(std::cos(el) * std::cos(az)),
                              static_cast<float>(std::cos(el) * std::sin(az)),
                              static_cast<float>(std::sin(el)));

  // Textures. The original ones always come from rng_tex in the same order (so the bark of a
  // seed does not depend on the ground cover); the forest-floor textures of `litter` from their
  // own stream, finer (1024 texels a tile: single leaves are a few centimetres).
  {
    const double tile = tr.grass_texture_m;
    w.ground_cover = Texture(detail::grass_texture(512, rng_tex), static_cast<float>(tile / 512));
    cv::Mat earth = detail::earth_texture(512, tp.earth, rng_tex);
    double earth_texel = tile / 512;
    if (tr.cover == GroundCover::kLeafLitter)
      w.ground_cover = Texture(detail::LeafLitterTexture(1024, tile / 1024, rng_floor),
                               static_cast<float>(tile / 1024));
    if (tp.surface == TrailSurface::kPackedEarth) {
      earth = detail::PackedEarthTexture(1024, tile / 1024, tp.earth, rng_floor);
      earth_texel = tile / 1024;
    }
    // Lower contrast: move the earth's mean colour towards the ground cover's mean colour.
    float gm[3];
    w.ground_cover.mean(gm);
    const cv::Scalar em = cv::mean(earth);
    const double k = 1.0 - tp.contrast;
    earth += cv::Scalar(k * (gm[0] - em[0]), k * (gm[1] - em[1]), k * (gm[2] - em[2]));
    w.trail_surface = Texture(earth, static_cast<float>(earth_texel));
    w.bark = Texture(detail::bark_texture(256, false, rng_tex), 1.0f / 256);
    w.salient_bark = Texture(detail::bark_texture(256, true, rng_tex), 1.0f / 256);
    w.foliage = Texture(detail::foliage_texture(256, false, rng_tex), 1.6f / 256);
    w.salient_foliage = Texture(detail::foliage_texture(256, true, rng_tex), 1.6f / 256);
    w.rock = Texture(detail::rock_texture(256, rng_tex), 0.8f / 256);
  }

  // Objects.
  const auto& vp = params.vegetation;
  Placer place(&w, &rng_obj);
  const double area = (hi.x() - lo.x()) * (hi.y() - lo.y());
  auto random_xy = [&]() {
    return Eigen::Vector2d(uni(rng_obj, lo.x(), hi.x()), uni(rng_obj, lo.y(), hi.y()));
  };
  auto edge_at = [&](const Eigen::Vector2d& p) {
    return w.trail_edge.at(static_cast<float>(p.x()), static_cast<float>(p.y()));
  };
  const int n_trees = static_cast<int>(vp.tree_density_per_m2 * area);
  for (int i = 0; i < n_trees; ++i) {
    const Eigen::Vector2d p = random_xy();
    if (edge_at(p) > vp.tree_clearance_m + vp.trunk_radius_max_m) place.tree(p, false);
  }
  const int n_bushes = static_cast<int>(vp.bush_density_per_m2 * area);
  for (int i = 0; i < n_bushes; ++i) {
    const Eigen::Vector2d p = random_xy();
    if (edge_at(p) > 1.5) place.bush(p, false, uni(rng_obj, 0.35, 0.9));
  }
  const int n_rocks = static_cast<int>(vp.rock_density_per_m2 * area);
  for (int i = 0; i < n_rocks; ++i) {
    const Eigen::Vector2d p = random_xy();
    if (edge_at(p) > 0.6) place.rock(p, uni(rng_obj, 0.1, 0.5));
  }
  // Things right beside the trail (and its branches): a point at distance `off` from the edge.
  auto beside = [&](const TrailPath& path, double s, double off_min, double off_max) {
    Eigen::Vector2d c;
    double h, hw;
    path.at(s, &c, &h, &hw);
    const double side = uni(rng_obj, 0, 1) < 0.5 ? -1 : 1;
    const double off = hw + uni(rng_obj, off_min, off_max);
    return Eigen::Vector2d(c + side * off * Eigen::Vector2d(-std::sin(h), std::cos(h)));
  };
  std::vector<const TrailPath*> paths{&w.trail};
  for (const auto& b : w.branches) paths.push_back(&b);
  auto along = [&](double per_m, auto&& fn) {
    if (per_m <= 0) return;
    for (const TrailPath* path : paths) {
      std::exponential_distribution<double> gap(per_m);
      for (double s = gap(rng_obj); s < path->length(); s += gap(rng_obj)) fn(*path, s);
    }
  };
  along(vp.trail_bushes_per_m, [&](const TrailPath& path, double s) {
    const double size = uni(rng_obj, 0.3, 0.7);
    const Eigen::Vector2d p = beside(path, s, 0.15 + size, 1.8 + size);
    if (edge_at(p) > size * 0.8) place.bush(p, false, size);
  });
  along(vp.trail_rocks_per_m, [&](const TrailPath& path, double s) {
    const double size = uni(rng_obj, 0.08, 0.4);
    const Eigen::Vector2d p = beside(path, s, 0.05 + size, 1.5);
    if (edge_at(p) > size) place.rock(p, size);
  });
  along(vp.trail_branches_per_m, [&](const TrailPath& path, double s) {
    const Eigen::Vector2d p = beside(path, s, 0.15, 1.5);
    Eigen::Vector2d c;
    double h;
    path.at(s, &c, &h);
    const double dir = h + uni(rng_obj, -0.6, 0.6) + (uni(rng_obj, 0, 1) < 0.5 ? 0 : kPi);
    // Keep the whole branch off the trail.
    const Eigen::Vector2d e = p + 3.0 * Eigen::Vector2d(std::cos(dir), std::sin(dir));
    if (edge_at(p) > 0.1 && edge_at(0.5 * (p + e)) > 0.1 && edge_at(e) > 0.1) place.branch(p, dir);
  });
  along(vp.salient_trees_per_m, [&](const TrailPath& path, double s) {
    const Eigen::Vector2d p = beside(path, s, 0.5, 2.0);
    if (edge_at(p) > 0.45) place.tree(p, true);
  });
  along(vp.salient_bushes_per_m, [&](const TrailPath& path, double s) {
    const double size = uni(rng_obj, 0.35, 0.7);
    const Eigen::Vector2d p = beside(path, s, 0.05 + size * 0.7, 0.6 + size);
    if (edge_at(p) > size * 0.6) place.bush(p, true, size);
  });

  // Ground shade: tint times the objects' ambient occlusion on the ground (a world-fixed field, so
  // it is consistent between frames).
  w.ground_shade = make_grid(x0, y0, x1, y1, 0.15f, 1.f);
  for (int iy = 0; iy < w.ground_shade.ny; ++iy)
    for (int ix = 0; ix < w.ground_shade.nx; ++ix)
      w.ground_shade.v[static_cast<size_t>(iy) * w.ground_shade.nx + ix] =
          w.tint.at(x0 + ix * w.ground_shade.cell, y0 + iy * w.ground_shade.cell);
  auto occlude = [&](float cx, float cy, float radius, float strength) {
    ScalarGrid& g = w.ground_shade;
    const float reach = 1.5f * radius + 0.2f;
    const int ix0 = std::max(0, static_cast<int>((cx - reach - g.x0) * g.inv_cell));
    const int ix1 = std::min(g.nx - 1, static_cast<int>((cx + reach - g.x0) * g.inv_cell) + 1);
    const int iy0 = std::max(0, static_cast<int>((cy - reach - g.y0) * g.inv_cell));
    const int iy1 = std::min(g.ny - 1, static_cast<int>((cy + reach - g.y0) * g.inv_cell) + 1);
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) {
        const float dx = g.x0 + ix * g.cell - cx, dy = g.y0 + iy * g.cell - cy;
        const float s = std::sqrt(dx * dx + dy * dy);
        g.v[static_cast<size_t>(iy) * g.nx + ix] *=
            1.f - strength * smoothstep(reach, 0.7f * radius, s);
      }
  };
  for (const SceneObject& o : w.objects) {
    const float ground = w.height(o.p.x(), o.p.y());
    if (o.box_min.z() > ground + 0.3f) continue;  // crowns: not on the ground
    if (o.shape == SceneObject::Shape::kEllipsoid) {
      occlude(o.p.x(), o.p.y(), std::max(o.axis.x(), o.axis.y()), 0.45f);
    } else if (o.axis.z() > 0.7f) {  // trunk
      occlude(o.p.x(), o.p.y(), o.radius, 0.35f);
    } else {  // fallen branch: along its length
      for (float s = 0; s <= o.length; s += 0.2f) {
        const Eigen::Vector3f q = o.p + s * o.axis;
        occlude(q.x(), q.y(), o.radius, 0.25f);
      }
    }
  }

  // Flight and exposure signals.
  const double wander = fp.wander_period_s, wobble = fp.wobble_period_s;
  const double periods[World::kNumSignals] = {wander,
                                              wander * 0.8,
                                              wander * 0.6,
                                              wobble,
                                              wobble,
                                              wobble * 1.3,
                                              params.effects.exposure_period_s};
  for (int c = 0; c < World::kNumSignals; ++c) {
    Waves wv;
    wv.init(rng_flight, periods[c]);
    for (int k = 0; k < 3; ++k)
      w.wave_freq[c][k] = wv.f[k], w.wave_phase[c][k] = wv.ph[k], w.wave_amp[c][k] = wv.a[k];
  }
  return w;
}

}  // namespace trailscope::trailsim
