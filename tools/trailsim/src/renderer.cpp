#include "trailscope/trailsim/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace trailscope::trailsim {

namespace {

constexpr float kNear = 0.05f;  // nearest surface depth that is drawn (m)
constexpr int kLutSize = 8192;  // linear intensity in [0, 2) -> 8-bit
constexpr float kLutMax = 2.f;

using V3 = Eigen::Vector3f;

float smoothstep(float e0, float e1, float x) {
  float t = std::clamp((x - e0) / (e1 - e0), 0.f, 1.f);
  return t * t * (3 - 2 * t);
}

// Per-frame data of an object that may be visible.
struct Visible {
  const SceneObject* obj;
  int u0, u1, v0, v1;  // pixel box
  V3 oc;               // camera centre relative to p (cylinder) or scaled to the unit sphere
  float oca = 0, C = 0;
  V3 ocp;     // cylinder: oc without its axial part
  V3 inv_r;   // ellipsoid: 1 / radii
  V3 e1, e2;  // cylinder: basis perpendicular to the axis (texture angle)
};

}  // namespace

Renderer::Renderer(const World& world, const PinholeCamera& camera)
    : world_(world), camera_(camera), gamma_lut_(kLutSize) {
  // The declared range: the camera file's plausibility bounds (PinholeCamera::kMinFocalPerSide to
  // kMaxFocalPerSide x the larger side); a principal point that is finite.
  if (camera.width < 1 || camera.height < 1 || !camera.FocalInDeclaredRange() ||
      !std::isfinite(camera.cx) || !std::isfinite(camera.cy)) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "Renderer: bad camera %dx%d fx=%g fy=%g cx=%g cy=%g (focal lengths must be 0.1 "
                  "to 100 x the larger side, the principal point finite)",
                  camera.width, camera.height, camera.fx, camera.fy, camera.cx, camera.cy);
    throw std::invalid_argument(buf);
  }
  for (int i = 0; i < kLutSize; ++i) {
    const double v = std::min(1.0, (i + 0.5) * kLutMax / kLutSize);
    gamma_lut_[i] = static_cast<uint8_t>(std::lround(255.0 * std::pow(v, 1.0 / 2.2)));
  }
}

RenderedFrame Renderer::render(int index) const {
  const double t = index / world_.params.flight.fps;
  return render_pose(camera_pose_at(world_, t), t, index);
}

