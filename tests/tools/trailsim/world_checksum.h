// Checksums of a trailsim world and of its rendered frames (FNV-1a, 64 bit, over the exact bytes),
// so a test can prove that a change to trailsim leaves the named scenarios bit-identical. The same
// code computed the reference values at 977c90b (frozen_scenarios_test.cpp says how).
#pragma once

#include <cstdint>
#include <cstring>
#include <opencv2/core.hpp>
#include <vector>

#include "trailscope/trailsim/renderer.h"
#include "trailscope/trailsim/world.h"

namespace trailscope::trailsim::testing {

class Checksum {
 public:
  void Bytes(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) hash_ = (hash_ ^ p[i]) * 1099511628211ull;
  }
  template <typename T>
  void Value(const T& v) {
    Bytes(&v, sizeof(T));
  }
  void Mat(const cv::Mat& m) {
    Value(m.rows), Value(m.cols), Value(m.type());
    for (int y = 0; y < m.rows; ++y) Bytes(m.ptr(y), m.cols * m.elemSize());
  }
  void Grid(const ScalarGrid& g) {
    Value(g.x0), Value(g.y0), Value(g.cell), Value(g.nx), Value(g.ny), Value(g.outside);
    Bytes(g.v.data(), g.v.size() * sizeof(float));
  }
  void Path(const TrailPath& p) {
    for (const auto& q : p.points) Value(q.x()), Value(q.y());
    Bytes(p.heading.data(), p.heading.size() * sizeof(double));
    Bytes(p.half_width.data(), p.half_width.size() * sizeof(double));
  }
  // A texture through its public surface: a 48x48 grid of samples at three footprints.
  void Tex(const Texture& t) {
    for (float footprint : {0.f, 4.f * t.texel_m(), 40.f * t.texel_m()})
      for (int i = 0; i < 48; ++i)
        for (int j = 0; j < 48; ++j) {
          float c[3];
          t.sample(0.37f * i * 0.173f, 0.29f * j * 0.211f + 0.01f, footprint, c);
          Bytes(c, sizeof(c));
        }
  }
  uint64_t value() const { return hash_; }

 private:
  uint64_t hash_ = 1469598103934665603ull;
};

// Everything make_world produces that the renderer reads.
inline uint64_t WorldChecksum(const World& w) {
  Checksum h;
  h.Path(w.trail);
  for (const auto& b : w.branches) h.Path(b);
  h.Value(w.slope_gx), h.Value(w.slope_gy);
  for (const ScalarGrid* g : {&w.undulation, &w.trail_edge, &w.edge_noise, &w.trail_field, &w.sun,
                              &w.tint, &w.ground_shade})
    h.Grid(*g);
  for (const SceneObject& o : w.objects) {
    h.Value(o.shape), h.Value(o.material);
    for (int k = 0; k < 3; ++k)
      h.Value(o.p[k]), h.Value(o.axis[k]), h.Value(o.box_min[k]), h.Value(o.box_max[k]);
    h.Value(o.length), h.Value(o.radius), h.Bytes(o.tint, sizeof(o.tint)), h.Value(o.tex_offset);
  }
  for (const Texture* t : {&w.ground_cover, &w.trail_surface, &w.bark, &w.salient_bark, &w.foliage,
                           &w.salient_foliage, &w.rock})
    h.Tex(*t);
  for (int k = 0; k < 3; ++k) h.Value(w.sun_dir[k]);
  h.Bytes(w.wave_freq, sizeof(w.wave_freq));
  h.Bytes(w.wave_phase, sizeof(w.wave_phase));
  h.Bytes(w.wave_amp, sizeof(w.wave_amp));
  h.Value(w.inv_two_softness);
  return h.value();
}

// One rendered frame: image, depth, both masks, pose and ground plane.
inline uint64_t FrameChecksum(const RenderedFrame& f) {
  Checksum h;
  h.Mat(f.bgr), h.Mat(f.depth_m), h.Mat(f.trail_mask), h.Mat(f.obstacle_mask);
  const Eigen::Matrix4d T = f.T_world_cam.matrix();
  h.Bytes(T.data(), sizeof(double) * 16);
  for (int k = 0; k < 3; ++k) h.Value(f.ground.n[k]);
  h.Value(f.ground.d), h.Value(f.ground.pitch_rad), h.Value(f.ground.roll_rad);
  return h.value();
}

}  // namespace trailscope::trailsim::testing
