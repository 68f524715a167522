// Test helper: a procedural ground-plane scene (boxes and vertical cylinders standing on z = 0 in a
// z-up world) rendered by ray casting into exact inverse-depth keyframes, with per-ray ground
// truth.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "trailscope/ground_ransac/geometry.h"
#include "trailscope/ground_ransac/keyframe_view.h"

namespace trailscope::ground_ransac::testing {

struct Box {
  Eigen::Vector3d lo, hi;  // world, z up; lo.z() = 0 for a box standing on the ground
};
struct Cylinder {
  Eigen::Vector2d centre;  // world x, y
  double radius, height;
};

struct Hit {
  double t =
      std::numeric_limits<double>::infinity();  // ray parameter (= camera depth for K⁻¹ rays)
  int object = -1;                              // -1 none, 0 ground, >= 1 obstacle
  double height = 0.0;                          // world z of the hit
};

struct Scene {
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  double max_range = 60.0;  // rays hitting beyond this see "sky" (no depth)

  Hit Cast(const Eigen::Vector3d& o, const Eigen::Vector3d& dir) const {
    Hit best;
    auto consider = [&](double t, int object) {
      if (t > 1e-9 && t < best.t) {
        best.t = t;
        best.object = object;
        best.height = o.z() + t * dir.z();
      }
    };
    if (dir.z() < 0.0) consider(-o.z() / dir.z(), 0);
    int id = 1;
    for (const Box& b : boxes) {
      double t0 = -std::numeric_limits<double>::infinity(), t1 = -t0;
      bool miss = false;
      for (int a = 0; a < 3; ++a) {
        if (std::abs(dir[a]) < 1e-15) {
          if (o[a] < b.lo[a] || o[a] > b.hi[a]) miss = true;
          continue;
        }
        double ta = (b.lo[a] - o[a]) / dir[a], tb = (b.hi[a] - o[a]) / dir[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
      }
      if (!miss && t0 <= t1) consider(t0, id);
      ++id;
    }
    for (const Cylinder& c : cylinders) {
      const double dx = o.x() - c.centre.x(), dy = o.y() - c.centre.y();
      const double a = dir.x() * dir.x() + dir.y() * dir.y();
      const double bq = 2 * (dx * dir.x() + dy * dir.y());
      const double cq = dx * dx + dy * dy - c.radius * c.radius;
      const double disc = bq * bq - 4 * a * cq;
      if (a > 1e-15 && disc >= 0.0) {
        const double t = (-bq - std::sqrt(disc)) / (2 * a);
        const double z = o.z() + t * dir.z();
        if (z >= 0.0 && z <= c.height) consider(t, id);
      }
      if (std::abs(dir.z()) > 1e-15) {  // top cap
        const double t = (c.height - o.z()) / dir.z();
        const Eigen::Vector3d p = o + t * dir;
        if (std::hypot(p.x() - c.centre.x(), p.y() - c.centre.y()) <= c.radius) consider(t, id);
      }
      ++id;
    }
    return best;
  }
};

// T_world_cam of a camera at `position` looking along world +y, pitched nose-down by pitch_rad,
// rolled so that conventions.md's roll equals roll_rad, and yawed by yaw_rad about world z.
inline Similarity3 CameraPose(const Eigen::Vector3d& position, double pitch_rad, double roll_rad,
                              double yaw_rad = 0.0, double scale = 1.0) {
  Eigen::Matrix3d r0;
  r0.col(0) = Eigen::Vector3d(1, 0, 0);
  r0.col(1) = Eigen::Vector3d(0, 0, -1);
  r0.col(2) = Eigen::Vector3d(0, 1, 0);
  // Nose down: the forward axis z' = (0, sin β, cos β) in the level camera's coordinates.
  Eigen::Matrix3d pitch;
  pitch.col(0) = Eigen::Vector3d(1, 0, 0);
  pitch.col(1) = Eigen::Vector3d(0, std::cos(pitch_rad), -std::sin(pitch_rad));
  pitch.col(2) = Eigen::Vector3d(0, std::sin(pitch_rad), std::cos(pitch_rad));
  const Eigen::Matrix3d roll =
      Eigen::AngleAxisd(-roll_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d yaw =
      Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Similarity3 T;
  T.rotation = yaw * r0 * pitch * roll;
  T.translation = position;
  T.scale = scale;
  return T;
}

inline PinholeCamera Camera640() { return PinholeCamera{500.0, 500.0, 319.5, 239.5, 640, 480}; }

// The true ground plane (world z = 0) in the camera frame of T_world_cam (scale 1).
inline GroundPlane TrueGroundInCamera(const Similarity3& T_world_cam) {
  GroundPlane world;
  world.n = Eigen::Vector3d(0, 0, 1);
  world.d = 0.0;
  return Transformed(world, T_world_cam.Inverse());
}

struct RenderOptions {
  DepthDensity density = DepthDensity::kDense;
  double coverage = 0.25;        // semi-dense/sparse fraction of pixels with depth
  double relative_noise = 0.0;   // σ of the inverse depth as a fraction of it
  double variance_floor = 1e-8;  // variance given to exact depth
  uint32_t seed = 1;
};

struct RenderedKeyframe {
  KeyframeView view;
  cv::Mat object;  // CV_32S per pixel: hit object (-1 sky)
};

// Ray casts the scene; pose scale s means the keyframe's depths are in units 1/s of the world's.
inline RenderedKeyframe RenderKeyframe(const Scene& scene, const Similarity3& T_world_cam,
                                       const PinholeCamera& cam, const RenderOptions& ro,
                                       int64_t id = 0, int revision = 0) {
  RenderedKeyframe out;
  KeyframeView& kf = out.view;
  kf.id = id;
  kf.revision = revision;
  kf.density = ro.density;
  kf.camera = cam;
  kf.T_world_cam = T_world_cam;
  kf.inverse_depth =
      cv::Mat(cam.height, cam.width, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  kf.variance =
      cv::Mat(cam.height, cam.width, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  out.object = cv::Mat(cam.height, cam.width, CV_32S, cv::Scalar(-1));
  std::mt19937 rng(ro.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  cv::Mat keep(cam.height, cam.width, CV_8U, cv::Scalar(1));
  if (ro.density == DepthDensity::kSemiDense) {
    // Contiguous textured regions: a smoothed random field thresholded to `coverage`.
    cv::Mat noise(cam.height, cam.width, CV_32F);
    cv::RNG cv_rng(ro.seed);  // local generator: deterministic, no global state
    cv_rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
    cv::GaussianBlur(noise, noise, cv::Size(0, 0), 3.0);
    cv::Mat sorted = noise.reshape(1, 1).clone();
    cv::sort(sorted, sorted, cv::SORT_EVERY_ROW | cv::SORT_DESCENDING);
    const float thr = sorted.at<float>(0, static_cast<int>(ro.coverage * (sorted.cols - 1)));
    keep = noise >= thr;
  } else if (ro.density == DepthDensity::kSparse) {
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    for (int v = 0; v < cam.height; ++v)
      for (int u = 0; u < cam.width; ++u) keep.at<uint8_t>(v, u) = uni(rng) < ro.coverage;
  }
  const Eigen::Matrix3d R = T_world_cam.rotation;
  const Eigen::Vector3d o = T_world_cam.translation;
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d dir = R * cam.Ray(u, v);
      const Hit hit = scene.Cast(o, dir);
      out.object.at<int>(v, u) = (hit.t <= scene.max_range) ? hit.object : -1;
      if (!keep.at<uint8_t>(v, u) || hit.t > scene.max_range) continue;
      // Depth in keyframe units: world distance along the K⁻¹ ray divided by the pose scale.
      const double rho = T_world_cam.scale / hit.t;
      const double sigma = ro.relative_noise * rho;
      kf.inverse_depth.at<float>(v, u) = static_cast<float>(rho + sigma * gauss(rng));
      kf.variance.at<float>(v, u) =
          static_cast<float>(std::max(sigma * sigma, ro.variance_floor * rho * rho));
    }
  return out;
}

// A default test scene: flat ground with a few boxes and trees (cylinders) ahead of a camera
// flying along +y at height ~1.5.
inline Scene ForestScene() {
  Scene s;
  s.boxes.push_back({{-3.0, 8.0, 0.0}, {-1.5, 9.0, 1.2}});
  s.boxes.push_back({{1.8, 11.0, 0.0}, {3.0, 12.5, 0.8}});
  s.cylinders.push_back({{-1.2, 14.0}, 0.35, 4.0});
  s.cylinders.push_back({{2.2, 7.0}, 0.3, 3.0});
  s.cylinders.push_back({{0.8, 18.0}, 0.4, 5.0});
  s.max_range = 30.0;
  return s;
}

}  // namespace trailscope::ground_ransac::testing
