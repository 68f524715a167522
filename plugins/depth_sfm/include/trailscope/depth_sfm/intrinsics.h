// Pinhole intrinsics of an undistorted image (the frame source undistorts), with the two maps every
// stage needs: pixel -> unit bearing vector (OpenGV's input) and camera point -> pixel.
#pragma once

#include <Eigen/Core>
#include <string>

namespace trailscope::depth_sfm {

struct Intrinsics {
  double fx = 500.0;  // focal length in pixels along u
  double fy = 500.0;  // focal length in pixels along v
  double cx =
      319.5;  // principal point u; (0, 0) is the centre of the top-left pixel (conventions.md)
  double cy = 239.5;  // principal point v
  int width = 640;    // image size the frames must have
  int height = 480;

  // Focal lengths within [kMinFocalPerSide, kMaxFocalPerSide] x the larger side (a field of view
  // between ~0.6 and ~160 degrees, the camera file's plausibility bounds), principal point finite.
  static constexpr double kMinFocalPerSide = 0.1, kMaxFocalPerSide = 100;
  bool IsValid(std::string* error) const;

  // Unit-norm ray through pixel (u, v), in camera axes (x right, y down, z forward).
  Eigen::Vector3d bearing(double u, double v) const {
    return Eigen::Vector3d((u - cx) / fx, (v - cy) / fy, 1.0).normalized();
  }
  // Pixel of a camera-frame point (z must be > 0; the caller checks cheirality).
  Eigen::Vector2d project(const Eigen::Vector3d& X) const {
    return Eigen::Vector2d(fx * X.x() / X.z() + cx, fy * X.y() / X.z() + cy);
  }
  // A pixel error converted to the angular threshold OpenGV's sample-consensus problems use:
  // 1 - cos(angle) between bearing vectors (OpenGV's documented reprojection criterion).
  double AngularThreshold(double pixels) const;
};

}  // namespace trailscope::depth_sfm