RenderedFrame Renderer::render_pose(const Eigen::Isometry3d& T_world_cam, double t_s,
                                    int index) const {
  const World& w = world_;
  const ScenarioParams& P = w.params;
  const int W = camera_.width, H = camera_.height;
  const float fx = static_cast<float>(camera_.fx), fy = static_cast<float>(camera_.fy);
  const float cx = static_cast<float>(camera_.cx), cy = static_cast<float>(camera_.cy);
  const Eigen::Matrix3f R = T_world_cam.linear().cast<float>();
  const V3 o = T_world_cam.translation().cast<float>();
  // World ray of pixel (u, v): base + u * du + v * dv = R K^-1 (u, v, 1); its camera z is 1, so a
  // hit at ray parameter t has depth t.
  const V3 du = R.col(0) / fx, dv = R.col(1) / fy;
  const V3 base = R.col(2) - cx * du - cy * dv;
  const float max_range = static_cast<float>(P.lighting.max_range_m);

  RenderedFrame out;
  out.index = index;
  out.t_s = t_s;
  out.T_world_cam = T_world_cam;
  out.ground = ground_plane_at(w, T_world_cam);
  const size_t npx = static_cast<size_t>(W) * H;
  std::vector<float> zbuf(npx, max_range);
  std::vector<int> idbuf(npx, -1);  // -1 sky, 0 ground, k + 1 visible object k

  // --- Objects: z-buffered exact ray casts inside each projected bounding box.
  std::vector<Visible> vis;
  const Eigen::Matrix3f Rt = R.transpose();
  for (const SceneObject& ob : w.objects) {
    // Projected box of the AABB clipped to z >= kNear: corners in front, plus the points where
    // the 12 edges cross the near plane.
    V3 cc[8];
    float zmin = 1e30f, zmax = -1e30f, umin = 1e30f, umax = -1e30f, vmin = 1e30f, vmax = -1e30f;
    auto add = [&](const V3& c) {
      const float u = fx * c.x() / c.z() + cx, v = fy * c.y() / c.z() + cy;
      umin = std::min(umin, u), umax = std::max(umax, u);
      vmin = std::min(vmin, v), vmax = std::max(vmax, v);
    };
    for (int k = 0; k < 8; ++k) {
      const V3 X((k & 1) ? ob.box_max.x() : ob.box_min.x(),
                 (k & 2) ? ob.box_max.y() : ob.box_min.y(),
                 (k & 4) ? ob.box_max.z() : ob.box_min.z());
      cc[k] = Rt * (X - o);
      zmin = std::min(zmin, cc[k].z()), zmax = std::max(zmax, cc[k].z());
      if (cc[k].z() >= kNear) add(cc[k]);
    }
    if (zmax < kNear || zmin > max_range) continue;
    if (zmin < kNear) {
      for (int k = 0; k < 8; ++k)
        for (int bit = 1; bit < 8; bit <<= 1) {
          if (k & bit) continue;
          const V3 &a = cc[k], &b = cc[k | bit];
          if ((a.z() < kNear) == (b.z() < kNear)) continue;
          const float s = (kNear - a.z()) / (b.z() - a.z());
          V3 q = a + s * (b - a);
          q.z() = kNear;
          add(q);
        }
    }
    Visible vi;
    vi.obj = &ob;
    vi.u0 = std::max(0, static_cast<int>(std::floor(std::max(umin, -1.f))));
    vi.u1 = std::min(W - 1, static_cast<int>(std::ceil(std::min(umax, W + 1.f))));
    vi.v0 = std::max(0, static_cast<int>(std::floor(std::max(vmin, -1.f))));
    vi.v1 = std::min(H - 1, static_cast<int>(std::ceil(std::min(vmax, H + 1.f))));
    if (vi.u0 > vi.u1 || vi.v0 > vi.v1) continue;
    if (ob.shape == SceneObject::Shape::kCylinder) {
      vi.oc = o - ob.p;
      vi.oca = vi.oc.dot(ob.axis);
      vi.ocp = vi.oc - vi.oca * ob.axis;
      vi.C = vi.ocp.squaredNorm() - ob.radius * ob.radius;
      const V3 helper = std::abs(ob.axis.z()) < 0.9f ? V3::UnitZ() : V3::UnitX();
      vi.e1 = ob.axis.cross(helper).normalized();
      vi.e2 = ob.axis.cross(vi.e1);
    } else {
      vi.inv_r = ob.axis.cwiseInverse();
      vi.oc = (o - ob.p).cwiseProduct(vi.inv_r);
      vi.C = vi.oc.squaredNorm() - 1.f;
      if (vi.C < 0) continue;  // camera inside: do not draw
    }
    const int id = static_cast<int>(vis.size()) + 1;
    vis.push_back(vi);
    const Visible& vv = vis.back();
    const SceneObject& b = ob;
    for (int v = vv.v0; v <= vv.v1; ++v) {
      const V3 row = base + static_cast<float>(v) * dv;
      float* zrow = &zbuf[static_cast<size_t>(v) * W];
      int* irow = &idbuf[static_cast<size_t>(v) * W];
      for (int u = vv.u0; u <= vv.u1; ++u) {
        const V3 d = row + static_cast<float>(u) * du;
        float t = -1.f;
        if (b.shape == SceneObject::Shape::kCylinder) {
          const float da = d.dot(b.axis);
          const V3 dp = d - da * b.axis;
          const float A = dp.squaredNorm();
          if (A < 1e-12f) continue;
          const float B = 2.f * dp.dot(vv.ocp);
          const float disc = B * B - 4.f * A * vv.C;
          if (disc < 0 || vv.C < 0) continue;
          const float ts = (-B - std::sqrt(disc)) / (2.f * A);
          const float h = vv.oca + ts * da;
          if (h >= 0 && h <= b.length) {
            t = ts;
          } else if (std::abs(da) > 1e-9f) {  // through a cap
            const float hc = h < 0 ? 0.f : b.length;
            const float tc = (hc - vv.oca) / da;
            const V3 q = vv.oc + tc * d - hc * b.axis;
            if (q.squaredNorm() <= b.radius * b.radius) t = tc;
          }
        } else {
          const V3 dd = d.cwiseProduct(vv.inv_r);
          const float A = dd.squaredNorm();
          const float B = 2.f * dd.dot(vv.oc);
          const float disc = B * B - 4.f * A * vv.C;
          if (disc < 0) continue;
          t = (-B - std::sqrt(disc)) / (2.f * A);
        }
        if (t > kNear && t < zrow[u]) zrow[u] = t, irow[u] = id;
      }
    }
  }

  // --- Terrain: Newton's method on f(t) = z(t) - height(x(t), y(t)) along each ray.
  const float gx0 = static_cast<float>(w.slope_gx), gy0 = static_cast<float>(w.slope_gy);
  const float u_nadir = w.undulation.at(o.x(), o.y());
  const float lin0 = o.z() - gx0 * o.x() - gy0 * o.y() - u_nadir;
  for (int v = 0; v < H; ++v) {
    const V3 row = base + static_cast<float>(v) * dv;
    float* zrow = &zbuf[static_cast<size_t>(v) * W];
    int* irow = &idbuf[static_cast<size_t>(v) * W];
    for (int u = 0; u < W; ++u) {
      const V3 d = row + static_cast<float>(u) * du;
      const float denom = d.z() - gx0 * d.x() - gy0 * d.y();
      if (denom > -1e-4f) continue;  // ray does not descend towards the mean terrain
      if (irow[u] > 0) {             // an object is hit: the ground matters only if it is in front
        const V3 p = o + zrow[u] * d;
        if (p.z() > w.height(p.x(), p.y())) continue;
      }
      float t = -lin0 / denom;
      if (!(t > 0) || t > 2.f * max_range) continue;
      bool ok = false;
      for (int it = 0; it < 8; ++it) {
        const V3 p = o + t * d;
        float gx, gy;
        const float f = p.z() - w.height_grad(p.x(), p.y(), &gx, &gy);
        if (std::abs(f) < 2e-5f * (1.f + t)) {
          ok = true;
          break;
        }
        const float fp = d.z() - gx * d.x() - gy * d.y();
        if (fp > -1e-6f) break;
        t -= f / fp;
        if (!(t > 0)) break;
      }
      if (ok && t > kNear && t < zrow[u]) zrow[u] = t, irow[u] = 0;
    }
  }

  // --- Deferred shading of the visible surfaces.
  out.bgr.create(H, W, CV_8UC3);
  out.depth_m.create(H, W, CV_32F);
  out.trail_mask = cv::Mat::zeros(H, W, CV_8U);
  out.obstacle_mask = cv::Mat::zeros(H, W, CV_8U);
  const auto& L = P.lighting;
  const float ambient = static_cast<float>(L.ambient), sun_hi = static_cast<float>(L.sun_intensity);
  const float sun_lo = static_cast<float>(L.canopy_sun);
  const float exposure = static_cast<float>(L.exposure);
  const float inv_fog = static_cast<float>(1.0 / L.fog_distance_m);
  const float sky_scale = static_cast<float>((L.ambient + 0.5 * L.sun_intensity) / 0.925);
  const float haze[3] = {0.62f * sky_scale, 0.68f * sky_scale, 0.72f * sky_scale};
  const float zenith[3] = {0.30f * sky_scale, 0.45f * sky_scale, 0.75f * sky_scale};
  const float obstacle_h = static_cast<float>(P.obstacle_height_m);
  const V3 l = w.sun_dir;
  const float inv_f = 1.f / std::min(fx, fy);
  auto direct = [&](float x, float y) { return sun_lo + (sun_hi - sun_lo) * w.sun.at(x, y); };
  auto texture_of = [&](Material m) -> const Texture& {
    switch (m) {
      case Material::kBark:
        return w.bark;
      case Material::kSalientBark:
        return w.salient_bark;
      case Material::kFoliage:
        return w.foliage;
      case Material::kSalientFoliage:
        return w.salient_foliage;
      case Material::kRock:
        return w.rock;
      case Material::kBranch:
        return w.bark;
    }
    return w.bark;
  };
  // Fog (haze fraction 1 - exp(-r / fog)), faded fully to haze at max_range so the end of the
  // world is not a visible edge; tabulated over r, linearly interpolated.
  constexpr int kFogN = 1024;
  float fog_lut[kFogN + 1];
  const float fog_step = max_range / kFogN;
  for (int i = 0; i <= kFogN; ++i) {
    const float r = i * fog_step;
    fog_lut[i] = std::exp(-r * inv_fog) * smoothstep(max_range, 0.8f * max_range, r);
  }
  const float inv_fog_step = 1.f / fog_step;
  for (int v = 0; v < H; ++v) {
    const V3 row = base + static_cast<float>(v) * dv;
    const float* zrow = &zbuf[static_cast<size_t>(v) * W];
    const int* irow = &idbuf[static_cast<size_t>(v) * W];
    uint8_t* crow = out.bgr.ptr<uint8_t>(v);
    float* drow = out.depth_m.ptr<float>(v);
    uint8_t* trow = out.trail_mask.ptr<uint8_t>(v);
    uint8_t* obrow = out.obstacle_mask.ptr<uint8_t>(v);
    for (int u = 0; u < W; ++u) {
      const V3 d = row + static_cast<float>(u) * du;
      const float dnorm = d.norm();
      float c[3];
      const int id = irow[u];
      if (id < 0) {
        const float e = std::clamp(d.z() / dnorm * 2.5f, 0.f, 1.f);
        for (int k = 0; k < 3; ++k) c[k] = haze[k] + e * (zenith[k] - haze[k]);
        drow[u] = 0.f;
      } else {
        const float t = zrow[u];
        const V3 p = o + t * d;
        const float r = t * dnorm;
        V3 n;
        float alb[3];
        float sky_vis = 1.f;
        if (id == 0) {
          float gx, gy;
          w.height_grad(p.x(), p.y(), &gx, &gy);
          n = V3(-gx, -gy, 1.f).normalized();
          const float cosi = std::max(0.25f, std::abs(n.dot(d)) / dnorm);
          const float fp = r * inv_f / cosi;
          const float tr = w.trailness(p.x(), p.y());
          const float tint = w.ground_shade.at(p.x(), p.y());
          float g[3] = {0, 0, 0}, e[3] = {0, 0, 0};
          if (tr < 1.f) w.ground_cover.sample(p.x(), p.y(), fp, g);
          if (tr > 0.f) w.trail_surface.sample(p.x(), p.y(), fp, e);
          for (int k = 0; k < 3; ++k) alb[k] = tint * (g[k] + tr * (e[k] - g[k]));
          if (tr >= 0.5f) trow[u] = 255;
        } else {
          const Visible& vi = vis[static_cast<size_t>(id - 1)];
          const SceneObject& b = *vi.obj;
          float s_tex, t_tex;
          if (b.shape == SceneObject::Shape::kCylinder) {
            const V3 rel = p - b.p;
            const float h = rel.dot(b.axis);
            const V3 radial = rel - h * b.axis;
            const float rn = radial.norm();
            if (rn < 0.995f * b.radius) {  // cap
              n = h < 0.5f * b.length ? V3(-b.axis) : V3(b.axis);
              s_tex = radial.dot(vi.e1);
              t_tex = radial.dot(vi.e2) + b.tex_offset;
            } else {
              n = radial / rn;
              s_tex = std::atan2(radial.dot(vi.e2), radial.dot(vi.e1)) * b.radius + b.tex_offset;
              t_tex = h;
            }
          } else {
            const V3 q = (p - b.p).cwiseProduct(vi.inv_r);  // on the unit sphere
            n = q.cwiseProduct(vi.inv_r).normalized();
            const V3 rel = p - b.p;
            const float ax = std::abs(n.x()), ay = std::abs(n.y()), az = std::abs(n.z());
            // Tri-planar mapping: project on the plane most facing the normal.
            if (az >= ax && az >= ay)
              s_tex = rel.x(), t_tex = rel.y();
            else if (ax >= ay)
              s_tex = rel.y(), t_tex = rel.z();
            else
              s_tex = rel.x(), t_tex = rel.z();
            s_tex += b.tex_offset;
            if (b.material == Material::kFoliage || b.material == Material::kSalientFoliage)
              sky_vis = 0.55f + 0.45f * (0.5f + 0.5f * n.z());  // self-shadowing of leaf clumps
          }
          const float cosi = std::max(0.25f, std::abs(n.dot(d)) / dnorm);
          texture_of(b.material).sample(s_tex, t_tex, r * inv_f / cosi, alb);
          for (int k = 0; k < 3; ++k) alb[k] *= b.tint[k];
          if (b.shape == SceneObject::Shape::kCylinder)
            sky_vis = 0.7f + 0.3f * std::max(0.f, n.z());
          if (p.z() - w.height(p.x(), p.y()) > obstacle_h) obrow[u] = 255;
        }
        const float light = ambient * sky_vis + direct(p.x(), p.y()) * std::max(0.f, n.dot(l));
        const float fr = std::min(r * inv_fog_step, static_cast<float>(kFogN) - 0.001f);
        const int fi = static_cast<int>(fr);
        const float fade =
            fog_lut[fi] + (fr - static_cast<float>(fi)) * (fog_lut[fi + 1] - fog_lut[fi]);
        for (int k = 0; k < 3; ++k) c[k] = alb[k] * light * fade + haze[k] * (1.f - fade);
        drow[u] = t;
      }
      for (int k = 0; k < 3; ++k) {
        const int li =
            std::clamp(static_cast<int>(c[k] * exposure * (kLutSize / kLutMax)), 0, kLutSize - 1);
        crow[3 * u + 2 - k] = gamma_lut_[static_cast<size_t>(li)];  // RGB -> BGR
      }
    }
  }
  return out;
}

}  // namespace trailscope::trailsim
