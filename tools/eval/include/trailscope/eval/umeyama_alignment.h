// Least-squares similarity (Sim(3)) or rigid (SE(3)) alignment of two point sets, after
// S. Umeyama, "Least-squares estimation of transformation parameters between two point patterns",
// IEEE TPAMI 13(4), 1991, eqs. 34–43: finds s, R, t minimising Σ‖y_i − (s·R·x_i + t)‖².
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace trailscope::eval {

struct UmeyamaOptions {
  // Estimate the scale (Sim(3), for monocular maps whose scale is unknown). false: SE(3), s = 1.
  bool with_scale = true;
  // Minimum number of point pairs (3 non-collinear points fix a rotation).
  int min_points = 3;
  // The second singular value of the cross-covariance below this fraction of the first means the
  // points are (nearly) collinear and the rotation about their line is not determined.
  double degeneracy_ratio = 1e-9;

  bool IsValid(std::string* error) const;
};

struct SimilarityTransform {
  bool valid = false;
  std::string reason;  // why the alignment failed (empty when valid)
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d Apply(const Eigen::Vector3d& x) const {
    return scale * (rotation * x) + translation;
  }
};

// Aligns `source` onto `target` (same length): target ≈ s·R·source + t. Throws
// std::invalid_argument for different lengths or invalid options; degenerate inputs give
// valid = false with a reason.
SimilarityTransform AlignUmeyama(const std::vector<Eigen::Vector3d>& source,
                                 const std::vector<Eigen::Vector3d>& target,
                                 const UmeyamaOptions& options = {});

}  // namespace trailscope::eval
