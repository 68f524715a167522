// Multi-view linear triangulation (DLT on bearing vectors) with the checks a new map point must
// pass: in front of every camera (cheirality), small reprojection error in every view, and enough
// parallax between the most separated rays.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "trailscope/depth_sfm/intrinsics.h"
#include "trailscope/depth_sfm/sfm_options.h"

namespace trailscope::depth_sfm {

// One view of a point: camera pose (camera-from-world, i.e. T_cam_world) and the observed pixel.
struct TriangulationView {
  Eigen::Isometry3d T_cam_world;
  Eigen::Vector2d pixel;
};

enum class TriangulationStatus {
  kOk,
  kDegenerate,
  kBehindCamera,
  kReprojectionError,
  kLowParallax
};
const char* ToString(TriangulationStatus s);

struct TriangulationResult {
  TriangulationStatus status = TriangulationStatus::kDegenerate;
  Eigen::Vector3d X_world = Eigen::Vector3d::Zero();
  double max_reprojection_error_px = 0;  // over the views
  double parallax_deg = 0;               // largest angle between two of the rays
  bool ok() const { return status == TriangulationStatus::kOk; }
};

// Triangulates from >= 2 views. Checks run in the order cheirality, reprojection, parallax; the
// first failing one is the status (the point is still returned, for diagnostics).
TriangulationResult Triangulate(const std::vector<TriangulationView>& views, const PinholeCamera& K,
                                const TriangulationOptions& options);

// Angle in degrees between two rays given in world orientation.
double RayAngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace trailscope::depth_sfm
